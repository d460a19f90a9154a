// End-to-end test of `pushgrasp sim skill`: one skill on a fresh scene, outcome beside the truth.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>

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

TEST(SimSkillTest, GraspsWithTheTeachInItIsGiven) {
  // A sweep that backs the hand 8 cm off the gravel before it closes cannot lift the stone.
  const std::string away = ::testing::TempDir() + "skill_away.yaml";
  std::ofstream(away) << "samples:\n  - [0.0, 0.0, 0.0, 0.0]\n  - [0.3, 0.0, 0.08, 0.0]\n"
                         "  - [1.0, 0.0, 0.08, 1.0]\n";
  const auto r =
      Skill("--scenario single --seed 5 --skill grasp --no-transport --teach-in " + away);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("outcome: grasp not_lifted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("truth:   stone lifted no"), std::string::npos) << r.out;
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

// Rows of a survey CSV whose truth_lifted column (the 7th) is 1, and all rows.
std::pair<int, int> LiftedRows(const std::string& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  int lifted = 0, rows = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    for (int i = 0; i < 7; ++i) std::getline(fields, field, ',');
    ++rows;
    lifted += field == "1";
  }
  return {lifted, rows};
}

TEST(SimGraspSurveyTest, GraspsWithTheTeachInItIsGiven) {
  const std::string cli = std::string(PUSHGRASP_CLI) +
                          " sim grasp-survey --scenario single --seeds 2 --quiet --teach-in ";
  // The repository's file holds the default samples: every attempt lifts the stone.
  const std::string csv = ::testing::TempDir() + "survey_file.csv";
  const std::string file = std::string(PUSHGRASP_SOURCE_DIR) + "/data/teach_in/sweep_grasp.yaml";
  auto r = pushgrasp::testing::RunCli(cli + file + " --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("teach-in: " + file), std::string::npos) << r.out;
  EXPECT_EQ(LiftedRows(csv), std::make_pair(4, 4));
  // A sweep that backs the hand 8 cm away from the gravel before it closes lifts nothing.
  const std::string away = ::testing::TempDir() + "away.yaml";
  std::ofstream(away) << "samples:\n  - [0.0, 0.0, 0.0, 0.0]\n  - [0.3, 0.0, 0.08, 0.0]\n"
                         "  - [1.0, 0.0, 0.08, 1.0]\n";
  const std::string csv_away = ::testing::TempDir() + "survey_away.csv";
  r = pushgrasp::testing::RunCli(cli + away + " --csv " + csv_away);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(LiftedRows(csv_away), std::make_pair(0, 4));
  // A malformed --teach-in is a bad configuration (2), before anything is simulated.
  const std::string bad = ::testing::TempDir() + "bad_sweep.yaml";
  std::ofstream(bad) << "samples:\n  - [0.0, 0.0, 0.0, 2.0]\n";
  EXPECT_EQ(pushgrasp::testing::RunCli(cli + bad).code, 2);
}

TEST(SimGraspSurveyTest, BadArgumentsAreUsageErrors) {
  const std::string cli = std::string(PUSHGRASP_CLI) + " sim grasp-survey --quiet ";
  EXPECT_EQ(pushgrasp::testing::RunCli(cli + "--seeds 0").code, 2);
  EXPECT_EQ(pushgrasp::testing::RunCli(cli + "--scenario no_such_scenario").code, 2);
}

}  // namespace
