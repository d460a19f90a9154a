#pragma once
// The `lccp` reference backend of S1: PCL's locally convex connected patches (Stein et al., CVPR
// 2014) on supervoxels (Papon et al., CVPR 2013), beyond the paper. Objects that touch are cut
// along concave edges between supervoxels, which Euclidean clustering cannot do.
//
// Steps: the support plane by RANSAC (SACSegmentation, plane.distance_threshold_m and
// max_iterations, refitted by least squares) unless given, the points at most
// plane.ground_margin_m above it (or below it) removed as the other backends do; then
// SupervoxelClustering on what is left, LCCPSegmentation on the supervoxel graph, and segments
// with fewer than cluster.min_points or more than cluster.max_points points dropped. No outlier
// test (num_outliers is 0). Segments are ordered by their smallest point index, as the pcl
// backend's. Takes organized and unorganized clouds; `labels` as SegmentationResult says.
// `timing.plane_ms` holds the plane and ground removal, `cluster_ms` supervoxels, LCCP and the
// segments. Like PclSegmenter, it loads the PCL module on first construction.

#include <memory>
#include <string_view>

#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp {

/// LCCP's settings. The defaults are PCL's example settings (its lccp_segmentation tool) with a
/// minimum segment size, which scored best on real mOSD scenes (docs/RESULTS.md, Segmentation).
struct LccpParams {
  /// Supervoxel voxel size (octree leaf), metres, > 0.
  double voxel_resolution_m = 0.0075;
  /// Supervoxel seed spacing, metres, >= voxel_resolution_m.
  double seed_resolution_m = 0.03;
  /// Weights of the supervoxel distance (no colour is used), >= 0.
  double spatial_importance = 1.0;
  double normal_importance = 4.0;
  /// Two adjacent supervoxels are joined when their connection is convex, or concave by less
  /// than this angle between their normals, degrees, in [0, 90].
  double concavity_tolerance_deg = 10.0;
  /// LCCP's sanity criterion: a convex connection is still cut when the patches only touch at a
  /// singular (step-like) edge.
  bool sanity_check = true;
  /// LCCP's smoothness check (on, with this threshold; PCL example 0.1), in [0, 1].
  double smoothness_threshold = 0.1;
  /// Extended convexity: 0 off (the default; 1 merges touching objects on mOSD).
  int k_factor = 0;
  /// Segments of fewer supervoxels are merged into their largest neighbour, >= 0.
  int min_segment_supervoxels = 6;

  void Validate() const;  ///< throws std::invalid_argument naming the field ("lccp.k_factor")
};

class LccpSegmenter final : public Segmenter {
 public:
  /// Validates both params (throws std::invalid_argument naming the field), then loads the PCL
  /// module if it is not loaded yet.
  explicit LccpSegmenter(const SegmentationParams& params = {}, const LccpParams& lccp = {});
  ~LccpSegmenter() override;
  std::string_view name() const override { return "lccp"; }
  void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
               SegmentationResult* result) override;

 private:
  std::unique_ptr<Segmenter> impl_;  // made by the module
};

}  // namespace pushgrasp
