#include "pushgrasp/sim/stone_watch.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace pushgrasp::sim {
namespace {

StoneTruth At(int index, const Eigen::Vector3d& p_W, bool in_workspace, bool in_container = false) {
  StoneTruth s;
  s.index = index;
  s.X_WS.translation() = p_W;
  s.in_workspace = in_workspace;
  s.in_container = in_container;
  return s;
}

GroundTruth Scene(double t, std::vector<StoneTruth> stones) {
  GroundTruth gt;
  gt.time_s = t;
  gt.stones = std::move(stones);
  return gt;
}

TEST(StoneWatchTest, ClassifiesByContainerThenBedThenHeight) {
  const StoneWatch w(0.75);
  EXPECT_EQ(w.Classify(At(0, {0.7, 0, 0.76}, true), false), StonePlace::kBed);
  EXPECT_EQ(w.Classify(At(0, {0.7, 0, 0.76}, true), true), StonePlace::kContainer);
  EXPECT_EQ(w.Classify(At(0, {0.2, -0.6, 0.78}, false, true), false), StonePlace::kContainer);
  EXPECT_EQ(w.Classify(At(0, {0.3, -0.5, 0.95}, false), false), StonePlace::kElsewhere);
  EXPECT_EQ(w.Classify(At(0, {0.3, -0.5, 0.71}, false), false), StonePlace::kElsewhere);
  EXPECT_EQ(w.Classify(At(0, {0.3, -0.5, 0.69}, false), false), StonePlace::kLost);
}

TEST(StoneWatchTest, ReportsEachLossOnceWithTheLastPlaceAndWhenItLeftIt) {
  StoneWatch w(0.75);
  EXPECT_TRUE(
      w.Update(Scene(1.0, {At(0, {0.7, 0, 0.76}, true), At(1, {0.8, 0, 0.76}, true)}), {}).empty());
  // Stone 0 lands in the robot's container; stone 1 is carried off the bed.
  EXPECT_TRUE(
      w.Update(Scene(2.0, {At(0, {-0.2, -0.3, 0.82}, false), At(1, {0.4, -0.5, 1.0}, false)}), {0})
          .empty());
  // Stone 0 bounces out and stone 1 falls from the hand, both to the floor.
  const auto lost =
      w.Update(Scene(3.0, {At(0, {-0.6, -0.3, 0.02}, false), At(1, {0.4, -0.5, 0.02}, false)}), {});
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[0].stone, 0);
  EXPECT_EQ(lost[0].from, StonePlace::kContainer);
  EXPECT_DOUBLE_EQ(lost[0].left_s, 2.0);
  EXPECT_DOUBLE_EQ(lost[0].lost_s, 3.0);
  EXPECT_EQ(lost[1].stone, 1);
  EXPECT_EQ(lost[1].from, StonePlace::kBed);
  EXPECT_DOUBLE_EQ(lost[1].left_s, 1.0);
  EXPECT_NEAR(lost[1].p_W.z(), 0.02, 1e-12);
  // Still on the floor: not reported again.
  EXPECT_TRUE(
      w.Update(Scene(4.0, {At(0, {-0.6, -0.3, 0.02}, false), At(1, {0.4, -0.5, 0.02}, false)}), {})
          .empty());
}

TEST(StoneWatchTest, AStoneFirstSeenOnTheFloorIsLostAtOnce) {
  StoneWatch w(0.75);
  const auto lost = w.Update(Scene(5.0, {At(2, {0.3, -0.5, 0.02}, false)}), {});
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].stone, 2);
  EXPECT_DOUBLE_EQ(lost[0].left_s, 5.0);
  EXPECT_DOUBLE_EQ(lost[0].lost_s, 5.0);
}

TEST(StoneWatchTest, RejectsNonsense) {
  StoneWatchParams p;
  p.lost_below_bed_m = 0.0;
  EXPECT_THROW(StoneWatch(0.75, p), std::invalid_argument);
  StoneWatch w(0.75);
  EXPECT_THROW(w.Update(Scene(0.0, {At(-1, {0, 0, 0}, false)}), {}), std::invalid_argument);
}

// In the physics: a settled stone lifted off the bed and let go beyond the bed's front wall falls
// to the floor and is reported lost from the bed.
TEST(StoneWatchTest, SeesAStoneFallOffTheBedInTheSimulation) {
  ScenarioParams p = ScenarioPreset("single");
  Simulation sim(BuildScenarioWorld(p));
  sim.Settle(p);
  const BedParams& bed = sim.spec().params.bed;
  StoneWatch w(bed.surface_z_m);
  ASSERT_TRUE(w.Update(sim.Truth(), {}).empty());
  const double left_s = sim.Truth().time_s;
  const int b = mj_name2id(sim.model(), mjOBJ_BODY, sim.spec().stones[0].name.c_str());
  ASSERT_GE(b, 0);
  mjtNum* q = sim.data()->qpos + sim.model()->jnt_qposadr[sim.model()->body_jntadr[b]];
  q[0] = bed.center_x_m - 0.5 * bed.length_m - 0.3;
  q[2] = bed.surface_z_m + 0.2;
  std::vector<StoneLoss> lost;
  for (int i = 0; i < 100 && lost.empty(); ++i) {
    sim.Step(10);
    lost = w.Update(sim.Truth(Simulation::TruthDetail::kPlaces), {});
  }
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].stone, 0);
  EXPECT_EQ(lost[0].from, StonePlace::kBed);
  EXPECT_DOUBLE_EQ(lost[0].left_s, left_s);
  EXPECT_GT(lost[0].lost_s, left_s);
  EXPECT_LT(lost[0].p_W.z(), bed.surface_z_m - 0.05);
}

}  // namespace
}  // namespace pushgrasp::sim
