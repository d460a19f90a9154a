// PclSegmenter: the PCL work is done by the shared module pushgrasp_reference_pcl
// (pcl_segmenter.cc), loaded when the first one is made; see pcl_segmenter_module.h.

#include <stdexcept>
#include <string>

#include "pcl_segmenter_module.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/io/module_loader.h"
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

}  // namespace

PclSegmenter::PclSegmenter(const SegmentationParams& params) : impl_(MakePipeline(params)) {}

PclSegmenter::~PclSegmenter() = default;

void PclSegmenter::Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
                           SegmentationResult* result) {
  impl_->Segment(cloud_C, known_plane_C, result);
}

std::unique_ptr<Segmenter> MakeSegmenter(std::string_view backend,
                                         const SegmentationParams& params) {
  if (backend == "organized") return std::make_unique<OrganizedSegmenter>(params);
  if (backend == "pcl") return std::make_unique<PclSegmenter>(params);
  throw std::invalid_argument("unknown segmentation backend '" + std::string(backend) +
                              "' (expected 'organized' or 'pcl')");
}

std::string_view ChooseBackend(std::string_view requested, const PointCloud& cloud) {
  return cloud.organized() ? requested : std::string_view("pcl");
}

}  // namespace pushgrasp
