#include "pushgrasp/sim/sim_robot.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <vector>

#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/faults.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/skill_trial.h"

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

// The camera renders when asked and only then: stepping the physics renders nothing.
TEST_F(SimRobotTest, FramesAreRenderedOnlyWhenCaptured) {
  const robot::Robot& R = robot_.robot();
  R.hand->Wait(0.5);
  EXPECT_EQ(robot_.capture_stats().frames, 0);
  R.camera->Capture();
  R.clock->Wait(0.2);
  R.camera->Capture();
  EXPECT_EQ(robot_.capture_stats().frames, 2);
  EXPECT_GT(robot_.capture_stats().cpu_s, 0.0);
}

// The arms in their safe poses are not near the bed: the resting stone falls asleep.
TEST(SimRobotSleepTest, TheStoneSleepsWhileTheArmsAreAway) {
  ScenarioParams p = ScenarioPreset("single");
  p.seed = 2;
  WorldSpec spec = BuildScenarioWorld(p);
  spec.params.sleep.enabled = true;
  AddRobot(&spec);
  Simulation sim(spec);
  SimRobot robot(sim);
  sim.Settle(0.3, 0.5, 0.01);
  robot.robot().clock->Wait(1.5);
  EXPECT_TRUE(sim.asleep(0));
  EXPECT_GT(sim.step_stats().sleeping_stone_steps, 0);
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

// ---- injected faults (faults.h) ---------------------------------------------------------------

WorldSpec SingleStoneSpec() {
  ScenarioParams p = ScenarioPreset("single");
  p.seed = 2;
  WorldSpec spec = BuildScenarioWorld(p);
  AddRobot(&spec);
  return spec;
}

// A settled single-stone world whose robot injects `faults` and records what it injected.
struct FaultyRobot {
  explicit FaultyRobot(const FaultParams& faults)
      : sim(SingleStoneSpec()), robot(sim, With(faults)) {
    sim.Settle(0.3, 0.5, 0.01);
    robot.set_fault_callback([this](const FaultEvent& e) { events.push_back(e); });
  }
  static SimRobotParams With(const FaultParams& faults) {
    SimRobotParams p;
    p.faults = faults;
    return p;
  }
  int Count(const std::string& fault) const {
    int n = 0;
    for (const FaultEvent& e : events) n += e.fault == fault;
    return n;
  }
  Simulation sim;
  SimRobot robot;
  std::vector<FaultEvent> events;
};

bool NoDepth(const robot::CameraFrame& f) {
  for (const float z : f.depth.depth_m) {
    if (z > 0) return false;
  }
  return true;
}

TEST(SimRobotFaultsTest, DepthDropoutsComeAloneAndInBurstsAndRepeatWithTheSeed) {
  FaultParams faults;
  faults.depth_dropout.probability = 0.2;
  faults.depth_dropout.max_burst_frames = 4;
  std::vector<bool> empty[2];
  for (int run = 0; run < 2; ++run) {
    FaultyRobot r(faults);
    for (int i = 0; i < 40; ++i) empty[run].push_back(NoDepth(r.robot.robot().camera->Capture()));
    int n = 0;
    for (const bool e : empty[run]) n += e;
    EXPECT_EQ(r.Count("depth_dropout"), n);
  }
  EXPECT_EQ(empty[0], empty[1]);  // same seeds, same frames
  int dropped = 0, longest = 0, shortest = 100;
  for (std::size_t i = 0; i < empty[0].size();) {
    if (!empty[0][i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < empty[0].size() && empty[0][j]) ++j;
    // Bursts may follow each other: a run of empty frames is one burst or a few.
    longest = std::max(longest, static_cast<int>(j - i));
    shortest = std::min(shortest, static_cast<int>(j - i));
    dropped += static_cast<int>(j - i);
    i = j;
  }
  EXPECT_GT(dropped, 4);
  EXPECT_LT(dropped, 36);
  EXPECT_GE(longest, 2);  // a burst
  EXPECT_LE(longest, 8);
  FaultyRobot clean{FaultParams{}};
  EXPECT_FALSE(NoDepth(clean.robot.robot().camera->Capture()));
}

TEST(SimRobotFaultsTest, ForceSpikesHitOneReadAndLeaveTheNoiseAlone) {
  FaultParams faults;
  faults.ft.spike_probability = 1.0;
  faults.ft.spike_N = 30.0;
  FaultyRobot spiky(faults), clean{FaultParams{}};
  for (int i = 0; i < 5; ++i) {
    const robot::Wrench a = spiky.robot.robot().right_ft->Read();
    const robot::Wrench b = clean.robot.robot().right_ft->Read();
    // Same physics, same noise stream: the difference is the spike alone.
    EXPECT_NEAR((a.force_N - b.force_N).norm(), 30.0, 1e-9);
    EXPECT_NEAR((a.torque_Nm - b.torque_Nm).norm(), 0.0, 1e-12);
  }
  EXPECT_EQ(spiky.Count("ft_spike"), 5);
  // One spiking read in ten does not move the tare (a median) by more than the noise.
  faults.ft.spike_probability = 0.1;
  FaultyRobot some(faults);
  FaultyRobot clean2{FaultParams{}};
  const Eigen::Vector3d t1 = robot::TareForce(some.robot.robot(), ArmSide::kRight, 10, 0.01);
  const Eigen::Vector3d t0 = robot::TareForce(clean2.robot.robot(), ArmSide::kRight, 10, 0.01);
  EXPECT_LT((t1 - t0).norm(), 0.3) << some.Count("ft_spike") << " spikes";
}

TEST(SimRobotFaultsTest, ForceBiasWalksWithTime) {
  FaultParams faults;
  faults.ft.bias_walk_N_per_sqrt_s = 1.0;
  FaultyRobot walking(faults), clean{FaultParams{}};
  const auto diff = [&] {
    return (walking.robot.robot().right_ft->Read().force_N -
            clean.robot.robot().right_ft->Read().force_N)
        .norm();
  };
  EXPECT_NEAR(diff(), 0.0, 1e-12);  // the first read starts the walk
  walking.robot.robot().hand->Wait(4.0);
  clean.robot.robot().hand->Wait(4.0);
  const double d = diff();  // std 2 N per axis after 4 s
  EXPECT_GT(d, 0.2);
  EXPECT_LT(d, 15.0);
  EXPECT_EQ(walking.Count("ft_bias_walk"), 1);
}

TEST(SimRobotFaultsTest, OdometryDriftsByTheExtraAmount) {
  FaultParams faults;
  faults.odometry.drift_per_m = 0.5;
  FaultyRobot drifting(faults), clean{FaultParams{}};
  const robot::Pose2d target{-0.2, 0.1, 0.0};
  double err[2];
  FaultyRobot* robots[2] = {&clean, &drifting};
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(robots[i]->robot.robot().base->MoveTo(target));
    const robot::Pose2d o = robots[i]->robot.robot().base->Odometry();
    const robot::Pose2d t = robots[i]->robot.TrueBasePose();
    err[i] = std::hypot(o.x_m - t.x_m, o.y_m - t.y_m);
  }
  // The same draws scaled: (0.01 + 0.5) / 0.01 times the default error.
  EXPECT_GT(err[0], 0.0);
  EXPECT_NEAR(err[1] / err[0], 51.0, 1e-6);
  EXPECT_EQ(drifting.Count("odometry_drift"), 1);
}

// The drive round the bed to the view behind it: out sideways, along the lane turning half round,
// and in; each leg gets there.
TEST(SimRobotFaultsTest, TheBaseDrivesRoundTheBedTurningHalfRound) {
  FaultyRobot r{FaultParams{}};
  const robot::Pose2d legs[3] = {{0.0, -0.92, 0.0}, {1.5, -0.92, M_PI}, {1.5, 0.0, M_PI}};
  for (const robot::Pose2d& leg : legs) {
    EXPECT_TRUE(r.robot.robot().base->MoveTo(leg)) << leg.x_m << " " << leg.y_m;
  }
  const robot::Pose2d o = r.robot.robot().base->Odometry();
  EXPECT_NEAR(o.x_m, 1.5, 0.05);
  EXPECT_NEAR(o.y_m, 0.0, 0.05);
  EXPECT_NEAR(o.yaw_rad, M_PI, 0.05);
}

TEST(SimRobotFaultsTest, ABaseMoveStopsShortAndSaysSo) {
  FaultParams faults;
  faults.base_short.probability = 1.0;
  faults.base_short.min_fraction = faults.base_short.max_fraction = 0.5;
  FaultyRobot r(faults);
  const robot::Pose2d start = r.robot.TrueBasePose();
  EXPECT_FALSE(r.robot.robot().base->MoveTo({start.x_m - 0.2, start.y_m, start.yaw_rad}));
  const robot::Pose2d end = r.robot.TrueBasePose(), odo = r.robot.robot().base->Odometry();
  EXPECT_NEAR(end.x_m, start.x_m - 0.1, 0.01);  // half of the way
  EXPECT_NEAR(odo.x_m, end.x_m, 0.01);          // odometry knows where it went
  EXPECT_EQ(r.Count("base_short"), 1);
}

TEST(SimRobotFaultsTest, AServoTimeoutLeavesTheArmShortAndMoveJointsSaysSo) {
  FaultParams faults;
  faults.servo_timeout.probability = 1.0;
  faults.servo_timeout.min_fraction = faults.servo_timeout.max_fraction = 0.5;
  FaultyRobot r(faults), clean{FaultParams{}};
  const Eigen::VectorXd q = r.robot.ReadyPose(ArmSide::kRight);
  EXPECT_FALSE(robot::MoveJoints(r.robot.robot(), ArmSide::kRight, q, 1.0));
  EXPECT_GT((r.robot.robot().right_arm->JointPositions() - q).cwiseAbs().maxCoeff(), 0.2);
  EXPECT_EQ(r.Count("servo_timeout"), 1);
  EXPECT_TRUE(robot::MoveJoints(clean.robot.robot(), ArmSide::kRight, q, 1.0));
  EXPECT_EQ(
      robot::MoveToolJoint(r.robot.robot(), ArmSide::kRight,
                           robot::MeasuredToolPose(clean.robot.robot(), ArmSide::kRight), 1.0),
      robot::MoveOutcome::kTimeout);
}

TEST(SimRobotFaultsTest, AStoneSlippingOutInTheCarryIsReportedDropped) {
  SkillTrialParams p;
  p.seed = 5;  // a large stone, held securely without faults (skill_trial_test)
  p.robot.faults.slip.probability = 1.0;
  p.robot.faults.slip.min_delay_s = p.robot.faults.slip.max_delay_s = 1.0;
  const SkillTrialResult r = RunSkillTrial(p);
  ASSERT_EQ(r.grasp.outcome, robot::GraspOutcome::kGrasped);
  ASSERT_TRUE(r.transported);
  EXPECT_EQ(r.transport.outcome, robot::TransportOutcome::kDropped);
  EXPECT_FALSE(r.truth_in_container);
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
