#include "testing/segmentation_score.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace pushgrasp::testing {
namespace {

// A 4x4 image with region 1 in the top-left 2x2 block and region 2 in the bottom-right one.
struct Fixture {
  PointCloud cloud;
  std::vector<std::uint16_t> labels = {1, 1, 0, 0, 1, 1, 0, 0, 0, 0, 2, 2, 0, 0, 2, 2};

  Fixture() {
    cloud.width = 4;
    cloud.height = 4;
    cloud.points.assign(16, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  }
};

TEST(SegmentationScoreTest, MatchesByPixelIou) {
  Fixture f;
  SegmentationResult r;
  const std::vector<std::int32_t> a = {0, 1, 4}, b = {10, 11, 14, 15}, c = {3};
  AppendSegment(f.cloud, a, &r);
  AppendSegment(f.cloud, b, &r);
  AppendSegment(f.cloud, c, &r);

  const SegmentationScore strict = ScoreSegmentation(f.labels, 2, r, 0.8);
  EXPECT_EQ(strict.num_regions, 2);
  EXPECT_EQ(strict.num_segments, 3);
  EXPECT_EQ(strict.matched, 1);
  ASSERT_EQ(strict.matches.size(), 3u);
  EXPECT_EQ(strict.matches[0].segment_id, 1);
  EXPECT_EQ(strict.matches[0].region, 1);
  EXPECT_DOUBLE_EQ(strict.matches[0].iou, 0.75);
  EXPECT_EQ(strict.matches[1].region, 2);
  EXPECT_DOUBLE_EQ(strict.matches[1].iou, 1.0);
  EXPECT_EQ(strict.matches[2].region, 0);
  EXPECT_DOUBLE_EQ(strict.matches[2].iou, 0.0);
  EXPECT_DOUBLE_EQ(strict.mean_iou, 0.875);
  EXPECT_DOUBLE_EQ(strict.min_iou, 0.75);

  EXPECT_EQ(ScoreSegmentation(f.labels, 2, r, 0.5).matched, 2);
}

TEST(SegmentationScoreTest, MissedRegionScoresZero) {
  Fixture f;
  SegmentationResult r;
  const std::vector<std::int32_t> b = {10, 11, 14, 15};
  AppendSegment(f.cloud, b, &r);
  const SegmentationScore s = ScoreSegmentation(f.labels, 2, r);
  EXPECT_EQ(s.matched, 1);
  EXPECT_DOUBLE_EQ(s.mean_iou, 0.5);
  EXPECT_DOUBLE_EQ(s.min_iou, 0.0);
}

TEST(SegmentationScoreTest, MapsUnorganizedIndicesToPixels) {
  Fixture f;
  PointCloud flat;
  flat.points.assign(4, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  flat.width = 4;
  flat.height = 1;
  const std::vector<int> to_pixel = {0, 1, 4, 5};
  SegmentationResult r;
  const std::vector<std::int32_t> all = {0, 1, 2, 3};
  AppendSegment(flat, all, &r);
  const SegmentationScore s = ScoreSegmentation(f.labels, 2, r, 0.8, to_pixel);
  EXPECT_EQ(s.matches[0].region, 1);
  EXPECT_DOUBLE_EQ(s.matches[0].iou, 1.0);
}

TEST(SegmentationScoreTest, BadInputThrows) {
  Fixture f;
  SegmentationResult r;
  EXPECT_THROW(ScoreSegmentation(f.labels, 2, r, 0.4), std::invalid_argument);
  EXPECT_THROW(ScoreSegmentation(f.labels, 1, r), std::invalid_argument);
  const std::vector<std::int32_t> outside = {16};
  PointCloud big;
  big.points.assign(17, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  big.width = 17;
  big.height = 1;
  AppendSegment(big, outside, &r);
  EXPECT_THROW(ScoreSegmentation(f.labels, 2, r), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::testing
