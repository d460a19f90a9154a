#include "pushgrasp/sim/skill_trial.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>

namespace pushgrasp::sim {
namespace {

// The robot must never pass through the bed, the table or the walls: robot geoms may touch them
// but not sink in (the fingers sink into the gravel by design; their contact pairs are not
// counted, see SimRobot::max_world_penetration_m).
constexpr double kMaxPenetrationM = 0.005;

// Grasping a lone stone from a hypothesis that `detect` (organized segmenter + S2) produced on the
// head camera's frame. A seed whose frame gives no hypothesis at all is not a grasp trial (the
// hand has nothing to act on); such seeds are skipped and counted, and the next seed is used, so
// that exactly ten stones are tried. As in the paper's loop, a grasp the sensors judge failed is
// retried once from a fresh frame; the first-attempt rate is printed, and the sensor verdict of
// every attempt must agree with the ground truth.
TEST(SkillTrialTest, GraspsALoneStoneFromADetectedHypothesis) {
  int trials = 0, grasped = 0, first_try = 0, attempts = 0, agree = 0, delivered = 0,
      no_hypothesis = 0;
  double worst_cycle_s = 0.0;
  for (std::uint64_t seed = 1; trials < 10 && seed <= 14; ++seed) {
    SkillTrialParams p;
    p.seed = seed;
    p.grasp_attempts = 2;
    const SkillTrialResult r = RunSkillTrial(p);
    if (!r.has_target) {
      ++no_hypothesis;
      continue;
    }
    ++trials;
    const bool ok = r.grasp.outcome == robot::GraspOutcome::kGrasped;
    grasped += ok;
    first_try += r.attempts.front().outcome == robot::GraspOutcome::kGrasped;
    for (const auto& a : r.attempts) {
      ++attempts;
      agree += (a.outcome == robot::GraspOutcome::kGrasped) == a.truth_lifted;
    }
    delivered += r.truth_in_container;
    if (r.transported) {
      EXPECT_EQ(r.transport.outcome == robot::TransportOutcome::kDelivered, r.truth_in_container)
          << "seed " << seed;
      worst_cycle_s = std::max(worst_cycle_s, r.cycle_wall_s);
    }
    EXPECT_LT(r.max_penetration_m, kMaxPenetrationM)
        << "seed " << seed << " into " << r.penetration_geom;
    std::printf(
        "seed %llu: grasp %s (truth lifted %d), transport %s (truth in container %d), "
        "cycle %.2f s wall\n",
        static_cast<unsigned long long>(seed),
        std::string(robot::ToString(r.grasp.outcome)).c_str(), r.truth_lifted,
        r.transported ? std::string(robot::ToString(r.transport.outcome)).c_str() : "-",
        r.truth_in_container, r.cycle_wall_s);
  }
  std::printf(
      "grasp: %d/%d stones lifted (%d on the first attempt), verdict agrees with the "
      "truth in %d/%d attempts, delivered %d, seeds without a hypothesis %d, worst "
      "grasp-and-transport cycle %.2f s wall\n",
      grasped, trials, first_try, agree, attempts, delivered, no_hypothesis, worst_cycle_s);
  ASSERT_EQ(trials, 10);
  EXPECT_GE(grasped, 9);
  EXPECT_EQ(agree, attempts);
}

TEST(SkillTrialTest, AStoneForcedOutOfTheHandIsReportedDropped) {
  SkillTrialParams p;
  p.seed = 5;  // a large stone, held securely (checked below)
  int steps = 0;
  int stone_body = -1;
  p.during_transport = [&](Simulation& sim) {
    if (stone_body < 0) stone_body = mj_name2id(sim.model(), mjOBJ_BODY, "stone_0");
    // 0.4 s into the carry, a hard shove sideways and down for 0.1 s knocks the stone out.
    ++steps;
    double* f = sim.data()->xfrc_applied + 6 * stone_body;
    const bool shove = steps > 200 && steps <= 250;
    f[1] = shove ? 60.0 : 0.0;
    f[2] = shove ? -60.0 : 0.0;
  };
  const SkillTrialResult r = RunSkillTrial(p);
  ASSERT_EQ(r.grasp.outcome, robot::GraspOutcome::kGrasped);
  ASSERT_TRUE(r.transported);
  EXPECT_EQ(r.transport.outcome, robot::TransportOutcome::kDropped);
  EXPECT_GT(r.transport.dropped_at_s, 0.4);
  EXPECT_FALSE(r.truth_in_container);
}

TEST(SkillTrialTest, PushMovesALooseStoneAtLeast3cm) {
  SkillTrialParams p;
  p.skill = TrialSkill::kPush;
  p.seed = 4;
  const SkillTrialResult r = RunSkillTrial(p);
  ASSERT_TRUE(r.has_target);
  EXPECT_EQ(r.push.outcome, robot::PushOutcome::kDone);
  EXPECT_GE(r.truth_stone_moved_m, 0.03);
  EXPECT_LT(r.max_penetration_m, kMaxPenetrationM) << r.penetration_geom;
  std::printf("push: stone moved %.3f m, max force %.1f N\n", r.truth_stone_moved_m,
              r.push.max_force_N);
}

TEST(SkillTrialTest, PushIntoTheBoulderAbortsOnForceAndTheBoulderStays) {
  for (const char* scenario : {"boulder_near", "boulder_line"}) {
    SkillTrialParams p;
    p.skill = TrialSkill::kBoulderPush;
    p.scenario = scenario;
    const SkillTrialResult r = RunSkillTrial(p);
    ASSERT_TRUE(r.has_target) << scenario;
    EXPECT_EQ(r.push.outcome, robot::PushOutcome::kTooHeavy) << scenario;
    EXPECT_GT(r.push.max_force_N, p.push.force_limit_N);
    EXPECT_LT(r.push.max_force_N, 3 * p.push.force_limit_N);  // force-limited, bounded
    EXPECT_LT(r.truth_boulder_moved_m, 1e-6);
    EXPECT_LT(r.max_penetration_m, kMaxPenetrationM) << r.penetration_geom;
    std::printf("boulder push (%s): aborted at %.1f N after %.3f m\n", scenario, r.push.max_force_N,
                r.push.pushed_m);
  }
}

TEST(SkillTrialTest, ParsesSkillNames) {
  EXPECT_EQ(ParseTrialSkill("grasp"), TrialSkill::kGrasp);
  EXPECT_EQ(ParseTrialSkill("push"), TrialSkill::kPush);
  EXPECT_EQ(ParseTrialSkill("boulder-push"), TrialSkill::kBoulderPush);
  EXPECT_THROW(ParseTrialSkill("wave"), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::sim
