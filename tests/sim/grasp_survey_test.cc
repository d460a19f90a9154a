#include "pushgrasp/sim/grasp_survey.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "pushgrasp/sim/scenario.h"

namespace pushgrasp::sim {
namespace {

// Pile seed 1: every stone alone, both closing axes. The skill's own verdict (fingers blocked and
// a load) must agree with the truth on every attempt, and the hand lifts the larger stones.
TEST(GraspSurveyTest, EveryStoneOfThePileIsGraspedAloneAcrossBothAxes) {
  GraspSurveyParams p;
  p.scenario = "pile";
  p.seed = 1;
  std::vector<std::pair<int, int>> calls;
  const auto attempts = RunGraspSurvey(p, [&](int done, int n) { calls.emplace_back(done, n); });
  ASSERT_EQ(attempts.size(), 10u);
  ASSERT_EQ(calls.size(), 10u);
  EXPECT_EQ(calls.back(), std::make_pair(10, 10));
  int lifted = 0;
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const GraspSurveyAttempt& a = attempts[i];
    EXPECT_EQ(a.stone, static_cast<int>(i / 2));
    EXPECT_EQ(a.axis, i % 2 == 0 ? ClosingAxis::kAcrossShort : ClosingAxis::kAcrossLong);
    EXPECT_GT(a.size_m, 0.025);
    EXPECT_LT(a.size_m, 0.09);
    EXPECT_GT(a.top_above_bed_m, 0.005);
    EXPECT_EQ(a.truth_lifted, a.outcome == robot::GraspOutcome::kGrasped)
        << "stone " << a.stone << " " << ToString(a.axis);
    lifted += a.truth_lifted;
  }
  EXPECT_GE(lifted, 4);
  // Same seed, same scene, same grasps.
  const auto again = RunGraspSurvey(p);
  ASSERT_EQ(again.size(), attempts.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].outcome, attempts[i].outcome);
    EXPECT_DOUBLE_EQ(again[i].moved_m, attempts[i].moved_m);
  }
}

// A vpg scenario's objects come from its file, whatever stones.count says (5 by default).
TEST(GraspSurveyTest, TheStonesAreTheScenesOwn) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path vpg = std::filesystem::path(PUSHGRASP_REAL_DATA_DIR) / "vpg";
  std::ifstream source(vpg / "test-cases" / "test-10-obj-00.txt");
  std::string line;
  std::getline(source, line);  // the case's first object lies outside the workspace: the second
  std::getline(source, line);
  std::ofstream(dir / "pushgrasp_survey_one.txt") << line << "\n";
  std::ofstream(dir / "pushgrasp_survey_one.yaml")
      << "type: vpg\nvpg:\n  file: " << (dir / "pushgrasp_survey_one.txt").string()
      << "\n  mesh_dir: " << (vpg / "blocks").string() << "\n";
  GraspSurveyParams p;
  p.scenario = (dir / "pushgrasp_survey_one.yaml").string();
  std::vector<std::pair<int, int>> calls;
  const auto attempts = RunGraspSurvey(p, [&](int done, int n) { calls.emplace_back(done, n); });
  ASSERT_EQ(attempts.size(), 2u);
  EXPECT_EQ(calls, (std::vector<std::pair<int, int>>{{1, 2}, {2, 2}}));
}

TEST(GraspSurveyTest, AnUnknownScenarioIsAnError) {
  GraspSurveyParams p;
  p.scenario = "no_such_scenario";
  EXPECT_THROW(RunGraspSurvey(p), ScenarioError);
}

}  // namespace
}  // namespace pushgrasp::sim
