#include "pushgrasp/sim/simulation.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace pushgrasp::sim {
namespace {

// After settling: every stone slower than the scenario's rest speed, sunk at most kMaxSink into
// the gravel, and over the bed.
constexpr double kMaxSink = 0.003;

void ExpectSettled(const ScenarioParams& p, const Simulation& sim, const SettleReport& r) {
  EXPECT_EQ(r.buffer_overflows, 0) << p.name << " seed " << p.seed;
  EXPECT_TRUE(r.at_rest) << p.name << " seed " << p.seed << ": max speed " << r.max_speed_mps;
  const GroundTruth gt = sim.Truth();
  ASSERT_EQ(gt.stones.size(), sim.spec().stones.size());
  for (const StoneTruth& s : gt.stones) {
    EXPECT_LT(s.speed_mps, p.rest_speed_mps) << p.name << " seed " << p.seed << " " << s.name;
    EXPECT_GT(s.clearance_above_bed_m, -kMaxSink) << p.name << " seed " << p.seed << " " << s.name;
    EXPECT_TRUE(s.in_workspace) << p.name << " seed " << p.seed << " " << s.name << " at "
                                << s.X_WS.translation().transpose();
  }
}

TEST(SimulationTest, EveryPresetSettles) {
  for (const std::string& name : ScenarioPresetNames()) {
    for (std::uint64_t seed : {1, 2}) {
      ScenarioParams p = ScenarioPreset(name);
      p.seed = seed;
      const auto t0 = std::chrono::steady_clock::now();
      Simulation sim(BuildScenarioWorld(p));
      const SettleReport r = sim.Settle(p);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%-13s seed %d: %.2f s simulated in %.2f s wall, max speed %.5f m/s\n",
                  name.c_str(), static_cast<int>(seed), r.sim_time_s, wall, r.max_speed_mps);
      ExpectSettled(p, sim, r);
    }
  }
}

// The cheap truth (for per-step watching) agrees with the full one on poses and places.
TEST(SimulationTest, ThePlacesTruthMatchesTheFullTruthOnPosesAndPlaces) {
  const ScenarioParams p = ScenarioPreset("pile");
  Simulation sim(BuildScenarioWorld(p));
  sim.Settle(p);
  const GroundTruth full = sim.Truth();
  const GroundTruth places = sim.Truth(Simulation::TruthDetail::kPlaces);
  ASSERT_EQ(places.stones.size(), full.stones.size());
  EXPECT_EQ(places.time_s, full.time_s);
  EXPECT_TRUE(places.touching.empty());
  EXPECT_FALSE(full.touching.empty());  // the pile's stones lean on each other
  for (std::size_t i = 0; i < full.stones.size(); ++i) {
    const StoneTruth &a = full.stones[i], &b = places.stones[i];
    EXPECT_TRUE(b.X_WS.isApprox(a.X_WS)) << a.name;
    EXPECT_EQ(b.speed_mps, a.speed_mps);
    EXPECT_EQ(b.in_workspace, a.in_workspace);
    EXPECT_EQ(b.in_container, a.in_container);
    EXPECT_GT(a.size_m, 0.0);
    EXPECT_EQ(b.size_m, 0.0);
    EXPECT_EQ(b.top_above_bed_m, 0.0);
  }
}

// The contact buffer grows with the stones: 50 nearly touching stones (the bench's crowded
// scene) overflowed a fixed 400 contacts and the physics diverged.
TEST(SimulationTest, FiftyCrowdedStonesSettleWithoutFillingTheContactBuffer) {
  ScenarioParams p = ScenarioPreset("scatter");
  p.stones.count = 50;
  p.stones.num_scanned = std::min(p.stones.num_scanned, 50);
  p.stones.max_size_m = 0.06;
  p.scatter.min_gap_m = 0.005;
  p.scatter.margin_m = 0.02;
  Simulation sim(BuildScenarioWorld(p));
  const SettleReport r = sim.Settle(p);
  ExpectSettled(p, sim, r);
  EXPECT_EQ(sim.data()->warning[mjWARN_CONTACTFULL].number, 0);
}

TEST(SimulationTest, PileLeavesTouchingAndSeparatedStones) {
  int seeds_with_touching = 0, seeds_with_separated = 0;
  constexpr int kSeeds = 6;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    ScenarioParams p = ScenarioPreset("pile");
    p.seed = seed;
    Simulation sim(BuildScenarioWorld(p));
    ExpectSettled(p, sim, sim.Settle(p));
    const GroundTruth gt = sim.Truth();
    std::vector<int> contacts(gt.stones.size(), 0);
    for (auto [i, j] : gt.touching) ++contacts[i], ++contacts[j];
    const int separated = static_cast<int>(std::count(contacts.begin(), contacts.end(), 0));
    std::printf("pile seed %d: %zu touching pairs, %d separated stones\n", seed, gt.touching.size(),
                separated);
    seeds_with_touching += gt.touching.empty() ? 0 : 1;
    seeds_with_separated += separated > 0 ? 1 : 0;
  }
  EXPECT_GE(seeds_with_touching, kSeeds - 1);
  EXPECT_GE(seeds_with_separated, kSeeds / 2);
}

TEST(SimulationTest, GroundTruthKnowsWorkspaceAndContainer) {
  WorldSpec spec;
  spec.bed = MakeGravelBed(spec.params.bed, 1);
  Rng rng(1);
  const ContainerParams& c = spec.params.container;
  for (int i = 0; i < 3; ++i) {
    BodySpec b;
    b.name = "stone_" + std::to_string(i);
    b.vertices = RandomStone(rng, 0.05);
    spec.stones.push_back(b);
  }
  spec.stones[0].X_WB.translation() = Eigen::Vector3d(0.75, 0.1, 0.8);             // over the bed
  spec.stones[1].X_WB.translation() = Eigen::Vector3d(c.center_x_m, c.center_y_m,  // in the bin
                                                      c.floor_z_m + 0.04);
  spec.stones[2].X_WB.translation() = Eigen::Vector3d(0.2, 0.5, 0.3);  // fell off
  Simulation sim(spec);
  sim.Settle(0.5, 2.0, 0.005);
  const GroundTruth gt = sim.Truth();
  EXPECT_TRUE(gt.stones[0].in_workspace);
  EXPECT_FALSE(gt.stones[0].in_container);
  EXPECT_TRUE(gt.stones[1].in_container);
  EXPECT_FALSE(gt.stones[1].in_workspace);
  EXPECT_FALSE(gt.stones[2].in_workspace);
  EXPECT_FALSE(gt.stones[2].in_container);
  EXPECT_EQ(sim.GeomLabels()[mj_name2id(sim.model(), mjOBJ_GEOM, "stone_1")], kLabelStoneBase + 1);
  EXPECT_EQ(sim.GeomLabels()[mj_name2id(sim.model(), mjOBJ_GEOM, "bed")], kLabelBed);
  EXPECT_EQ(sim.GeomLabels()[mj_name2id(sim.model(), mjOBJ_GEOM, "wall_far")], kLabelOther);
}

TEST(SimulationTest, BoulderIsStaticAndLabelled) {
  Simulation sim = Simulation::FromScenario(ScenarioPreset("boulder_line"));
  const int g = mj_name2id(sim.model(), mjOBJ_GEOM, "boulder");
  ASSERT_GE(g, 0);
  EXPECT_EQ(sim.GeomLabels()[g], kLabelBoulder);
  EXPECT_EQ(sim.model()->body_jntnum[sim.model()->geom_bodyid[g]], 0);  // no joint: immovable
}

// One 5 cm stone dropped on the bed and a mocap sphere (a moving, colliding geom) parked above it.
WorldSpec OneStoneAndAProbe(bool sleep) {
  WorldSpec spec;
  spec.params.sleep.enabled = sleep;
  spec.bed = MakeGravelBed(spec.params.bed, 1);
  Rng rng(1);
  BodySpec b;
  b.name = "stone_0";
  b.vertices = RandomStone(rng, 0.05);
  b.X_WB.translation() = Eigen::Vector3d(0.75, 0.0, 0.8);
  spec.stones.push_back(b);
  spec.extra_worldbody =
      "<body name=\"probe\" mocap=\"true\" pos=\"0.75 0 1.5\"><geom name=\"probe\" type=\"sphere\" "
      "size=\"0.02\"/></body>\n";
  return spec;
}

int StoneContacts(const Simulation& sim) {
  const int g = mj_name2id(sim.model(), mjOBJ_GEOM, "stone_0");
  int n = 0;
  for (int k = 0; k < sim.data()->ncon; ++k)
    n += sim.data()->contact[k].geom1 == g || sim.data()->contact[k].geom2 == g;
  return n;
}

Eigen::Vector3d StonePosition(const Simulation& sim) {
  return sim.Truth(Simulation::TruthDetail::kPlaces).stones[0].X_WS.translation();
}

TEST(SimulationTest, ARestingStoneSleepsWithoutContactsAndStaysPut) {
  Simulation sim(OneStoneAndAProbe(true));
  sim.Settle(1.0, 3.0, 0.001);
  sim.Step(static_cast<int>(1.0 / sim.model()->opt.timestep));  // > rest_s at rest
  ASSERT_TRUE(sim.asleep(0));
  EXPECT_EQ(StoneContacts(sim), 0);
  const Eigen::Vector3d p0 = StonePosition(sim);
  sim.Step(500);
  EXPECT_TRUE(sim.asleep(0));
  EXPECT_LT((StonePosition(sim) - p0).norm(), 1e-9);  // frozen, not falling through the bed
  EXPECT_GT(sim.step_stats().sleeping_stone_steps, 500);
  EXPECT_EQ(sim.step_stats().wakes, 0);
}

TEST(SimulationTest, AMovingGeomNearASleepingStoneWakesItAndItsContactsReturn) {
  Simulation sim(OneStoneAndAProbe(true));
  sim.Settle(1.0, 3.0, 0.001);
  sim.Step(static_cast<int>(1.0 / sim.model()->opt.timestep));
  ASSERT_TRUE(sim.asleep(0));
  const Eigen::Vector3d p = StonePosition(sim);
  const int probe = sim.model()->body_mocapid[mj_name2id(sim.model(), mjOBJ_BODY, "probe")];
  double* pos = sim.data()->mocap_pos + 3 * probe;
  pos[0] = p.x(), pos[1] = p.y(), pos[2] = p.z() + 0.2;  // 20 cm above: far enough
  sim.Step(5);
  EXPECT_TRUE(sim.asleep(0));
  pos[2] = p.z() + 0.06;  // the sphere's surface 4 cm above the centre: within the margin
  sim.Step(5);
  EXPECT_FALSE(sim.asleep(0));
  EXPECT_EQ(sim.step_stats().wakes, 1);
  EXPECT_GT(StoneContacts(sim), 0);  // resting on the gravel again
  EXPECT_LT((StonePosition(sim) - p).norm(), 0.002);
}

TEST(SimulationTest, WithoutSleepTheStoneKeepsItsContacts) {
  Simulation sim(OneStoneAndAProbe(false));
  sim.Settle(1.0, 3.0, 0.001);
  sim.Step(static_cast<int>(1.0 / sim.model()->opt.timestep));
  EXPECT_FALSE(sim.asleep(0));
  EXPECT_GT(StoneContacts(sim), 0);
  EXPECT_EQ(sim.step_stats().sleeping_stone_steps, 0);
  const StepStats& st = sim.step_stats();
  EXPECT_GT(st.steps, 500);
  EXPECT_GE(st.contacts, st.steps);  // at least one contact a step once it landed
  EXPECT_GT(st.constraint_rows, st.contacts);
  EXPECT_GT(st.solver_iterations, 0);
}

TEST(SimulationTest, ASleepingStoneMovedFromOutsideWakesAndStaysWhereItWasPut) {
  Simulation sim(OneStoneAndAProbe(true));
  sim.Settle(1.0, 3.0, 0.001);
  sim.Step(static_cast<int>(1.0 / sim.model()->opt.timestep));
  ASSERT_TRUE(sim.asleep(0));
  const mjModel* m = sim.model();
  const int b = mj_name2id(m, mjOBJ_BODY, "stone_0");
  double* q = sim.data()->qpos + m->jnt_qposadr[m->body_jntadr[b]];
  const double z0 = StonePosition(sim).z();
  q[2] += 0.1;  // lifted 10 cm
  sim.Step(1);
  EXPECT_FALSE(sim.asleep(0));
  EXPECT_GT(StonePosition(sim).z(), z0 + 0.09);  // falling from there, not put back
}

TEST(SimulationTest, SleepParamsValidateNamingTheField) {
  WorldParams w;
  w.sleep.wake_margin_m = 0;
  EXPECT_THROW(
      {
        try {
          w.Validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("sleep.wake_margin_m"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  w = {};
  w.sleep.rest_s = -1;
  EXPECT_THROW(w.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::sim
