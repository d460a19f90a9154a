#include "pushgrasp/reference/lccp_segmenter.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/reference/pcl_segmenter.h"
#include "testing/segmentation_score.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

using Box = testing::SyntheticObject;

// Two boxes side by side with touching faces, and a third one apart, at 640x480.
testing::SyntheticScene TouchingBoxes() {
  testing::SyntheticSceneParams p;
  p.flying_fraction = 0.0;
  p.objects = {Box{Box::Kind::kBox, {-0.03f, 0.0f}, 0.0f, {0.06f, 0.05f, 0.04f}},
               Box{Box::Kind::kBox, {0.03f, 0.0f}, 0.0f, {0.06f, 0.05f, 0.04f}},
               Box{Box::Kind::kBox, {0.0f, 0.15f}, 0.0f, {0.06f, 0.05f, 0.04f}}};
  return testing::MakeSyntheticScene(p);
}

TEST(LccpSegmenterTest, CutsTouchingBoxesThatEuclideanClusteringJoins) {
  const testing::SyntheticScene scene = TouchingBoxes();
  SegmentationResult euclid;
  PclSegmenter(SegmentationParams{}).Segment(scene.cloud_C, std::nullopt, &euclid);
  const int euclid_found = testing::ScoreSegmentation(scene.labels, 3, euclid, 0.5).matched;
  EXPECT_EQ(euclid_found, 1);

  LccpSegmenter lccp;
  EXPECT_EQ(lccp.name(), "lccp");
  SegmentationResult r;
  lccp.Segment(scene.cloud_C, std::nullopt, &r);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  const testing::SegmentationScore s = testing::ScoreSegmentation(scene.labels, 3, r, 0.5);
  // It cuts the pair apart: more objects found (both separated boxes when its supervoxels follow
  // the seam, 2 of 3 here: one of the pair comes in two pieces).
  EXPECT_GT(s.matched, euclid_found);
  EXPECT_GE(s.matched, 2);
  EXPECT_LE(r.segments.size(), 5u);
  EXPECT_EQ(r.labels.size(), scene.cloud_C.size());
  EXPECT_NEAR(r.plane_C.normal.dot(scene.plane_C.normal), 1.0f, 1e-3f);
  for (const Segment& seg : r.segments) {
    EXPECT_GE(seg.num_points(), SegmentationParams{}.cluster.min_points);
    for (const std::int32_t i : r.SegmentIndices(seg)) ASSERT_EQ(r.labels[i], seg.id);
  }
  // MakeSegmenter names it; the same cloud gives the same result (deterministic).
  SegmentationResult again;
  MakeSegmenter("lccp", SegmentationParams{})->Segment(scene.cloud_C, std::nullopt, &again);
  EXPECT_EQ(again.labels, r.labels);
}

TEST(LccpSegmenterTest, EmptyAndInvalidClouds) {
  LccpSegmenter lccp;
  SegmentationResult r;
  PointCloud nan;
  nan.width = 4;
  nan.height = 2;
  nan.points.assign(8, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  lccp.Segment(nan, std::nullopt, &r);
  EXPECT_EQ(r.status, SegmentationStatus::kNoValidPoints);
  EXPECT_EQ(r.labels.size(), 8u);
  PointCloud bad;
  bad.width = 3;
  bad.height = 3;
  bad.points.assign(4, Eigen::Vector3f::Zero());
  EXPECT_THROW(lccp.Segment(bad, std::nullopt, &r), std::invalid_argument);
}

TEST(LccpSegmenterTest, BadParamsNameTheField) {
  const auto says = [](const LccpParams& p, const std::string& field) {
    try {
      LccpSegmenter s(SegmentationParams{}, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  LccpParams p;
  p.voxel_resolution_m = 0.0;
  EXPECT_TRUE(says(p, "lccp.voxel_resolution_m"));
  p = {};
  p.seed_resolution_m = 0.001;
  EXPECT_TRUE(says(p, "lccp.seed_resolution_m"));
  p = {};
  p.concavity_tolerance_deg = 120.0;
  EXPECT_TRUE(says(p, "lccp.concavity_tolerance_deg"));
  p = {};
  p.k_factor = 2;
  EXPECT_TRUE(says(p, "lccp.k_factor"));
  SegmentationParams bad;
  bad.cluster.min_points = 0;
  EXPECT_THROW(LccpSegmenter(bad, LccpParams{}), std::invalid_argument);
  EXPECT_THROW(MakeSegmenter("nosuch", SegmentationParams{}), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
