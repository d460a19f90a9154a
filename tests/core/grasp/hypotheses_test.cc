#include "pushgrasp/core/grasp/hypotheses.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "pushgrasp/core/perception/organized_segmenter.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

// Points on the top face and the four sides of a box standing on z = 0 in the plane frame.
std::vector<Eigen::Vector3f> BoxSurface(const Eigen::Vector2f& c, float yaw, float l, float w,
                                        float h, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> U(-0.5f, 0.5f);
  const Eigen::Rotation2Df R(yaw);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2f q(U(rng) * l, U(rng) * w);
    float z = h;
    if (i % 3 == 1) {  // a side wall
      q.x() = (i % 2 ? 0.5f : -0.5f) * l;
      z = (U(rng) + 0.5f) * h;
    }
    const Eigen::Vector2f xy = c + R * q;
    pts.emplace_back(xy.x(), xy.y(), z);
  }
  return pts;
}

TEST(FitSegmentBoxTest, RecoversBoxWithinFiveMillimetres) {
  GraspParams params;
  GraspWorkspace ws;
  const auto pts = BoxSurface({0.1f, -0.2f}, 0.6f, 0.07f, 0.04f, 0.03f, 3000, 1);
  const SegmentBox box = FitSegmentBox(1, pts, params, &ws);
  EXPECT_EQ(box.verdict, BoxVerdict::kGraspable);
  EXPECT_NEAR(box.raw.footprint.length, 0.07f, 1e-4f);
  EXPECT_NEAR(box.raw.footprint.width, 0.04f, 1e-4f);
  EXPECT_NEAR(box.raw.height, 0.03f, 1e-4f);
  EXPECT_NEAR(box.trimmed.footprint.length, 0.07f, 0.005f);
  EXPECT_NEAR(box.trimmed.footprint.width, 0.04f, 0.005f);
  EXPECT_NEAR(box.trimmed.height, 0.03f, 0.005f);
  EXPECT_NEAR(box.trimmed.footprint.yaw, 0.6f, 0.02f);
}

TEST(FitSegmentBoxTest, TrimmingShrinksABoxInflatedByOutliers) {
  GraspParams params;
  GraspWorkspace ws;
  auto pts = BoxSurface({0.0f, 0.0f}, 0.0f, 0.06f, 0.04f, 0.03f, 2000, 2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  for (int i = 0; i < 40; ++i) {  // 2 % flying pixels up to 4 cm off the box
    pts.emplace_back(0.03f + 0.04f * std::abs(U(rng)), 0.02f * U(rng), 0.03f + 0.02f * U(rng));
  }
  const SegmentBox box = FitSegmentBox(1, pts, params, &ws);
  EXPECT_GT(box.raw.footprint.length, 0.06f + 0.02f);
  EXPECT_GT(box.raw.height, 0.03f + 0.01f);
  EXPECT_NEAR(box.trimmed.footprint.length, 0.06f, 0.005f);
  EXPECT_NEAR(box.trimmed.height, 0.03f, 0.005f);
  params.trim_fraction = 0.0;
  const SegmentBox untrimmed = FitSegmentBox(1, pts, params, &ws);
  EXPECT_FLOAT_EQ(untrimmed.trimmed.footprint.length, untrimmed.raw.footprint.length);
}

TEST(FitSegmentBoxTest, VerdictsFollowTheHand) {
  GraspParams params;
  GraspWorkspace ws;
  auto verdict = [&](float l, float w, float h) {
    return FitSegmentBox(1, BoxSurface({0, 0}, 0.3f, l, w, h, 2000, 4), params, &ws).verdict;
  };
  EXPECT_EQ(verdict(0.05f, 0.04f, 0.03f), BoxVerdict::kGraspable);
  EXPECT_EQ(verdict(0.20f, 0.15f, 0.05f), BoxVerdict::kTooWide);
  EXPECT_EQ(verdict(0.25f, 0.06f, 0.05f), BoxVerdict::kTooWide);  // longer than max_length_m
  EXPECT_EQ(verdict(0.05f, 0.04f, 0.20f), BoxVerdict::kTooTall);
  EXPECT_EQ(verdict(0.05f, 0.04f, 0.005f), BoxVerdict::kTooSmall);
  const std::vector<Eigen::Vector3f> few(5, Eigen::Vector3f(0, 0, 0.02f));
  EXPECT_EQ(FitSegmentBox(1, few, params, &ws).verdict, BoxVerdict::kTooFewPoints);
}

SegmentationResult OneSegment(const std::vector<Eigen::Vector3f>& pts_P,
                              const Eigen::Isometry3f& X_CP) {
  SegmentationResult seg;
  seg.status = SegmentationStatus::kOk;
  seg.X_CP = X_CP;
  PointCloud cloud{static_cast<int>(pts_P.size()), 1, {}};
  std::vector<std::int32_t> idx;
  for (std::size_t i = 0; i < pts_P.size(); ++i) {
    cloud.points.push_back(X_CP * pts_P[i]);
    idx.push_back(static_cast<std::int32_t>(i));
  }
  AppendSegment(cloud, idx, &seg);
  return seg;
}

TEST(GenerateHypothesesTest, PosesAtBoxCentreWithApproachIntoThePlane) {
  Eigen::Isometry3f X_CP = Eigen::Isometry3f::Identity();
  X_CP.linear() = Eigen::AngleAxisf(2.6f, Eigen::Vector3f(1, 0.2f, 0).normalized()).matrix();
  X_CP.translation() = Eigen::Vector3f(0.05f, 0.1f, 0.8f);
  const auto pts = BoxSurface({0.02f, 0.03f}, 0.4f, 0.06f, 0.045f, 0.035f, 3000, 5);
  const SegmentationResult seg = OneSegment(pts, X_CP);
  GraspParams params;
  params.canonical_yaw_when_free = false;  // the box's own axes
  GraspWorkspace ws;
  GraspResult result;
  GenerateHypotheses(seg, params, &ws, &result);
  ASSERT_EQ(result.boxes.size(), 1u);
  ASSERT_EQ(result.hypotheses.size(), 2u);  // 6 cm fits the 10 cm opening too
  const Eigen::Vector3f normal_C = X_CP.linear().col(2);
  for (const GraspHypothesis& g : result.hypotheses) {
    EXPECT_EQ(g.segment_id, 1);
    EXPECT_TRUE(g.X_FG.linear().col(2).isApprox(-normal_C, 1e-5f));
    EXPECT_NEAR(g.X_FG.linear().determinant(), 1.0f, 1e-5f);
    const Eigen::Vector3f c_P = X_CP.inverse() * g.X_FG.translation();
    EXPECT_NEAR(c_P.x(), 0.02f, 0.003f);
    EXPECT_NEAR(c_P.y(), 0.03f, 0.003f);
    EXPECT_NEAR(c_P.z(), 0.5f * g.box.height, 1e-5f);
  }
  EXPECT_NEAR(result.hypotheses[0].opening_m, 0.045f, 0.005f);
  EXPECT_NEAR(result.hypotheses[1].opening_m, 0.06f, 0.005f);
  // The closing axis of the first hypothesis is across the box width.
  const Eigen::Vector3f x_P = X_CP.linear().transpose() * result.hypotheses[0].X_FG.linear().col(0);
  EXPECT_NEAR(std::abs(x_P.dot(Eigen::Vector3f(-std::sin(0.4f), std::cos(0.4f), 0))), 1.0f, 0.01f);

  params.both_orientations = false;
  GenerateHypotheses(seg, params, &ws, &result);
  EXPECT_EQ(result.hypotheses.size(), 1u);
}

TEST(GenerateHypothesesTest, SmallBoxesGetTheCanonicalYawWhateverTheirOwn) {
  GraspWorkspace ws;
  GraspResult a, b;
  // A 3.5 x 2.8 cm stone seen at two yaws: its diagonal (4.5 cm) fits the 10 cm opening.
  GenerateHypotheses(OneSegment(BoxSurface({0, 0}, 0.3f, 0.035f, 0.028f, 0.03f, 2000, 7),
                                Eigen::Isometry3f::Identity()),
                     GraspParams{}, &ws, &a);
  GenerateHypotheses(OneSegment(BoxSurface({0, 0}, -1.0f, 0.035f, 0.028f, 0.03f, 2000, 8),
                                Eigen::Isometry3f::Identity()),
                     GraspParams{}, &ws, &b);
  ASSERT_EQ(a.hypotheses.size(), 2u);
  ASSERT_EQ(b.hypotheses.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(a.hypotheses[k].X_FG.linear().isApprox(b.hypotheses[k].X_FG.linear(), 1e-5f));
  }
  EXPECT_NEAR(std::abs(a.hypotheses[0].X_FG.linear().col(0).x()), 1.0f, 1e-6f);  // along P's x
  // The opening is the footprint's extent along the closing axis.
  const float c = std::cos(0.3f), s = std::sin(0.3f);
  EXPECT_NEAR(a.hypotheses[0].opening_m, 0.035f * c + 0.028f * s, 0.004f);
}

// A 3.5 x 2.8 cm stone at yaw 0.3 rad gets the canonical hypotheses along P's x and y: the one
// along y closes 0.3 rad off its width axis, the one along x 1.27 rad off it.
TEST(GenerateHypothesesTest, EachHypothesisKnowsHowFarItClosesFromTheFootprintsWidth) {
  GraspWorkspace ws;
  GraspResult r;
  GenerateHypotheses(OneSegment(BoxSurface({0, 0}, 0.3f, 0.035f, 0.028f, 0.03f, 2000, 7),
                                Eigen::Isometry3f::Identity()),
                     GraspParams{}, &ws, &r);
  ASSERT_EQ(r.hypotheses.size(), 2u);
  EXPECT_NEAR(r.hypotheses[0].closing_to_width_rad, 0.5f * M_PI - 0.3f, 0.05f);
  EXPECT_NEAR(r.hypotheses[1].closing_to_width_rad, 0.3f, 0.05f);
  // The box's own axes: across the width exactly, then along the length.
  GraspParams own;
  own.canonical_yaw_when_free = false;
  GenerateHypotheses(OneSegment(BoxSurface({0, 0}, -1.0f, 0.045f, 0.03f, 0.03f, 2000, 9),
                                Eigen::Isometry3f::Identity()),
                     own, &ws, &r);
  ASSERT_EQ(r.hypotheses.size(), 2u);
  EXPECT_NEAR(r.hypotheses[0].closing_to_width_rad, 0.0f, 1e-3f);
  EXPECT_NEAR(r.hypotheses[1].closing_to_width_rad, 0.5f * M_PI, 1e-3f);
}

TEST(GenerateHypothesesTest, LongStoneGetsOneOrientationOnly) {
  const auto pts = BoxSurface({0, 0}, 0.0f, 0.12f, 0.04f, 0.03f, 3000, 6);
  const SegmentationResult seg = OneSegment(pts, Eigen::Isometry3f::Identity());
  GraspWorkspace ws;
  GraspResult result;
  GenerateHypotheses(seg, GraspParams{}, &ws, &result);
  ASSERT_EQ(result.hypotheses.size(), 1u);
  EXPECT_NEAR(result.hypotheses[0].opening_m, 0.04f, 0.005f);
}

TEST(GenerateHypothesesTest, BoxesOfSyntheticSceneWithinFiveMillimetres) {
  testing::SyntheticSceneParams sp;
  sp.width = 640;
  sp.height = 480;
  sp.seed = 21;
  sp.num_objects = 0;
  // Place boxes around the point of the plane on the optical axis.
  const Eigen::Isometry3f X_CP = testing::MakeSyntheticScene(sp).X_CP;
  const Eigen::Vector2f c =
      (X_CP.inverse() * Eigen::Vector3f(0, 0, static_cast<float>(sp.distance_m))).head<2>();
  using Kind = testing::SyntheticObject::Kind;
  sp.objects = {{Kind::kBox, c + Eigen::Vector2f(-0.12f, -0.1f), 0.3f, {0.07f, 0.05f, 0.04f}},
                {Kind::kBox, c + Eigen::Vector2f(0.1f, 0.08f), -0.9f, {0.06f, 0.03f, 0.03f}},
                {Kind::kBox, c + Eigen::Vector2f(0.1f, -0.12f), 1.2f, {0.05f, 0.045f, 0.05f}}};
  const auto scene = testing::MakeSyntheticScene(sp);
  OrganizedSegmenter segmenter;
  SegmentationResult seg;
  segmenter.Segment(scene.cloud_C, std::nullopt, &seg);
  ASSERT_EQ(seg.segments.size(), 3u);
  GraspWorkspace ws;
  GraspResult result;
  GenerateHypotheses(seg, GraspParams{}, &ws, &result);
  for (const SegmentBox& b : result.boxes) {
    // Match the box to the nearest true object by footprint centre (plane frames differ in yaw).
    const Eigen::Vector3f c_C = seg.X_CP * b.trimmed.center_P();
    const Eigen::Vector3f c_P = scene.X_CP.inverse() * c_C;
    const testing::SyntheticObject* best = nullptr;
    for (const auto& o : scene.objects) {
      if (!best || (o.center_P - c_P.head<2>()).norm() < (best->center_P - c_P.head<2>()).norm()) {
        best = &o;
      }
    }
    ASSERT_NE(best, nullptr);
    EXPECT_LT((best->center_P - c_P.head<2>()).norm(), 0.005f);
    EXPECT_NEAR(b.raw.footprint.length, best->size.x(), 0.005f) << "segment " << b.segment_id;
    EXPECT_NEAR(b.raw.footprint.width, best->size.y(), 0.005f) << "segment " << b.segment_id;
    // Trimming alpha of the points off each end of an axis shrinks a uniformly sampled extent by
    // about 2 alpha of it (the paper's method; its box is meant to be conservative).
    const float a = static_cast<float>(GraspParams{}.trim_fraction);
    for (int k = 0; k < 2; ++k) {
      const float got = k == 0 ? b.trimmed.footprint.length : b.trimmed.footprint.width;
      const float truth = best->size(k);
      EXPECT_LE(got, truth + 0.003f) << "segment " << b.segment_id << " axis " << k;
      EXPECT_GE(got, truth * (1 - 2 * a) - 0.003f) << "segment " << b.segment_id << " axis " << k;
    }
    EXPECT_NEAR(b.trimmed.height, best->size.z(), 0.005f) << "segment " << b.segment_id;
  }
}

TEST(GraspParamsTest, ValidationNamesTheField) {
  GraspParams p;
  p.trim_fraction = 0.6;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trim_fraction"), std::string::npos);
  }
  p = {};
  p.hand.max_height_m = 0.001;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hand.max_height_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace pushgrasp
