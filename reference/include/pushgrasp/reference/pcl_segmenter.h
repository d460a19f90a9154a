#pragma once
// The reference S1 backend: the paper's own PCL pipeline. StatisticalOutlierRemoval on the
// organized cloud (never flattened: PCL then picks its organized neighbour search), RANSAC plane
// (SACSegmentation), ground removal by the same signed-distance rule as the organized backend, and
// EuclideanClusterExtraction. Takes organized and unorganized clouds.
//
// Parameters used: outlier.{enabled, mean_k, stddev_mul}, plane.{distance_threshold_m,
// max_iterations, ground_margin_m}, cluster.{tolerance_m, min_points, max_points}. The
// organized-only fields are ignored, and so is plane.seed: PCL's RANSAC sampler has a fixed seed,
// so the result is deterministic anyway. RANSAC runs on the points that survive the outlier test;
// its plane is then refitted by least squares on its inliers (FitPlaneLeastSquares), as the
// organized backend does. Segment indices are indices into the input cloud (pixel indices for
// organized clouds); segments are ordered by their smallest index. `timing.outlier_ms`, `plane_ms`
// (RANSAC, refit and ground classification) and `cluster_ms` (clustering and building the segments)
// add up to a little less than `total_ms`, which also holds the copy into PCL's point type.
// Constructing one silences PCL's console output for the whole process. Clouds with no more than
// outlier.mean_k valid points skip the outlier test (PCL's filter reads past its neighbour arrays
// on them).
//
// PCL is not linked into the programs: the first PclSegmenter loads the shared module
// pushgrasp_reference_pcl with dlopen (from where ModuleSearchPath in pushgrasp/io/module_loader.h
// says), so programs that only use the organized backend do not map PCL and VTK. A missing module
// is a std::runtime_error naming every place tried.

#include <memory>
#include <string_view>

#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp {

class PclSegmenter final : public Segmenter {
 public:
  /// Validates params (throws std::invalid_argument naming the field), then loads the PCL module
  /// if it is not loaded yet.
  explicit PclSegmenter(const SegmentationParams& params = {});
  ~PclSegmenter() override;
  std::string_view name() const override { return "pcl"; }
  void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
               SegmentationResult* result) override;

 private:
  std::unique_ptr<Segmenter> impl_;  // the pipeline, made by the module
};

/// "organized" (default; the concave split as params.convexity.enabled says), "organized-split"
/// and "organized-nosplit" (the organized backend with convexity.enabled true and false), "pcl" or
/// "lccp" (LccpSegmenter with its default LccpParams). Throws
/// std::invalid_argument naming an unknown backend.
std::unique_ptr<Segmenter> MakeSegmenter(std::string_view backend,
                                         const SegmentationParams& params);

/// The backend to use for a cloud: "pcl" for unorganized clouds unless "lccp" was asked (the
/// organized backends need pixel neighbourhoods), otherwise `requested`.
std::string_view ChooseBackend(std::string_view requested, const PointCloud& cloud);

}  // namespace pushgrasp
