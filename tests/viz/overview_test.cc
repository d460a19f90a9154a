#include "pushgrasp/viz/overview.h"

#include <gtest/gtest.h>

#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/viz/draw.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp::viz {
namespace {

int Count(const RgbImage& img, Rgb c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) n += GetPixel(img, x, y) == c;
  }
  return n;
}

struct Fixture {
  testing::SyntheticScene scene;
  SegmentationResult seg;
  GraspResult grasps;
};

Fixture Make(int w, int h) {
  testing::SyntheticSceneParams p;
  p.width = w;
  p.height = h;
  p.num_objects = 4;
  Fixture f{testing::MakeSyntheticScene(p), {}, {}};
  OrganizedSegmenter segmenter;
  segmenter.Segment(f.scene.cloud_C, std::nullopt, &f.seg);
  GraspWorkspace ws;
  GenerateHypotheses(f.seg, GraspParams{}, &ws, &f.grasps);
  return f;
}

TEST(OverviewTest, DrawsBoxesAndGraspsInImageSpace) {
  const Fixture f = Make(320, 240);
  ASSERT_EQ(f.seg.segments.size(), 4u);
  OverviewInput in;
  in.cloud_C = &f.scene.cloud_C;
  in.intrinsics = &f.scene.intrinsics;
  in.segmentation = &f.seg;
  in.grasps = &f.grasps;
  const RgbImage img = RenderOverview(in);
  EXPECT_EQ(img.width, 640);  // small images are scaled up for reading
  EXPECT_GT(img.height, 480);
  EXPECT_GT(Count(img, kGreen), 200);  // box outlines of graspable stones
  EXPECT_GT(Count(img, kBlue), 20);    // grasp axes
  // The pixels of a segment are tinted with its label colour (not grey).
  const Segment& s = f.seg.segments[0];
  int tinted = 0;
  for (std::int32_t i : f.seg.SegmentIndices(s)) {
    const Rgb c = GetPixel(img, 2 * (i % 320), 2 * (i / 320));
    tinted += !(c[0] == c[1] && c[1] == c[2]);
  }
  EXPECT_GT(tinted, s.num_points() * 8 / 10);
}

TEST(OverviewTest, DrawsTheDecisionOfThePipeline) {
  const Fixture f = Make(320, 240);
  Decision d;
  d.type = ActionType::kPush;
  const Segment& s = f.seg.segments[0];
  d.push.start_W = s.centroid_C.cast<double>() + Eigen::Vector3d(-0.08, 0, 0);
  d.push.end_W = s.centroid_C.cast<double>() + Eigen::Vector3d(0.08, 0, 0);
  for (std::size_t i = 0; i < f.grasps.hypotheses.size(); ++i) {
    Candidate c;
    c.hypothesis.hypothesis = f.grasps.hypotheses[i];
    c.status = i % 2 ? CandidateStatus::kExecutable : CandidateStatus::kNearFailed;
    d.selection.candidates.push_back(c);
  }
  OverviewInput in;
  in.cloud_C = &f.scene.cloud_C;
  in.intrinsics = &f.scene.intrinsics;
  in.segmentation = &f.seg;
  in.decision = &d;  // X_WC = identity: W is the camera frame here
  const RgbImage img = RenderOverview(in);
  EXPECT_GT(Count(img, kYellow), 200);  // the push arrow
  EXPECT_GT(Count(img, kRed), 20);      // theta' elements that are not executable
  EXPECT_GT(Count(img, kGreen), 20);
}

TEST(OverviewTest, UnorganizedCloudsGetATopView) {
  Fixture f = Make(320, 240);
  PointCloud flat{static_cast<int>(f.scene.cloud_C.size()), 1, f.scene.cloud_C.points};
  OverviewInput in;
  in.cloud_C = &flat;
  in.segmentation = &f.seg;
  in.grasps = &f.grasps;
  const RgbImage img = RenderOverview(in);
  EXPECT_GT(img.width, 100);
  EXPECT_GT(Count(img, kGreen), 100);
}

TEST(OverviewTest, MissingInputsAreErrors) {
  const Fixture f = Make(160, 120);
  OverviewInput in;
  EXPECT_THROW(RenderOverview(in), std::invalid_argument);
  in.cloud_C = &f.scene.cloud_C;
  in.segmentation = &f.seg;
  EXPECT_THROW(RenderOverview(in), std::invalid_argument);  // organized without intrinsics
}

TEST(OverviewTest, PictureSizeIsBoundedForAnyCloudShape) {
  // An 8x40000 frame used to be scaled to 640 x 3.2 million pixels (6 GB).
  for (const auto& [w, h] : {std::pair{8, 40000}, std::pair{40000, 8}, std::pair{3000, 3000}}) {
    PointCloud cloud;
    cloud.width = w;
    cloud.height = h;
    cloud.points.assign(static_cast<std::size_t>(w) * h, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
    SegmentationResult seg;
    const CameraIntrinsics k{w, h, 500.0, 500.0, 0.5 * w, 0.5 * h};
    OverviewInput in;
    in.cloud_C = &cloud;
    in.intrinsics = &k;
    in.segmentation = &seg;
    const RgbImage img = RenderOverview(in);
    EXPECT_LE(img.width, kMaxOverviewSide) << w << "x" << h;
    EXPECT_LE(img.height, kMaxOverviewSide + 22) << w << "x" << h;
    EXPECT_GE(img.width, 1);
  }
}

}  // namespace
}  // namespace pushgrasp::viz
