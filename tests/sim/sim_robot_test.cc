#include "pushgrasp/sim/sim_robot.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"

namespace pushgrasp::sim {
namespace {

using robot::ArmSide;

class SimRobotTest : public ::testing::Test {
 protected:
  static WorldSpec Spec() {
    ScenarioParams p = ScenarioPreset("single");
    p.seed = 2;
    WorldSpec spec = BuildScenarioWorld(p);
    AddRobot(&spec);
    return spec;
  }
  SimRobotTest() : sim_(Spec()), robot_(sim_) { sim_.Settle(0.3, 0.5, 0.01); }
  Simulation sim_;
  SimRobot robot_;
};

TEST_F(SimRobotTest, GravityCompensatedArmHoldsItsPose) {
  const Eigen::VectorXd q0 = robot_.robot().right_arm->JointPositions();
  robot_.robot().hand->Wait(1.0);
  EXPECT_LT((robot_.robot().right_arm->JointPositions() - q0).cwiseAbs().maxCoeff(), 0.01);
}

TEST_F(SimRobotTest, WristSensorReadsTheHandWeightWithBiasAndNoise) {
  const robot::Robot& R = robot_.robot();
  robot::MoveJoints(R, ArmSide::kRight, robot_.ReadyPose(ArmSide::kRight), 1.0);
  R.hand->Wait(0.5);
  const Eigen::Vector3d f = robot::TareForce(R, ArmSide::kRight, 20, 0.01);
  EXPECT_LT(f.z(), -1.0);  // the hand's weight pulls the wrist down
  EXPECT_GT(f.z(), -6.0);
  const robot::Wrench a = R.right_ft->Read(), b = R.right_ft->Read();
  EXPECT_NE(a.force_N.x(), b.force_N.x());  // noise per read
}

TEST_F(SimRobotTest, GuardedMoveStopsWithin5mmOfTheWallTop) {
  // The near wall's top is flat at a known height: the rod comes down on it from above.
  const robot::Robot& R = robot_.robot();
  const BedParams& bed = sim_.spec().params.bed;
  const double wall_x = bed.center_x_m - 0.5 * bed.length_m - 0.5 * bed.wall_thickness_m;
  const double wall_top = bed.surface_z_m + bed.wall_height_m;
  robot::MoveJoints(R, ArmSide::kLeft, robot_.ReadyPose(ArmSide::kLeft), 1.0);
  ASSERT_EQ(robot::MoveToolJoint(
                R, ArmSide::kLeft,
                robot::RodPose({wall_x, 0.2, wall_top + 0.08}, Eigen::Vector3d::UnitX()), 1.0),
            robot::MoveOutcome::kDone);
  const robot::GuardedMoveResult g =
      robot::GuardedMove(R, ArmSide::kLeft, -Eigen::Vector3d::UnitZ());
  ASSERT_EQ(g.outcome, robot::GuardedOutcome::kContact);
  const double tip_z = robot::MeasuredToolPose(R, ArmSide::kLeft).translation().z();
  EXPECT_NEAR(tip_z, wall_top, 0.005);
  EXPECT_NEAR(g.X_WT_contact.translation().z(), wall_top, 0.005);
  EXPECT_LT(robot_.max_world_penetration_m(), 0.005);
}

TEST_F(SimRobotTest, GuardedMoveStopsWithin5mmOfTheGravel) {
  const robot::Robot& R = robot_.robot();
  const Eigen::Vector2d xy(0.7, 0.2);
  robot::MoveJoints(R, ArmSide::kLeft, robot_.ReadyPose(ArmSide::kLeft), 1.0);
  ASSERT_EQ(
      robot::MoveToolJoint(R, ArmSide::kLeft,
                           robot::RodPose({xy.x(), xy.y(), 0.9}, Eigen::Vector3d::UnitX()), 1.0),
      robot::MoveOutcome::kDone);
  const robot::GuardedMoveResult g =
      robot::GuardedMove(R, ArmSide::kLeft, -Eigen::Vector3d::UnitZ());
  ASSERT_EQ(g.outcome, robot::GuardedOutcome::kContact);
  // The highest gravel under the rod's 12 mm radius is what it touches.
  const Eigen::Vector3d tip = robot::MeasuredToolPose(R, ArmSide::kLeft).translation();
  double top = -1.0;
  for (double dx = -0.012; dx <= 0.0121; dx += 0.002)
    for (double dy = -0.012; dy <= 0.0121; dy += 0.002)
      if (dx * dx + dy * dy <= 0.012 * 0.012)
        top = std::max(
            top, sim_.spec().bed.HeightAt(sim_.spec().params.bed, tip.x() + dx, tip.y() + dy));
  EXPECT_NEAR(tip.z(), top, 0.005);
  EXPECT_LT(robot_.max_world_penetration_m(), 0.005);
}

TEST_F(SimRobotTest, GuardedMoveFailsAtTheStatedDepth) {
  const robot::Robot& R = robot_.robot();
  robot::MoveJoints(R, ArmSide::kLeft, robot_.ReadyPose(ArmSide::kLeft), 1.0);
  R.hand->Wait(0.5);  // let the arm settle before the tare
  robot::GuardedMoveParams p;
  p.max_travel_m = 0.05;  // ends 5 cm down, well above the gravel
  const Eigen::Vector3d start = robot::MeasuredToolPose(R, ArmSide::kLeft).translation();
  const robot::GuardedMoveResult g =
      robot::GuardedMove(R, ArmSide::kLeft, -Eigen::Vector3d::UnitZ(), p);
  EXPECT_EQ(g.outcome, robot::GuardedOutcome::kNoContact);
  EXPECT_NEAR(start.z() - g.X_WT_contact.translation().z(), 0.05, 0.005);
}

TEST_F(SimRobotTest, HeadPointsTheCameraAtATarget) {
  const robot::Robot& R = robot_.robot();
  const Eigen::Vector3d target(0.9, 0.3, 0.75);
  EXPECT_TRUE(robot::PointHead(R, target));
  const robot::CameraFrame f = R.camera->Capture();
  const Eigen::Vector3d ray = (target - f.X_WC.translation()).normalized();
  EXPECT_GT(ray.dot(f.X_WC.linear().col(2)), std::cos(0.01));
}

TEST_F(SimRobotTest, BaseRelocationMakesAFarPoseReachableAndOdometryDrifts) {
  const robot::Robot& R = robot_.robot();
  // The far left corner of the bed with the right hand: out of reach from the origin.
  const Eigen::Isometry3d X = robot::RodPose({1.05, 0.4, 0.8}, Eigen::Vector3d::UnitY());
  ASSERT_FALSE(robot::Reachable(*R.kinematics, ArmSide::kRight, X, R.base->Odometry(),
                                R.right_arm->JointPositions()));
  EXPECT_EQ(robot::RelocateBase(R, ArmSide::kRight, X), robot::RelocateOutcome::kMoved);
  EXPECT_TRUE(robot::Reachable(*R.kinematics, ArmSide::kRight, X, R.base->Odometry(),
                               R.right_arm->JointPositions()));
  const robot::Pose2d odo = R.base->Odometry(), truth = robot_.TrueBasePose();
  const double err = std::hypot(odo.x_m - truth.x_m, odo.y_m - truth.y_m);
  EXPECT_GT(err, 0.0);
  EXPECT_LT(err, 0.02);
  EXPECT_EQ(robot::RelocateBase(R, ArmSide::kRight, X), robot::RelocateOutcome::kNotNeeded);
}

TEST_F(SimRobotTest, SafePoseKeepsTheArmsOutOfTheCameraView) {
  const robot::Robot& R = robot_.robot();
  R.camera->Capture();
  ASSERT_TRUE(robot_.last_frame().has_value());
  // Robot geoms are labelled "other" (3) like the walls. Nothing of the robot may show above the
  // bed's area; the shoulders (x ~ 0.15 m) touch the image's side edges, a few pixels at most.
  const SimFrame& f = *robot_.last_frame();
  int high = 0, shoulder = 0;
  for (std::size_t i = 0; i < f.labels.size(); ++i) {
    if (f.labels[i] != kLabelOther || !IsValidDepth(f.exact_depth.depth_m[i])) continue;
    const int u = static_cast<int>(i % f.intrinsics.width),
              v = static_cast<int>(i / f.intrinsics.width);
    const double z = f.exact_depth.depth_m[i];
    const Eigen::Vector3d p_C((u - f.intrinsics.cx) * z / f.intrinsics.fx,
                              (v - f.intrinsics.cy) * z / f.intrinsics.fy, z);
    const Eigen::Vector3d p_W = f.X_WC * p_C;
    if (p_W.z() > 0.9) ++(p_W.x() > 0.3 ? high : shoulder);
  }
  EXPECT_EQ(high, 0);
  EXPECT_LT(shoulder, static_cast<int>(f.labels.size() / 500));
}

TEST(SimRobotParamsTest, ValidateNamesTheField) {
  SimRobotParams p;
  p.base_speed_mps = 0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("base_speed_mps"), std::string::npos);
  }
}

}  // namespace
}  // namespace pushgrasp::sim
