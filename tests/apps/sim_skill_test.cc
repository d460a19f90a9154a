// End-to-end test of `pushgrasp sim skill`: one skill on a fresh scene, outcome beside the truth.

#include <gtest/gtest.h>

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

TEST(SimSkillTest, UnknownSkillIsAUsageError) {
  EXPECT_EQ(Skill("--skill juggle").code, 2);
}

}  // namespace
