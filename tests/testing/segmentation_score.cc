#include "testing/segmentation_score.h"

#include <algorithm>
#include <stdexcept>

namespace pushgrasp::testing {

SegmentationScore ScoreSegmentation(std::span<const std::uint16_t> labels, int num_regions,
                                    const SegmentationResult& result, double iou_threshold,
                                    std::span<const int> to_pixel) {
  if (!(iou_threshold >= 0.5 && iou_threshold <= 1.0)) {
    throw std::invalid_argument("iou_threshold must be in [0.5, 1]");
  }
  std::vector<int> region_size(static_cast<std::size_t>(num_regions) + 1, 0);
  for (const std::uint16_t l : labels) {
    if (l > num_regions) throw std::invalid_argument("label above num_regions");
    ++region_size[l];
  }

  SegmentationScore score;
  score.num_regions = num_regions;
  score.num_segments = static_cast<int>(result.segments.size());
  std::vector<double> best(region_size.size(), 0.0);
  std::vector<int> overlap(region_size.size());
  for (const Segment& s : result.segments) {
    std::fill(overlap.begin(), overlap.end(), 0);
    for (const std::int32_t i : result.SegmentIndices(s)) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (!to_pixel.empty() && k >= to_pixel.size()) {
        throw std::invalid_argument("segment index outside to_pixel");
      }
      const std::size_t pixel = to_pixel.empty() ? k : static_cast<std::size_t>(to_pixel[k]);
      if (pixel >= labels.size()) throw std::invalid_argument("segment pixel outside the labels");
      ++overlap[labels[pixel]];
    }
    RegionMatch match{s.id, 0, 0.0};
    for (int r = 1; r <= num_regions; ++r) {
      if (overlap[r] == 0) continue;
      const double iou = static_cast<double>(overlap[r]) /
                         static_cast<double>(s.num_points() + region_size[r] - overlap[r]);
      best[r] = std::max(best[r], iou);
      if (iou > match.iou) match = {s.id, r, iou};
    }
    score.matches.push_back(match);
  }
  if (num_regions > 0) {
    score.min_iou = 1.0;
    for (int r = 1; r <= num_regions; ++r) {
      score.matched += best[r] >= iou_threshold ? 1 : 0;
      score.mean_iou += best[r] / num_regions;
      score.min_iou = std::min(score.min_iou, best[r]);
    }
  }
  return score;
}

}  // namespace pushgrasp::testing
