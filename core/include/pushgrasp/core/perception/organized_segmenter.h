#pragma once
// The default S1 backend: the paper's three steps done in image space on an organized cloud.
//
// - outlier test: the k nearest neighbours of each pixel are searched in a small pixel window
//   instead of a kd-tree, then PCL's global mean + stddev_mul * sigma threshold;
// - support plane: RANSAC on a pixel subsample, a least-squares refit on its inliers, then one
//   classification pass over every point;
// - clustering: connected components over pixel neighbours whose 3D distance is below the
//   tolerance (union-find), then the size limits.
// Unorganized input is rejected with std::invalid_argument: use the PCL backend for it
// (MakeSegmenter in pushgrasp::reference chooses).

#include <memory>

#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp {

class OrganizedSegmenter final : public Segmenter {
 public:
  /// Validates params (throws std::invalid_argument naming the field).
  explicit OrganizedSegmenter(const SegmentationParams& params = {});
  ~OrganizedSegmenter() override;
  OrganizedSegmenter(OrganizedSegmenter&&) noexcept;
  OrganizedSegmenter& operator=(OrganizedSegmenter&&) noexcept;

  std::string_view name() const override { return "organized"; }
  void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
               SegmentationResult* result) override;

  const SegmentationParams& params() const { return params_; }

 private:
  struct Workspace;
  SegmentationParams params_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace pushgrasp
