#pragma once
// The picture `detect` writes (paper Fig. 3 / 5b): the depth image in grey, segments in colour,
// each segment's box outline (green: graspable, red: not, with the reason), and each grasp
// hypothesis as its closing axis (a bar across the box) and the approach point, and optionally a
// pipeline decision. Organized clouds
// are drawn in image space through the camera intrinsics; unorganized clouds as a top view onto
// the support plane.

#include <span>

#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/segmentation.h"
#include "pushgrasp/core/pipeline/pipeline.h"
#include "pushgrasp/io/image.h"

namespace pushgrasp::viz {

struct OverviewInput {
  const PointCloud* cloud_C = nullptr;               ///< required
  const CameraIntrinsics* intrinsics = nullptr;      ///< organized clouds: required
  const SegmentationResult* segmentation = nullptr;  ///< required
  const GraspResult* grasps = nullptr;               ///< optional
  /// Optional: the filtered set theta' (drawn thicker); poses in the camera frame.
  std::span<const FilteredHypothesis> filtered;
  /// Optional: a pipeline decision (paper Fig. 5, 6): theta' in green (executable) and red (not),
  /// the chosen grasp in white, a push as a yellow arrow. Its poses are in W; X_WC places the
  /// camera.
  const Decision* decision = nullptr;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// The longest side of the overview's picture (without its legend), in pixels: a cloud larger
/// than that, or narrow enough to be scaled up beyond it, is drawn sampled down to fit.
inline constexpr int kMaxOverviewSide = 2048;

/// Renders the overview. Throws std::invalid_argument for missing required inputs.
RgbImage RenderOverview(const OverviewInput& input);

}  // namespace pushgrasp::viz
