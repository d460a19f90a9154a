#include "testing/segmentation_score.h"

#include <stdexcept>

#include "pushgrasp/eval/segmentation_score.h"

namespace pushgrasp::testing {

SegmentationScore ScoreSegmentation(std::span<const std::uint16_t> labels, int num_regions,
                                    const SegmentationResult& result, double iou_threshold,
                                    std::span<const int> to_pixel) {
  for (const std::uint16_t l : labels) {
    if (l > num_regions) throw std::invalid_argument("label above num_regions");
  }
  // The segments as a label image over the pixels of `labels`, scored by eval's function.
  std::vector<std::uint16_t> image(labels.size(), 0);
  for (const Segment& s : result.segments) {
    for (const std::int32_t i : result.SegmentIndices(s)) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (!to_pixel.empty() && k >= to_pixel.size()) {
        throw std::invalid_argument("segment index outside to_pixel");
      }
      const std::size_t pixel = to_pixel.empty() ? k : static_cast<std::size_t>(to_pixel[k]);
      if (pixel >= labels.size()) throw std::invalid_argument("segment pixel outside the labels");
      image[pixel] = static_cast<std::uint16_t>(s.id);
    }
  }
  eval::SegmentationScoreParams params;
  params.iou_threshold = iou_threshold;
  const eval::SegmentationScore e = eval::ScoreSegmentation(labels, image, params);

  SegmentationScore score;
  score.num_regions = num_regions;
  score.num_segments = static_cast<int>(result.segments.size());
  for (const Segment& s : result.segments) {
    RegionMatch match{s.id, 0, 0.0};
    for (const eval::SegmentScore& es : e.segments) {
      if (es.label == s.id) match = {s.id, es.best_object, es.best_iou};
    }
    score.matches.push_back(match);
  }
  score.matched = e.found;
  // Regions without a visible pixel count as missed (IoU 0), as eval leaves them out.
  if (num_regions > 0) {
    score.mean_iou = e.mean_iou * e.num_objects() / num_regions;
    score.min_iou = e.num_objects() < num_regions ? 0.0 : e.min_iou;
  }
  return score;
}

}  // namespace pushgrasp::testing
