#pragma once
// Object-level scoring of a segmentation against ground-truth objects, both given as per-pixel
// label images of the same size. An object is found when one segment overlaps it with pixel IoU at
// or above the threshold (>= 0.5, so one segment finds at most one object and an object is found by
// at most one segment). Recall = found objects / objects, precision = finding segments / segments.
// Beyond the two rates: a merge is a segment that covers half or more of the pixels of each of two
// or more objects (touching objects clustered together); a fragmented object has two or more
// segments that each lie mostly (more than half of their pixels) inside it.

#include <cstdint>
#include <span>
#include <vector>

namespace pushgrasp::eval {

struct SegmentationScoreParams {
  /// Pixel IoU at which a segment finds an object, in [0.5, 1].
  double iou_threshold = 0.5;
  /// Ground-truth labels at or above this are objects (mOSD: 1; `sim render`: 100, the first stone
  /// label); smaller non-zero labels are background like 0. >= 1.
  int first_object_label = 1;
  /// Objects with fewer visible pixels are left out of the score (too small to be found by a
  /// segmenter that drops clusters below this size). >= 1.
  int min_object_pixels = 1;

  void Validate() const;  ///< throws std::invalid_argument naming the field
};

struct ObjectScore {
  int label = 0;         ///< its ground-truth label
  int pixels = 0;        ///< its visible pixels
  int best_segment = 0;  ///< segment label of its largest-IoU segment, 0 if none overlaps it
  double best_iou = 0.0;
  bool found = false;       ///< best_iou >= the threshold, and the segment's best is it
  bool fragmented = false;  ///< two or more segments lie mostly inside it
};

struct SegmentScore {
  int label = 0;  ///< its label in the segment image
  int pixels = 0;
  int best_object = 0;  ///< ground-truth label of its largest-IoU object, 0 if none
  double best_iou = 0.0;
  bool finds = false;  ///< it finds best_object
  bool merge = false;  ///< it covers half or more of two or more objects
  /// Where it lies: the object holding most of its pixels (0 if none) and that share, and the
  /// share of its pixels on no scored object (background or an object too small to score).
  int main_object = 0;
  double main_object_share = 0.0;
  double background_share = 0.0;
};

/// Why a segment that finds no object is wrong: it lies mostly (more than half its pixels) inside
/// one object (a piece of it), mostly on the background, or across several without a majority.
enum class FalseSegmentKind { kNone, kObjectPiece, kBackground, kMixed };
FalseSegmentKind ClassifyFalseSegment(const SegmentScore& s);

struct SegmentationScore {
  std::vector<ObjectScore> objects;    ///< scored objects, by label
  std::vector<SegmentScore> segments;  ///< every segment, by label
  int found = 0;                       ///< objects found (= segments that find one)
  int merges = 0;                      ///< segments that are merges
  int fragmented = 0;                  ///< objects that are fragmented
  int false_pieces = 0;                ///< segments finding nothing, mostly inside one object
  int false_background = 0;            ///< segments finding nothing, mostly on the background
  int false_mixed = 0;                 ///< the other segments finding nothing
  double mean_iou = 0.0;               ///< over objects, the best IoU (0 when nothing overlaps)
  double min_iou = 0.0;                ///< the worst of those (0 without objects)

  int num_objects() const { return static_cast<int>(objects.size()); }
  int num_segments() const { return static_cast<int>(segments.size()); }
  /// 1 without objects / without segments (nothing to miss / nothing wrong).
  double recall() const;
  double precision() const;
};

/// Scores `segments` (0 = no segment, k = segment k) against `truth` (labels as the params say).
/// Throws std::invalid_argument for images of different sizes or bad params.
SegmentationScore ScoreSegmentation(std::span<const std::uint16_t> truth,
                                    std::span<const std::uint16_t> segments,
                                    const SegmentationScoreParams& params = {});

/// Totals over several scenes: recall and precision pooled over all their objects and segments.
struct SegmentationTotals {
  int scenes = 0;
  int objects = 0;
  int segments = 0;
  int found = 0;
  int merges = 0;
  int fragmented = 0;
  int false_pieces = 0;
  int false_background = 0;
  int false_mixed = 0;
  double min_recall = 1.0;  ///< the worst scene's recall

  void Add(const SegmentationScore& s);
  double recall() const { return objects ? static_cast<double>(found) / objects : 1.0; }
  double precision() const { return segments ? static_cast<double>(found) / segments : 1.0; }
};

}  // namespace pushgrasp::eval
