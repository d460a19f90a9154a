#pragma once
// The paper's PCL pipeline and the LCCP backend live in a shared module (pushgrasp_reference_pcl:
// pcl_segmenter.cc, lccp_segmenter.cc), loaded with dlopen when the first PclSegmenter or
// LccpSegmenter is made (pcl_segmenter_loader.cc), so that
// programs which only use the organized backend do not map PCL and the VTK under it (about 40 MB
// of resident pages; see docs/PERFORMANCE.md, Memory). This is the table the module hands over.

#include <memory>

#include "pushgrasp/core/perception/segmentation.h"
#include "pushgrasp/reference/lccp_segmenter.h"

namespace pushgrasp::pcl_module {

/// The pipeline behind PclSegmenter (same contract); params are validated by the caller.
std::unique_ptr<Segmenter> MakePclPipeline(const SegmentationParams& params);
/// The pipeline behind LccpSegmenter (lccp_segmenter.cc); both params validated by the caller.
std::unique_ptr<Segmenter> MakeLccpPipeline(const SegmentationParams& params,
                                            const LccpParams& lccp);

/// Bumped whenever Table changes, so a stale module is refused instead of called.
inline constexpr int kAbiVersion = 2;

struct Table {
  int abi_version = kAbiVersion;
  decltype(&MakePclPipeline) make_pipeline = nullptr;
  decltype(&MakeLccpPipeline) make_lccp = nullptr;
};

}  // namespace pushgrasp::pcl_module

/// The module's one exported entry point.
extern "C" const pushgrasp::pcl_module::Table* pushgrasp_reference_pcl_module();
