#include "pushgrasp/sim/robot_profile.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/mujoco_kinematics.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/sim_robot.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {
namespace {

using robot::ArmSide;
using ::testing::HasSubstr;

const std::filesystem::path kProfile =
    std::filesystem::path(PUSHGRASP_SOURCE_DIR) / "config" / "robots" / "armar6_sim.yaml";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseRobotProfile(yaml, "robot.yaml");
  } catch (const RobotProfileError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotProfileTest, TheFileIsTheBuiltInProfileAndRoundTrips) {
  EXPECT_EQ(LoadRobotProfile(kProfile), DefaultRobotProfile());
  EXPECT_EQ(ResolveRobotProfile(""), DefaultRobotProfile());
  RobotProfile odd = DefaultRobotProfile();
  odd.name = "odd robot";
  odd.hand_arm = ArmSide::kLeft;
  odd.rod_arm = ArmSide::kRight;
  odd.reach_m = 4.0 / 3;
  odd.carry_path.pop_back();
  EXPECT_EQ(ParseRobotProfile(RobotProfileToYaml(odd), "odd"), odd) << RobotProfileToYaml(odd);
  EXPECT_EQ(ParseRobotProfile("", "empty"), DefaultRobotProfile());
}

TEST(RobotProfileTest, BadProfilesNameTheKey) {
  EXPECT_THAT(ErrorOf("colour: red"), HasSubstr("robot.yaml: colour: unknown key"));
  EXPECT_THAT(ErrorOf("arms: {hand: middle}"), HasSubstr("arms.hand: must be left or right"));
  EXPECT_THAT(ErrorOf("arms: {hand: left}"), HasSubstr("arms: hand and rod must be on different"));
  EXPECT_THAT(ErrorOf("safe_pose: {q_safe: []}"), HasSubstr("safe_pose.q_safe"));
  EXPECT_THAT(ErrorOf("safe_pose: {duration_s: 0}"), HasSubstr("safe_pose.duration_s"));
  EXPECT_THAT(ErrorOf("safe_pose: {ready_hand: {x_axis: [0, 0, 1]}}"),
              HasSubstr("safe_pose.ready_hand.position_m: is required"));
  EXPECT_THAT(ErrorOf("safe_pose: {ready_hand: {position_m: [0.5, 0, 1], x_axis: [0, 0, 1]}}"),
              HasSubstr("safe_pose.ready_hand.x_axis"));
  EXPECT_THAT(ErrorOf("carry_path: []"), HasSubstr("carry_path: must hold at least one pose"));
  EXPECT_THAT(ErrorOf("carry_path: [{position_m: [1, 2]}]"),
              HasSubstr("carry_path[0].position_m: must be three numbers"));
  EXPECT_THAT(ErrorOf("carry_path: {position_m: [1, 2, 3]}"),
              HasSubstr("carry_path: must be a list"));
  EXPECT_THAT(ErrorOf("camera: {pan_rad: [1, -1]}"), HasSubstr("camera.pan_rad"));
  EXPECT_THAT(ErrorOf("camera: {tilt_rad: [0, 2]}"), HasSubstr("camera.tilt_rad"));
  EXPECT_THAT(ErrorOf("reach_m: -1"), HasSubstr("reach_m"));
  EXPECT_THAT(ErrorOf("reach_m: far"), HasSubstr("reach_m: has the wrong type"));
  EXPECT_THAT(ErrorOf("base: {step_m: 0}"), HasSubstr("base.step_m"));
  EXPECT_THAT(ErrorOf("base: {speed_mps: .nan}"), HasSubstr("base.speed_mps"));
  EXPECT_THAT(ErrorOf("base: {clearance_m: 0}"), HasSubstr("base.clearance_m"));
  EXPECT_THAT(ErrorOf("base: {drive_around: 3}"), HasSubstr("base.drive_around"));
  EXPECT_THAT(ErrorOf("base: {width: 1}"), HasSubstr("base.width: unknown key"));
  EXPECT_THAT(ErrorOf("name: [a"), HasSubstr("YAML syntax error at line"));
  EXPECT_THROW(LoadRobotProfile("/nonexistent/robot.yaml"), RobotProfileError);
}

TEST(RobotProfileTest, TheBaseStripAndTheWorkspaceFollowTheBed) {
  const RobotProfile p = DefaultRobotProfile();
  // The default bed: inner 0.6 m x 0.8 m around (0.75, 0); the strip is the placement region the
  // loop used before profiles (BasePlacementParams' defaults).
  const Eigen::AlignedBox2d bed(Eigen::Vector2d(0.45, -0.4), Eigen::Vector2d(1.05, 0.4));
  const robot::BasePlacementParams b = BasePlacement(p, bed), old;
  EXPECT_NEAR(b.min_x_m, old.min_x_m, 1e-12);
  EXPECT_NEAR(b.max_x_m, old.max_x_m, 1e-12);
  EXPECT_NEAR(b.min_y_m, old.min_y_m, 1e-12);
  EXPECT_NEAR(b.max_y_m, old.max_y_m, 1e-12);
  WorkspaceRegion region;
  region.min_W = {0.47, -0.38};
  region.max_W = {1.03, 0.38};
  EXPECT_EQ(ReachableWorkspace(p, bed, region).max_W, region.max_W);  // all of it in reach
  // A 1.2 m deep bed: the hand reaches 0.65 m of it.
  const Eigen::AlignedBox2d deep(Eigen::Vector2d(0.45, -0.3), Eigen::Vector2d(1.65, 2.1));
  region.max_W = {1.63, 2.08};
  EXPECT_NEAR(ReachableWorkspace(p, deep, region).max_W.x(), 1.05, 1e-12);
  EXPECT_NEAR(BasePlacement(p, deep).max_y_m, 2.15, 1e-12);
}

class RobotProfileSimTest : public ::testing::Test {
 protected:
  RobotProfileSimTest() : sim_(Spec()), robot_(sim_) {}
  static WorldSpec Spec() {
    WorldSpec spec = BuildScenarioWorld(ScenarioPreset("single"));
    AddRobot(&spec);
    return spec;
  }
  Simulation sim_;
  SimRobot robot_;
};

TEST_F(RobotProfileSimTest, TheDefaultProfileIsTheSimulatedRobots) {
  const RobotProfile p = DefaultRobotProfile();
  for (const ArmSide side : {ArmSide::kLeft, ArmSide::kRight}) {
    const robot::SafePoseParams a = SafeMotion(p, side, robot_.kinematics());
    const robot::SafePoseParams b = robot_.SafeMotion(side);
    EXPECT_EQ(a.q_safe, b.q_safe);
    EXPECT_EQ(a.q_ready, b.q_ready);
    EXPECT_EQ(a.duration_s, b.duration_s);
  }
  // The robot stands at the origin: its carry path in W is the profile's in B.
  const std::vector<Eigen::Isometry3d> path = CarryPath_B(p), sim_path = robot_.ContainerPath();
  ASSERT_EQ(path.size(), sim_path.size());
  for (std::size_t i = 0; i < path.size(); ++i)
    EXPECT_TRUE(path[i].isApprox(sim_path[i], 1e-12)) << i;
}

TEST_F(RobotProfileSimTest, TheReachHoldsForTheSimulatedArm) {
  // From the origin, the hand pointing down reaches the gravel top (z 0.75) plus 2 cm up to
  // reach_m ahead across the band the arm works on (reach_width_m, centred), and not 0.25 m
  // further (it reached 1.02-1.21 m there, the least at the band's left edge).
  const RobotProfile p = DefaultRobotProfile();
  const robot::SafePoseParams ready = SafeMotion(p, ArmSide::kRight, robot_.kinematics());
  const double half = 0.5 * p.reach_width_m;
  for (const double y : {-half, -0.5 * half, 0.0, 0.5 * half, half}) {
    const auto reachable = [&](double x) {
      return robot::Reachable(robot_.kinematics(), ArmSide::kRight,
                              robot::RodPose(Eigen::Vector3d(x, y, 0.77), Eigen::Vector3d::UnitY()),
                              {}, ready.q_ready);
    };
    EXPECT_TRUE(reachable(p.reach_m)) << y;
    EXPECT_TRUE(reachable(0.5)) << y;
    EXPECT_FALSE(reachable(p.reach_m + 0.25)) << y;
  }
  RobotProfile wrong = p;
  wrong.safe_pose.q_safe.pop_back();
  EXPECT_THROW(SafeMotion(wrong, ArmSide::kLeft, robot_.kinematics()), RobotProfileError);
  wrong = p;
  wrong.safe_pose.ready_hand.position_m = {3.0, 0.0, 1.0};
  EXPECT_THROW(SafeMotion(wrong, ArmSide::kRight, robot_.kinematics()), RobotProfileError);
}

}  // namespace
}  // namespace pushgrasp::sim
