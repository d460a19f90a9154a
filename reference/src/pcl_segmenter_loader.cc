// PclSegmenter and LccpSegmenter: the PCL work is done by the shared module
// pushgrasp_reference_pcl (pcl_segmenter.cc, lccp_segmenter.cc), loaded when the first one is
// made; see pcl_segmenter_module.h.

#include <cmath>
#include <stdexcept>
#include <string>

#include "pcl_segmenter_module.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/io/module_loader.h"
#include "pushgrasp/reference/lccp_segmenter.h"
#include "pushgrasp/reference/pcl_segmenter.h"

namespace pushgrasp {
namespace {

// Loaded once per process (ModuleSearchPath: installed beside the libraries, or the build tree's)
// and never unloaded.
const pcl_module::Table& Module() {
  static const pcl_module::Table& table = []() -> const pcl_module::Table& {
    const LoadedModule lib =
        LoadModule(PUSHGRASP_REFERENCE_PCL_MODULE, "pushgrasp_reference_pcl_module");
    const pcl_module::Table* t =
        reinterpret_cast<decltype(&pushgrasp_reference_pcl_module)>(lib.entry)();
    if (!t || t->abi_version != pcl_module::kAbiVersion) {
      throw std::runtime_error("the PCL module " + lib.path.string() +
                               " is not this build's (rebuild or reinstall it)");
    }
    return *t;
  }();
  return table;
}

// Bad parameters throw before the module is loaded.
std::unique_ptr<Segmenter> MakePipeline(const SegmentationParams& params) {
  params.Validate();
  return Module().make_pipeline(params);
}

void Require(bool ok, const char* field, const std::string& what, double value) {
  if (!ok) {
    throw std::invalid_argument(std::string("lccp.") + field + " " + what + ", got " +
                                std::to_string(value));
  }
}

std::unique_ptr<Segmenter> MakeLccp(const SegmentationParams& params, const LccpParams& lccp) {
  params.Validate();
  lccp.Validate();
  return Module().make_lccp(params, lccp);
}

}  // namespace

void LccpParams::Validate() const {
  Require(std::isfinite(voxel_resolution_m) && voxel_resolution_m > 0, "voxel_resolution_m",
          "must be finite and > 0", voxel_resolution_m);
  Require(std::isfinite(seed_resolution_m) && seed_resolution_m >= voxel_resolution_m,
          "seed_resolution_m", "must be finite and >= voxel_resolution_m", seed_resolution_m);
  Require(std::isfinite(spatial_importance) && spatial_importance >= 0, "spatial_importance",
          "must be finite and >= 0", spatial_importance);
  Require(std::isfinite(normal_importance) && normal_importance >= 0, "normal_importance",
          "must be finite and >= 0", normal_importance);
  Require(concavity_tolerance_deg >= 0 && concavity_tolerance_deg <= 90, "concavity_tolerance_deg",
          "must be in [0, 90]", concavity_tolerance_deg);
  Require(smoothness_threshold >= 0 && smoothness_threshold <= 1, "smoothness_threshold",
          "must be in [0, 1]", smoothness_threshold);
  Require(k_factor == 0 || k_factor == 1, "k_factor", "must be 0 or 1", k_factor);
  Require(min_segment_supervoxels >= 0, "min_segment_supervoxels", "must be >= 0",
          min_segment_supervoxels);
}

LccpSegmenter::LccpSegmenter(const SegmentationParams& params, const LccpParams& lccp)
    : impl_(MakeLccp(params, lccp)) {}

LccpSegmenter::~LccpSegmenter() = default;

void LccpSegmenter::Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
                            SegmentationResult* result) {
  impl_->Segment(cloud_C, known_plane_C, result);
}

PclSegmenter::PclSegmenter(const SegmentationParams& params) : impl_(MakePipeline(params)) {}

PclSegmenter::~PclSegmenter() = default;

void PclSegmenter::Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
                           SegmentationResult* result) {
  impl_->Segment(cloud_C, known_plane_C, result);
}

std::unique_ptr<Segmenter> MakeSegmenter(std::string_view backend,
                                         const SegmentationParams& params) {
  if (backend == "organized") return std::make_unique<OrganizedSegmenter>(params);
  if (backend == "organized-nosplit" || backend == "organized-split") {
    SegmentationParams p = params;
    p.convexity.enabled = backend == "organized-split";
    return std::make_unique<OrganizedSegmenter>(p);
  }
  if (backend == "pcl") return std::make_unique<PclSegmenter>(params);
  if (backend == "lccp") return std::make_unique<LccpSegmenter>(params);
  throw std::invalid_argument(
      "unknown segmentation backend '" + std::string(backend) +
      "' (expected 'organized', 'organized-split', 'organized-nosplit', 'pcl' or 'lccp')");
}

std::string_view ChooseBackend(std::string_view requested, const PointCloud& cloud) {
  return cloud.organized() || requested == "lccp" ? requested : std::string_view("pcl");
}

}  // namespace pushgrasp
