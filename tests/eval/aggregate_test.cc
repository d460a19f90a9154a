#include "pushgrasp/eval/aggregate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pushgrasp/eval/results.h"

namespace pushgrasp::eval {
namespace {

// Four E1 trials with pushing (one crashed) and two without; values chosen so the statistics
// are easy by hand (see the comments at the expectations).
constexpr const char* kCsv =
    "id,experiment,variant,scenario,seed,camera,status,reason,stones_total,stones_collected,stones_"
    "sensed,stones_lost,grasps,grasp_failures,pushes,push_failures,border_pushes,too_heavy,actions,"
    "frames,stop_reason,sim_time_s,wall_time_s,planning_ms_per_action,action_selection_ms,grasp_"
    "selection_ms,push_generation_ms\n"
    "e1-push-s001,e1,push,pile,1,S_M,ok,,5,5,0,0,10,5,2,1,1,1,12,300,workspace_empty,100,30,2,1.5,"
    "0.01,0.2\n"
    "e1-push-s002,e1,push,pile,2,S_M,ok,,5,4,0,0,6,2,0,0,0,0,6,200,action_budget,80,20,4,3.5,0.03,"
    "0\n"
    "e1-push-s003,e1,push,pile,3,S_M,ok,,5,3,0,0,8,4,1,0,0,0,9,250,nothing_to_do,90,25,6,5.5,0.02,"
    "0.4\n"
    "e1-push-s004,e1,push,pile,4,S_M,failed,\"timeout after 10 s, "
    "killed\",0,0,0,0,0,0,0,0,0,0,0,0,,0,0,0,0,0,0\n"
    "e1-no_push-s001,e1,no_push,pile,1,S_M,ok,,5,1,0,0,4,3,0,0,0,0,4,100,nothing_to_do,40,10,1,0.5,"
    "0.01,0\n"
    "e1-no_push-s002,e1,no_push,pile,2,S_M,ok,,5,2,0,0,4,2,0,0,0,0,4,100,nothing_to_do,40,10,3,2.5,"
    "0.01,0\n";

TEST(AggregateTest, MatchesHandComputedValuesOnAFixedCsv) {
  const std::vector<GroupSummary> groups = Aggregate(ReadResultsCsv(kCsv, "fixed.csv"));
  ASSERT_EQ(groups.size(), 2u);
  const GroupSummary& push = groups[0];
  EXPECT_EQ(push.variant, "push");
  EXPECT_EQ(push.trials, 4);
  EXPECT_EQ(push.failed, 1);
  EXPECT_DOUBLE_EQ(push.completion_rate, 0.25);  // 1 of 4 (the failed one did not complete)
  // stones 5, 4, 3: mean 4, sd 1, CI 4 -+ t(0.975, 2) / sqrt(3) = 4 -+ 4.3026527 / 1.7320508.
  EXPECT_EQ(push.stones_collected.n, 3);
  EXPECT_DOUBLE_EQ(push.stones_collected.mean, 4.0);
  EXPECT_DOUBLE_EQ(push.stones_collected.sd, 1.0);
  EXPECT_NEAR(push.stones_collected.ci_low, 1.515862, 1e-6);
  EXPECT_NEAR(push.stones_collected.ci_high, 6.484138, 1e-6);
  EXPECT_EQ(push.stones_collected.min, 3.0);
  EXPECT_EQ(push.stones_collected.max, 5.0);
  // grasps 10, 6, 8: mean 8, sd 2, CV 25 %; pushes 2, 0, 1: mean 1, sd 1, CV 100 %.
  EXPECT_DOUBLE_EQ(push.grasps.mean, 8.0);
  EXPECT_DOUBLE_EQ(push.grasps.cv, 0.25);
  EXPECT_EQ(push.grasps.min, 6.0);
  EXPECT_EQ(push.grasps.max, 10.0);
  EXPECT_DOUBLE_EQ(push.pushes.cv, 1.0);
  // (24 - 11) / 24 successful grasps; 12 stones in 27 actions.
  EXPECT_DOUBLE_EQ(push.grasp_success_rate, 13.0 / 24.0);
  EXPECT_DOUBLE_EQ(push.action_efficiency, 12.0 / 27.0);
  EXPECT_DOUBLE_EQ(push.border_push_rate, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(push.too_heavy_rate, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(push.planning_ms_per_action.mean, 4.0);
  EXPECT_DOUBLE_EQ(push.action_selection_ms.mean, 3.5);  // 1.5, 3.5, 5.5
  EXPECT_NEAR(push.grasp_selection_ms.mean, 0.02, 1e-12);
  EXPECT_NEAR(push.push_generation_ms.mean, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(push.wall_time_s.mean, 25.0);

  const GroupSummary& no_push = groups[1];
  EXPECT_EQ(no_push.variant, "no_push");
  EXPECT_DOUBLE_EQ(no_push.completion_rate, 0.0);
  // stones 1, 2: mean 1.5, sd 0.7071068, CI 1.5 -+ 12.7062047 * 0.5.
  EXPECT_DOUBLE_EQ(no_push.stones_collected.mean, 1.5);
  EXPECT_NEAR(no_push.stones_collected.ci_low, 1.5 - 6.35310235, 1e-6);
  EXPECT_NEAR(no_push.stones_collected.ci_high, 1.5 + 6.35310235, 1e-6);
  EXPECT_TRUE(std::isnan(no_push.pushes.cv));  // mean 0
  EXPECT_DOUBLE_EQ(no_push.grasp_success_rate, 3.0 / 8.0);
}

TEST(AggregateTest, DescribeLeavesUndefinedValuesNaN) {
  const Stat empty = Describe({});
  EXPECT_EQ(empty.n, 0);
  EXPECT_TRUE(std::isnan(empty.mean));
  const std::vector<double> one = {3.0};
  const Stat s = Describe(one);
  EXPECT_EQ(s.mean, 3.0);
  EXPECT_TRUE(std::isnan(s.sd));
  EXPECT_TRUE(std::isnan(s.ci_low));
}

TEST(AggregateTest, StudentTQuantiles) {
  EXPECT_NEAR(StudentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentT975(4), 2.7764, 1e-4);
  EXPECT_NEAR(StudentT975(30), 2.0423, 1e-4);
  EXPECT_NEAR(StudentT975(40), 2.0211, 1e-4);  // table values beyond 30
  EXPECT_NEAR(StudentT975(120), 1.9799, 1e-4);
  EXPECT_GT(StudentT975(31), StudentT975(32));
  EXPECT_LT(StudentT975(31), StudentT975(30));
  EXPECT_THROW(StudentT975(0), std::invalid_argument);
}

TEST(AggregateTest, AllTrialsFailedGivesZeroCompletionAndNoStatistics) {
  std::vector<TrialResult> rows = {FailedResult("e2-near-s001", "killed by signal 9")};
  const std::vector<GroupSummary> groups = Aggregate(rows);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].failed, 1);
  EXPECT_EQ(groups[0].completion_rate, 0.0);
  EXPECT_EQ(groups[0].stones_collected.n, 0);
  EXPECT_TRUE(std::isnan(groups[0].grasp_success_rate));
  EXPECT_EQ(FindGroup(groups, "e2", "near"), &groups[0]);
  EXPECT_EQ(FindGroup(groups, "e2", "far"), nullptr);
}

}  // namespace
}  // namespace pushgrasp::eval
