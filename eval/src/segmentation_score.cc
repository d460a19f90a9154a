#include "pushgrasp/eval/segmentation_score.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace pushgrasp::eval {

void SegmentationScoreParams::Validate() const {
  if (!(iou_threshold >= 0.5 && iou_threshold <= 1.0)) {
    throw std::invalid_argument("iou_threshold must be in [0.5, 1], got " +
                                std::to_string(iou_threshold));
  }
  if (first_object_label < 1) {
    throw std::invalid_argument("first_object_label must be >= 1, got " +
                                std::to_string(first_object_label));
  }
  if (min_object_pixels < 1) {
    throw std::invalid_argument("min_object_pixels must be >= 1, got " +
                                std::to_string(min_object_pixels));
  }
}

double SegmentationScore::recall() const {
  return objects.empty() ? 1.0 : static_cast<double>(found) / num_objects();
}

double SegmentationScore::precision() const {
  return segments.empty() ? 1.0 : static_cast<double>(found) / num_segments();
}

SegmentationScore ScoreSegmentation(std::span<const std::uint16_t> truth,
                                    std::span<const std::uint16_t> segments,
                                    const SegmentationScoreParams& params) {
  params.Validate();
  if (truth.size() != segments.size()) {
    throw std::invalid_argument("the segment image has " + std::to_string(segments.size()) +
                                " pixels, the ground truth " + std::to_string(truth.size()));
  }
  const auto is_object = [&](std::uint16_t l) { return l >= params.first_object_label; };
  std::map<int, int> object_pixels, segment_pixels;
  std::map<std::pair<int, int>, int> overlap;  // (segment, object) -> pixels
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int o = is_object(truth[i]) ? truth[i] : 0;
    const int s = segments[i];
    if (o) ++object_pixels[o];
    if (s) ++segment_pixels[s];
    if (o && s) ++overlap[{s, o}];
  }
  std::erase_if(object_pixels, [&](const auto& e) { return e.second < params.min_object_pixels; });

  SegmentationScore score;
  std::map<int, std::size_t> object_index;
  for (const auto& [label, n] : object_pixels) {
    object_index[label] = score.objects.size();
    score.objects.push_back({label, n});
  }
  std::map<int, std::size_t> segment_index;
  for (const auto& [label, n] : segment_pixels) {
    segment_index[label] = score.segments.size();
    score.segments.push_back({label, n});
  }
  std::vector<int> covered(score.segments.size(), 0);  // objects each segment half-covers
  std::vector<int> inside(score.objects.size(), 0);    // segments mostly inside each object
  for (const auto& [key, n] : overlap) {
    const auto it = object_index.find(key.second);
    if (it == object_index.end()) continue;  // an object too small to score
    ObjectScore& o = score.objects[it->second];
    const std::size_t si = segment_index.at(key.first);
    SegmentScore& s = score.segments[si];
    const double iou = static_cast<double>(n) / (o.pixels + s.pixels - n);
    if (iou > o.best_iou) o.best_iou = iou, o.best_segment = s.label;
    if (iou > s.best_iou) s.best_iou = iou, s.best_object = o.label;
    if (n > s.main_object_share) s.main_object_share = n, s.main_object = o.label;
    s.background_share += n;  // pixels on scored objects, turned into the share below
    if (2 * n >= o.pixels) ++covered[si];
    if (2 * n > s.pixels) ++inside[it->second];
  }
  // A match needs each to be the other's best, so that at IoU exactly 0.5 one segment over two
  // objects still finds only one of them.
  for (std::size_t k = 0; k < score.objects.size(); ++k) {
    ObjectScore& o = score.objects[k];
    o.found = o.best_iou >= params.iou_threshold &&
              score.segments[segment_index.at(o.best_segment)].best_object == o.label;
    o.fragmented = inside[k] >= 2;
    score.found += o.found;
    score.fragmented += o.fragmented;
    score.mean_iou += o.best_iou / static_cast<double>(score.objects.size());
  }
  for (std::size_t k = 0; k < score.segments.size(); ++k) {
    SegmentScore& s = score.segments[k];
    s.finds = s.best_object != 0 && score.objects[object_index.at(s.best_object)].found &&
              score.objects[object_index.at(s.best_object)].best_segment == s.label;
    s.merge = covered[k] >= 2;
    score.merges += s.merge;
    s.main_object_share /= s.pixels;
    s.background_share = 1.0 - s.background_share / s.pixels;
    switch (ClassifyFalseSegment(s)) {
      case FalseSegmentKind::kObjectPiece:
        ++score.false_pieces;
        break;
      case FalseSegmentKind::kBackground:
        ++score.false_background;
        break;
      case FalseSegmentKind::kMixed:
        ++score.false_mixed;
        break;
      case FalseSegmentKind::kNone:
        break;
    }
  }
  if (!score.objects.empty()) {
    score.min_iou = 1.0;
    for (const ObjectScore& o : score.objects) score.min_iou = std::min(score.min_iou, o.best_iou);
  }
  return score;
}

FalseSegmentKind ClassifyFalseSegment(const SegmentScore& s) {
  if (s.finds) return FalseSegmentKind::kNone;
  if (s.main_object_share > 0.5) return FalseSegmentKind::kObjectPiece;
  if (s.background_share > 0.5) return FalseSegmentKind::kBackground;
  return FalseSegmentKind::kMixed;
}

void SegmentationTotals::Add(const SegmentationScore& s) {
  ++scenes;
  objects += s.num_objects();
  segments += s.num_segments();
  found += s.found;
  merges += s.merges;
  fragmented += s.fragmented;
  false_pieces += s.false_pieces;
  false_background += s.false_background;
  false_mixed += s.false_mixed;
  min_recall = std::min(min_recall, s.recall());
}

}  // namespace pushgrasp::eval
