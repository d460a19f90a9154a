#pragma once
// The reference S1 backend: the paper's own PCL pipeline. StatisticalOutlierRemoval on the
// organized cloud (never flattened: PCL then picks its organized neighbour search), RANSAC plane
// (SACSegmentation), ground removal by the same signed-distance rule as the organized backend, and
// EuclideanClusterExtraction. Takes organized and unorganized clouds.

#include <memory>
#include <string_view>

#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp {

class PclSegmenter final : public Segmenter {
 public:
  explicit PclSegmenter(const SegmentationParams& params = {});
  ~PclSegmenter() override;
  std::string_view name() const override { return "pcl"; }
  void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
               SegmentationResult* result) override;

 private:
  struct Impl;
  SegmentationParams params_;
  std::unique_ptr<Impl> impl_;
};

/// "organized" (default) or "pcl". Throws std::invalid_argument naming an unknown backend.
std::unique_ptr<Segmenter> MakeSegmenter(std::string_view backend, const SegmentationParams& params);

/// The backend to use for a cloud: "pcl" for unorganized clouds whatever was asked (the organized
/// backend needs pixel neighbourhoods), otherwise `requested`.
std::string_view ChooseBackend(std::string_view requested, const PointCloud& cloud);

}  // namespace pushgrasp
