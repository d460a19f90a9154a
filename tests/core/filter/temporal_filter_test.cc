#include "pushgrasp/core/filter/temporal_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace pushgrasp {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A top-down grasp at p with the closing axis at `yaw` about the world z axis.
GraspHypothesis Grasp(const Eigen::Vector3f& p, float yaw, int segment = 1) {
  GraspHypothesis g;
  g.segment_id = segment;
  g.X_FG.linear() = (Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()) *
                     Eigen::AngleAxisf(kPi, Eigen::Vector3f::UnitX()))
                        .toRotationMatrix();
  g.X_FG.translation() = p;
  return g;
}

TEST(AngularDistanceTest, IsTheGeodesicAngle) {
  const Eigen::Matrix3f R = Grasp({0, 0, 0}, 0.3f).X_FG.linear();
  for (float a : {0.0f, 0.05f, 0.3f, 1.0f, 2.5f}) {
    const Eigen::Matrix3f Rb = R * Eigen::AngleAxisf(a, Eigen::Vector3f(1, 2, 2) / 3).matrix();
    EXPECT_NEAR(AngularDistance(R, Rb, false), a, 2e-3f) << a;
    EXPECT_NEAR(AngularDistance(Rb, R, false), a, 2e-3f) << a;
  }
}

TEST(AngularDistanceTest, HalfTurnAboutApproachIsZeroForTheSymmetricHand) {
  const Eigen::Matrix3f Ra = Grasp({0, 0, 0}, 0.2f).X_FG.linear();
  const Eigen::Matrix3f Rb = Grasp({0, 0, 0}, 0.2f + kPi).X_FG.linear();
  EXPECT_NEAR(AngularDistance(Ra, Rb, false), kPi, 1e-3f);
  EXPECT_NEAR(AngularDistance(Ra, Rb, true), 0.0f, 1e-3f);
  // A quarter turn is a different grasp either way; a small yaw near the wrap stays small.
  const Eigen::Matrix3f Rq = Grasp({0, 0, 0}, 0.2f + 0.5f * kPi).X_FG.linear();
  EXPECT_NEAR(AngularDistance(Ra, Rq, true), 0.5f * kPi, 1e-3f);
  const Eigen::Matrix3f R1 = Grasp({0, 0, 0}, 0.5f * kPi - 0.02f).X_FG.linear();
  const Eigen::Matrix3f R2 = Grasp({0, 0, 0}, -0.5f * kPi + 0.02f).X_FG.linear();
  EXPECT_NEAR(AngularDistance(R1, R2, true), 0.04f, 2e-3f);
  EXPECT_NEAR(AngularDistance(R1, R2, false), kPi - 0.04f, 2e-3f);
}

// Paper Fig. 3: a cluster of jittered hypotheses of one stone plus one outlier.
TEST(TemporalFilterTest, Figure3KeepsOneRepresentativeNearTheMedianAndDropsTheOutlier) {
  TemporalFilterParams params;
  TemporalFilterState state;
  std::mt19937_64 rng(5);
  std::normal_distribution<float> N(0.0f, 1.0f);
  const Eigen::Vector3f centre(0.4f, -0.1f, 0.02f);
  std::vector<Eigen::Vector3f> positions;
  for (int f = 0; f < 10; ++f) {
    std::vector<GraspHypothesis> frame;
    const Eigen::Vector3f p = centre + 0.004f * Eigen::Vector3f(N(rng), N(rng), 0.2f * N(rng));
    // S2's box axis is arbitrary up to a half turn: alternate between the equivalent poses.
    frame.push_back(Grasp(p, 0.7f + 0.02f * N(rng) + (f % 2 ? kPi : 0.0f)));
    positions.push_back(p);
    if (f == 6) frame.push_back(Grasp(centre + Eigen::Vector3f(0.06f, 0.0f, 0.0f), 0.1f));
    PushFrame(frame, params, &state);
  }
  std::vector<FilteredHypothesis> out;
  FilterHypotheses(params, &state, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].cluster_size, 10);
  EXPECT_GE(out[0].support, params.l_min);
  // The representative is close to the cluster's median position.
  std::vector<float> xs, ys;
  for (const auto& p : positions) {
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  const Eigen::Vector2f median(0.5f * (xs[4] + xs[5]), 0.5f * (ys[4] + ys[5]));
  EXPECT_LT((out[0].hypothesis.X_FG.translation().head<2>() - median).norm(), 0.006f);
}

TEST(TemporalFilterTest, WithoutSymmetryTheFlippedPosesSplit) {
  TemporalFilterParams params;
  params.half_turn_symmetric = false;
  params.l_min = 4;
  TemporalFilterState state;
  for (int f = 0; f < 10; ++f) {
    const GraspHypothesis g = Grasp({0.001f * f, 0, 0}, 0.7f + (f % 2 ? kPi : 0.0f));
    PushFrame(std::span(&g, 1), params, &state);
  }
  std::vector<FilteredHypothesis> out;
  FilterHypotheses(params, &state, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].cluster_size, 5);
  EXPECT_EQ(out[1].cluster_size, 5);
}

TEST(TemporalFilterTest, LMinDropsSparseClusters) {
  TemporalFilterParams params;
  TemporalFilterState state;
  for (int f = 0; f < 10; ++f) {
    std::vector<GraspHypothesis> frame = {Grasp({0, 0, 0}, 0.0f, 1)};
    if (f < 4) frame.push_back(Grasp({0.2f, 0, 0}, 0.0f, 2));  // seen in 4 of 10 frames only
    PushFrame(frame, params, &state);
  }
  std::vector<FilteredHypothesis> out;
  FilterHypotheses(params, &state, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].hypothesis.segment_id, 1);
  EXPECT_EQ(out[0].support, 10);
  params.l_min = 4;
  FilterHypotheses(params, &state, &out);
  EXPECT_EQ(out.size(), 2u);
}

TEST(TemporalFilterTest, RingBufferKeepsTheLastKappaFrames) {
  TemporalFilterParams params;
  params.kappa = 3;
  params.l_min = 1;
  TemporalFilterState state;
  for (int f = 0; f < 5; ++f) {
    const GraspHypothesis g = Grasp({0.1f * f, 0, 0}, 0.0f, f);
    PushFrame(std::span(&g, 1), params, &state);
  }
  EXPECT_EQ(state.num_frames, 3);
  std::vector<FilteredHypothesis> out;
  FilterHypotheses(params, &state, &out);
  ASSERT_EQ(out.size(), 3u);
  for (const auto& h : out) EXPECT_GE(h.hypothesis.segment_id, 2);
  EXPECT_EQ(out[0].frame_age, 0);
  EXPECT_EQ(out[0].hypothesis.segment_id, 4);
  ClearFrames(&state);
  FilterHypotheses(params, &state, &out);
  EXPECT_TRUE(out.empty());
}

TEST(TemporalFilterTest, NeighboursRespectEpsTAndEpsA) {
  TemporalFilterParams params;
  params.l_min = 1;
  TemporalFilterState state;
  const std::vector<GraspHypothesis> frame = {
      Grasp({0, 0, 0}, 0.0f),    Grasp({0.024f, 0, 0}, 0.0f),  // within eps_T
      Grasp({0.1f, 0, 0}, 0.0f), Grasp({0.126f, 0, 0}, 0.0f),  // 26 mm apart: separate
      Grasp({0.3f, 0, 0}, 0.0f), Grasp({0.3f, 0, 0}, 0.11f)};  // 0.11 rad apart: separate
  PushFrame(frame, params, &state);
  std::vector<FilteredHypothesis> out;
  FilterHypotheses(params, &state, &out);
  EXPECT_EQ(out.size(), 5u);
}

TEST(TemporalFilterTest, ManyHypothesesAcrossGridCells) {
  // A dense grid of hypotheses 10 mm apart: every interior one has the same support, clusters
  // chain into one, and the spatial hash finds neighbours across cell borders.
  TemporalFilterParams params;
  params.l_min = 1;
  TemporalFilterState state;
  std::vector<GraspHypothesis> frame;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) frame.push_back(Grasp({-0.15f + 0.01f * i, 0.01f * j, 0}, 0));
  }
  PushFrame(frame, params, &state);
  std::vector<FilteredHypothesis> out;
  FilterHypotheses(params, &state, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].cluster_size, 900);
  EXPECT_EQ(out[0].support, 21);  // the points of a 5x5 block within 25 mm: 21
}

TEST(TemporalFilterParamsTest, RejectsNonsense) {
  TemporalFilterParams p;
  p.eps_T_m = -0.01;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.kappa = 0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.eps_A_rad = 4.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
