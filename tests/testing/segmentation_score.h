#pragma once
// Scores the segments of an S1 result against reference regions given as per-pixel labels: the
// ground-truth labels of a synthetic scene, or another backend's `SegmentationResult::labels`.
// A test-side adapter of pushgrasp::eval::ScoreSegmentation (which scores two label images).

#include <cstdint>
#include <span>
#include <vector>

#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp::testing {

/// A segment and the reference region it overlaps most (by pixel intersection over union).
struct RegionMatch {
  int segment_id = 0;
  int region = 0;  ///< 1-based label of the region, 0 when the segment overlaps none
  double iou = 0.0;
};

struct SegmentationScore {
  std::vector<RegionMatch> matches;  ///< one per segment, in segment order
  int num_regions = 0;
  int num_segments = 0;
  /// Regions overlapped by a segment with IoU >= the threshold. The threshold is >= 0.5, so no two
  /// segments can match one region and no segment two regions.
  int matched = 0;
  double mean_iou = 0.0;  ///< over regions, the IoU of each region's best segment (0 if none)
  double min_iou = 0.0;   ///< the worst of those
};

/// Scores `result` against `labels` (one per pixel, 0 = no region, k = region k for k in
/// [1, num_regions]). Segment indices are pixel indices, or for an unorganized input cloud, indices
/// mapped to pixels by `to_pixel`. Throws std::invalid_argument for a threshold outside [0.5, 1],
/// a label above num_regions or an index outside the image.
SegmentationScore ScoreSegmentation(std::span<const std::uint16_t> labels, int num_regions,
                                    const SegmentationResult& result, double iou_threshold = 0.8,
                                    std::span<const int> to_pixel = {});

}  // namespace pushgrasp::testing
