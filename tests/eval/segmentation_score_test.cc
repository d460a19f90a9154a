#include "pushgrasp/eval/segmentation_score.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace pushgrasp::eval {
namespace {

// 4x4 images. Truth: object 1 is the top-left 2x2 block, object 2 the bottom-right one, object 3
// the single pixel at (0, 3); the rest is background.
const std::vector<std::uint16_t> kTruth = {1, 1, 0, 3,  //
                                           1, 1, 0, 0,  //
                                           0, 0, 2, 2,  //
                                           0, 0, 2, 2};

TEST(SegmentationScoreTest, HandComputedRecallAndPrecision) {
  // Segment 5 = 3 pixels of object 1 (IoU 3/4), segment 7 = object 2 plus 2 background pixels
  // (IoU 4/6), segment 9 = 2 background pixels only.
  const std::vector<std::uint16_t> seg = {5, 5, 9, 0,  //
                                          5, 0, 9, 0,  //
                                          0, 7, 7, 7,  //
                                          0, 7, 7, 7};
  const SegmentationScore s = ScoreSegmentation(kTruth, seg);
  ASSERT_EQ(s.num_objects(), 3);
  ASSERT_EQ(s.num_segments(), 3);
  EXPECT_EQ(s.found, 2);  // objects 1 and 2; object 3 has no segment
  EXPECT_DOUBLE_EQ(s.recall(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.precision(), 2.0 / 3.0);
  EXPECT_EQ(s.objects[0].best_segment, 5);
  EXPECT_DOUBLE_EQ(s.objects[0].best_iou, 0.75);
  EXPECT_DOUBLE_EQ(s.objects[1].best_iou, 4.0 / 6.0);
  EXPECT_FALSE(s.objects[2].found);
  EXPECT_DOUBLE_EQ(s.min_iou, 0.0);
  EXPECT_DOUBLE_EQ(s.mean_iou, (0.75 + 4.0 / 6.0) / 3.0);
  EXPECT_FALSE(s.segments[2].finds);
  EXPECT_EQ(s.merges, 0);
  EXPECT_EQ(s.fragmented, 0);

  // A stricter threshold loses object 2 (IoU 0.67 < 0.7); leaving out one-pixel objects drops 3.
  SegmentationScoreParams p;
  p.iou_threshold = 0.7;
  p.min_object_pixels = 2;
  const SegmentationScore strict = ScoreSegmentation(kTruth, seg, p);
  EXPECT_EQ(strict.num_objects(), 2);
  EXPECT_EQ(strict.found, 1);
  EXPECT_DOUBLE_EQ(strict.recall(), 0.5);
  EXPECT_DOUBLE_EQ(strict.precision(), 1.0 / 3.0);
}

TEST(SegmentationScoreTest, CountsMergesAndFragments) {
  // Segment 1 covers all of objects 1 and 2 (a merge that finds neither: IoU 4/8); object 3 is
  // not touched. Then object 1 split into segments 2 and 3 (fragmented, neither finds it).
  const std::vector<std::uint16_t> merged = {1, 1, 0, 0,  //
                                             1, 1, 0, 0,  //
                                             0, 0, 1, 1,  //
                                             0, 0, 1, 1};
  const SegmentationScore m = ScoreSegmentation(kTruth, merged);
  EXPECT_EQ(m.merges, 1);
  EXPECT_TRUE(m.segments[0].merge);
  EXPECT_EQ(m.found, 1);  // IoU exactly 0.5 with object 1 (the first best) counts
  EXPECT_EQ(m.fragmented, 0);

  const std::vector<std::uint16_t> split = {2, 2, 0, 0,  //
                                            3, 3, 0, 0,  //
                                            0, 0, 0, 0,  //
                                            0, 0, 0, 0};
  const SegmentationScore f = ScoreSegmentation(kTruth, split);
  EXPECT_EQ(f.fragmented, 1);
  EXPECT_TRUE(f.objects[0].fragmented);
  EXPECT_EQ(f.found, 1);  // IoU 2/4 = 0.5
  EXPECT_EQ(f.merges, 0);
}

TEST(SegmentationScoreTest, BackgroundLabelsBelowTheFirstObjectLabel) {
  // Sim labels: 1-3 are bed and walls, stones from 100.
  const std::vector<std::uint16_t> truth = {1, 1, 100, 100, 3, 3, 101, 101};
  const std::vector<std::uint16_t> seg = {1, 1, 2, 2, 0, 0, 3, 3};
  SegmentationScoreParams p;
  p.first_object_label = 100;
  const SegmentationScore s = ScoreSegmentation(truth, seg, p);
  EXPECT_EQ(s.num_objects(), 2);
  EXPECT_EQ(s.found, 2);
  EXPECT_DOUBLE_EQ(s.precision(), 2.0 / 3.0);  // segment 1 lies on the bed
}

TEST(SegmentationScoreTest, EmptyImagesScorePerfect) {
  const std::vector<std::uint16_t> zero(4, 0);
  const SegmentationScore s = ScoreSegmentation(zero, zero);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
}

TEST(SegmentationScoreTest, TotalsPoolScenes) {
  const std::vector<std::uint16_t> seg = {5, 5, 9, 0, 5, 0, 9, 0, 0, 7, 7, 7, 0, 7, 7, 7};
  SegmentationTotals t;
  t.Add(ScoreSegmentation(kTruth, kTruth));  // perfect: 3 of 3
  t.Add(ScoreSegmentation(kTruth, seg));     // 2 of 3 objects, 2 of 3 segments
  EXPECT_EQ(t.scenes, 2);
  EXPECT_DOUBLE_EQ(t.recall(), 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(t.precision(), 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(t.min_recall, 2.0 / 3.0);
}

TEST(SegmentationScoreTest, BadInputThrows) {
  const std::vector<std::uint16_t> small(3, 0);
  EXPECT_THROW(ScoreSegmentation(kTruth, small), std::invalid_argument);
  SegmentationScoreParams p;
  p.iou_threshold = 0.4;
  EXPECT_THROW(ScoreSegmentation(kTruth, kTruth, p), std::invalid_argument);
  p = {};
  p.first_object_label = 0;
  EXPECT_THROW(ScoreSegmentation(kTruth, kTruth, p), std::invalid_argument);
  p = {};
  p.min_object_pixels = 0;
  EXPECT_THROW(ScoreSegmentation(kTruth, kTruth, p), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::eval
