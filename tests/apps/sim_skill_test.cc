// End-to-end test of `pushgrasp sim skill`: one skill on a fresh scene, outcome beside the truth.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "testing/cli.h"

namespace {

pushgrasp::testing::CliRun Skill(const std::string& args) {
  return pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) + " sim skill " + args);
}

TEST(SimSkillTest, GraspPrintsTheOutcomeBesideTheTruth) {
  const auto r = Skill("--scenario single --seed 5 --skill grasp");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("outcome: grasp grasped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("truth:   stone lifted yes, in container yes"), std::string::npos) << r.out;
}

TEST(SimSkillTest, BoulderPushAbortsAndTheTruthShowsItStayed) {
  const auto r = Skill("--scenario boulder --seed 1 --skill boulder-push");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("outcome: push too_heavy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("boulder moved 0.0000 m"), std::string::npos) << r.out;
}

TEST(SimSkillTest, UnknownSkillIsAUsageError) { EXPECT_EQ(Skill("--skill juggle").code, 2); }

TEST(SimGraspSurveyTest, TabulatesTheLiftsAndWritesOneCsvRowPerAttempt) {
  const std::string csv = ::testing::TempDir() + "grasp_survey.csv";
  const auto r = pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) +
                                            " sim grasp-survey --scenario single --seeds 2 "
                                            "--quiet --csv " +
                                            csv);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seeds 1-2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("agrees with the truth in 4 of 4 attempts"), std::string::npos) << r.out;
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line, "seed,stone,axis,size_m,top_above_bed_m,outcome,truth_lifted,moved_m");
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 4);
}

TEST(SimGraspSurveyTest, ScenesWithoutStonesSaySoInsteadOfAnEmptyTable) {
  const std::string yaml = ::testing::TempDir() + "no_stones.yaml";
  std::ofstream(yaml) << "type: scatter\nstones:\n  count: 0\n  num_scanned: 0\n";
  const auto r = pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) +
                                            " sim grasp-survey --quiet --scenario " + yaml);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no stone lies on the bed in these scenes"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("stands out by"), std::string::npos) << r.out;
}

TEST(SimGraspSurveyTest, BadArgumentsAreUsageErrors) {
  const std::string cli = std::string(PUSHGRASP_CLI) + " sim grasp-survey --quiet ";
  EXPECT_EQ(pushgrasp::testing::RunCli(cli + "--seeds 0").code, 2);
  EXPECT_EQ(pushgrasp::testing::RunCli(cli + "--scenario no_such_scenario").code, 2);
}

}  // namespace
