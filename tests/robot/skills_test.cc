#include "pushgrasp/robot/skills.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fakes.h"

namespace pushgrasp::robot {
namespace {

using ::testing::_;
using ::testing::AnyNumber;
using testing::FakeRobot;
using testing::Fingers;
using ::testing::Return;

// Joints 0-2 place the tool as FakeKinematics does, but joint 4 (an elbow, 0 or 1 where IK puts
// it) lowers it by 0.3 sin(pi q4): a joint-space line from one elbow setting to the other swings
// the tool 0.3 m down half-way. IK sets the elbow continuously, from the tool's y (0 at
// y <= 0.1, 1 at y >= 0.3) or from its heading (0 at heading 0, 1 at +-pi).
class SwingKinematics final : public Kinematics {
 public:
  enum class Elbow { kFromY, kFromHeading };
  explicit SwingKinematics(Elbow elbow) : elbow_(elbow) {}
  int num_joints(ArmSide) const override { return 7; }
  JointLimits Limits(ArmSide s) const override { return plain_.Limits(s); }
  Eigen::Isometry3d ToolPose(ArmSide s, const Eigen::VectorXd& q) const override {
    Eigen::Isometry3d X = plain_.ToolPose(s, q);
    X.translation().z() -= 0.3 * std::sin(M_PI * q[4]);
    return X;
  }
  IkResult SolveIk(ArmSide s, const Eigen::Isometry3d& X,
                   const Eigen::VectorXd& seed) const override {
    IkResult r = plain_.SolveIk(s, X, seed);
    const Eigen::Vector3d x = X.linear().col(0);
    r.q[4] = elbow_ == Elbow::kFromY ? std::clamp((X.translation().y() - 0.1) / 0.2, 0.0, 1.0)
                                     : std::abs(std::atan2(x.y(), x.x())) / M_PI;
    r.q[2] += 0.3 * std::sin(M_PI * r.q[4]);
    return r;
  }

 private:
  Elbow elbow_;
  testing::FakeKinematics plain_;
};

// A joint-space move whose line would swing the tool down goes up, over and down instead; a move
// whose line stays clear is the joint-space move it always was.
TEST(MoveToolJointTest, ASwingDownIsReplacedByAPathAboveBothEnds) {
  FakeRobot f;
  SwingKinematics swing(SwingKinematics::Elbow::kFromY);
  f.robot.kinematics = &swing;
  const auto lowest = [&] {
    double z = 1e9;
    for (const Eigen::VectorXd& q : f.arm.commanded) {
      z = std::min(z, swing.ToolPose(ArmSide::kRight, q).translation().z());
    }
    return z;
  };
  const Eigen::Isometry3d start = RodPose({0.5, -0.2, 0.3}, Eigen::Vector3d::UnitX());
  f.arm.Set(swing.SolveIk(ArmSide::kRight, start, Eigen::VectorXd::Zero(7)).q);
  const Eigen::Isometry3d goal = RodPose({0.5, 0.5, 0.35}, Eigen::Vector3d::UnitX());
  ASSERT_EQ(MoveToolJoint(f.robot, ArmSide::kRight, goal, 1.2), MoveOutcome::kDone);
  EXPECT_GT(lowest(), 0.3 - 0.005);  // the joint-space line dips to 0.0
  EXPECT_LT(PositionError(swing.ToolPose(ArmSide::kRight, f.arm.JointPositions()), goal), 1e-6);
  EXPECT_GE(f.arm.servo_calls, 120);  // no faster than duration_s

  f.arm.commanded.clear();
  f.arm.servo_calls = 0;
  const Eigen::Isometry3d near = RodPose({0.6, 0.55, 0.3}, Eigen::Vector3d::UnitX());
  ASSERT_EQ(MoveToolJoint(f.robot, ArmSide::kRight, near, 1.2), MoveOutcome::kDone);
  EXPECT_EQ(f.arm.servo_calls, 120);  // 8 waypoints over 1.2 s, 10 ms ticks: the plain move
  EXPECT_GT(lowest(), 0.3 - 1e-6);
}

TEST(GuardedMoveTest, StopsAtTheSurfaceItTouches) {
  FakeRobot f;
  f.world.surface_z_m = 0.3;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  const GuardedMoveResult r = GuardedMove(f.robot, ArmSide::kRight, -Eigen::Vector3d::UnitZ());
  EXPECT_EQ(r.outcome, GuardedOutcome::kContact);
  EXPECT_NEAR(r.X_WT_contact.translation().z(), 0.3, 0.001);
  EXPECT_NEAR(r.travel_m, 0.1, 0.001);
  EXPECT_GT(r.force_N, GuardedMoveParams{}.contact_force_N);
}

TEST(GuardedMoveTest, FailsAtTheStatedDepth) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  GuardedMoveParams p;
  p.max_travel_m = 0.07;
  const GuardedMoveResult r = GuardedMove(f.robot, ArmSide::kRight, -Eigen::Vector3d::UnitZ(), p);
  EXPECT_EQ(r.outcome, GuardedOutcome::kNoContact);
  EXPECT_NEAR(r.travel_m, 0.07, 1e-3);
}

TEST(GuardedMoveTest, UnreachableLineIsAnOutcome) {
  FakeRobot f;
  f.kin.reach_m = 0.65;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  const GuardedMoveResult r = GuardedMove(f.robot, ArmSide::kRight, Eigen::Vector3d::UnitX());
  EXPECT_EQ(r.outcome, GuardedOutcome::kUnreachable);
}

TEST(GuardedMoveTest, ParamsNameTheBadField) {
  GuardedMoveParams p;
  p.speed_mps = -1;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("speed_mps"));
  }
}

TEST(SweepGraspTest, SensorVerdictGraspedWhenFingersBlockedAndLoaded) {
  FakeRobot f;
  f.world.surface_z_m = 0.0;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.3});
  // The load appears once the hand closes (a stone in it).
  EXPECT_CALL(f.hand, CommandClosure(_)).Times(AnyNumber()).WillRepeatedly([&](double c) {
    if (c >= 1.0) f.world.load_N = 1.0;
    if (f.world.load_N > 0) {
      EXPECT_GE(c, 1.0) << "opened while holding the stone";
    }
  });
  Eigen::Isometry3d X_WG = RodPose({0.5, 0.0, 0.02}, Eigen::Vector3d::UnitY());
  const GraspSkillResult r = SweepGrasp(f.robot, X_WG);
  EXPECT_EQ(r.outcome, GraspOutcome::kGrasped);
  EXPECT_NEAR(r.load_N, 1.0, 0.05);
  EXPECT_EQ(r.contact.outcome, GuardedOutcome::kContact);
}

TEST(SweepGraspTest, SensorVerdictNotLiftedWhenTheFingersCloseOnNothing) {
  FakeRobot f;
  f.world.surface_z_m = 0.0;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.3});
  ON_CALL(f.hand, FingerAngles()).WillByDefault(Return(Fingers(9.6)));
  // It ends with the hand opened above the spot: nothing held is carried off by the retreat.
  double last_closure = -1.0;
  EXPECT_CALL(f.hand, CommandClosure(_)).Times(AnyNumber()).WillRepeatedly([&](double c) {
    last_closure = c;
  });
  const GraspSkillResult r =
      SweepGrasp(f.robot, RodPose({0.5, 0.0, 0.02}, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(r.outcome, GraspOutcome::kNotLifted);
  EXPECT_EQ(last_closure, 0.0);
}

// The arm's elbow is at 0. A hypothesis closing along -x puts it at 1, a move that swings the
// hand down: its flip is grasped. One closing along +x, or along y (whose flip swings as much),
// is grasped as it is.
TEST(SweepGraspTest, TheFlipComesFirstWhenTheMoveToThePoseSwingsTheHandDown) {
  for (const double heading : {M_PI, 0.0, 0.5 * M_PI}) {
    FakeRobot f;
    SwingKinematics swing(SwingKinematics::Elbow::kFromHeading);
    f.robot.kinematics = &swing;
    f.world.surface_z_m = 0.0;
    f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.3});
    const Eigen::Vector3d x(std::cos(heading), std::sin(heading), 0.0);
    const Eigen::Isometry3d X_WG = RodPose({0.5, 0.0, 0.02}, x);
    const GraspSkillResult r = SweepGrasp(f.robot, X_WG);
    const double expected = heading > 3.0 ? -1.0 : 1.0;
    EXPECT_NEAR(r.X_WG_used.linear().col(0).dot(x), expected, 1e-9) << heading;
    EXPECT_LT(PositionError(r.X_WG_used, X_WG), 1e-9);
  }
}

TEST(SweepGraspTest, UnreachableHypothesisIsAnOutcome) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.3});
  const GraspSkillResult r =
      SweepGrasp(f.robot, RodPose({3.0, 0.0, 0.02}, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(r.outcome, GraspOutcome::kUnreachable);
}

TEST(TransportTest, FingersClosingOnNothingMeanDropped) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  int reads = 0;
  ON_CALL(f.hand, FingerAngles()).WillByDefault([&] { return Fingers(++reads > 20 ? 9.6 : 5.0); });
  EXPECT_CALL(f.hand, CommandClosure(0.0)).Times(0);  // never opens: it has nothing to release
  const std::vector<Eigen::Isometry3d> path = {
      Eigen::Isometry3d(Eigen::Translation3d(0.2, -0.4, 0.5)),
      Eigen::Isometry3d(Eigen::Translation3d(-0.2, -0.3, 0.5))};
  const TransportResult r = Transport(f.robot, path);
  EXPECT_EQ(r.outcome, TransportOutcome::kDropped);
  EXPECT_GT(r.dropped_at_s, 0.0);
}

TEST(TransportTest, DeliversAndOpensTheHand) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  EXPECT_CALL(f.hand, CommandClosure(_)).Times(AnyNumber());
  EXPECT_CALL(f.hand, CommandClosure(0.0)).Times(::testing::AtLeast(1));
  const TransportResult r =
      Transport(f.robot, Eigen::Isometry3d(Eigen::Translation3d(-0.2, -0.3, 0.5)));
  EXPECT_EQ(r.outcome, TransportOutcome::kDelivered);
  EXPECT_NEAR(
      (MeasuredToolPose(f.robot, ArmSide::kRight).translation() - Eigen::Vector3d(-0.2, -0.3, 0.5))
          .norm(),
      0.0, 1e-6);
}

TEST(TransportTest, TheCarryComesToRestAtEveryCornerOfItsPath) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  EXPECT_CALL(f.hand, CommandClosure(_)).Times(AnyNumber());
  const Eigen::Vector3d corner(0.2, -0.4, 0.5);
  const std::vector<Eigen::Isometry3d> path = {
      Eigen::Isometry3d(Eigen::Translation3d(corner)),
      Eigen::Isometry3d(Eigen::Translation3d(-0.2, -0.3, 0.5))};
  ASSERT_EQ(Transport(f.robot, path).outcome, TransportOutcome::kDelivered);
  const std::vector<Eigen::Vector3d>& p = f.arm.tool_positions;
  ASSERT_GT(p.size(), 10u);
  std::size_t at_corner = 0;
  double peak_step = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    peak_step = std::max(peak_step, (p[k] - p[k - 1]).norm());
    if ((p[k] - corner).norm() < (p[at_corner] - corner).norm()) at_corner = k;
  }
  ASSERT_GT(at_corner, 0u);
  ASSERT_LT(at_corner + 1, p.size());
  EXPECT_NEAR((p[at_corner] - corner).norm(), 0.0, 1e-6);
  // The peak speed is the carry's; beside the corner it is near zero.
  const MoveParams carry = TransportParams{}.carry;
  EXPECT_NEAR(peak_step, carry.speed_mps * carry.tick_s, 0.1 * carry.speed_mps * carry.tick_s);
  EXPECT_LT((p[at_corner] - p[at_corner - 1]).norm(), 0.05 * peak_step);
  EXPECT_LT((p[at_corner + 1] - p[at_corner]).norm(), 0.05 * peak_step);
}

TEST(TransportTest, AnUnreachablePathIsAnOutcomeAndPutsTheStoneBackWhereItWas) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kRight, {0.5, 0, 0.4});
  EXPECT_CALL(f.hand, CommandClosure(_)).Times(AnyNumber());
  EXPECT_CALL(f.hand, CommandClosure(0.0)).Times(::testing::AtLeast(1));
  const TransportResult r =
      Transport(f.robot, Eigen::Isometry3d(Eigen::Translation3d(2.0, 0, 0.5)));
  EXPECT_EQ(r.outcome, TransportOutcome::kUnreachable);
  EXPECT_NEAR(
      (MeasuredToolPose(f.robot, ArmSide::kRight).translation() - Eigen::Vector3d(0.5, 0, 0.4))
          .norm(),
      0.0, 1e-6);
}

TEST(PushTest, DoneWhenNothingResists) {
  FakeRobot f;
  f.PlaceTool(ArmSide::kLeft, {0.4, 0.2, 0.5});
  const PushResult r = Push(f.robot, {0.5, 0.2, 0.1}, {0.7, 0.2, 0.1});
  EXPECT_EQ(r.outcome, PushOutcome::kDone);
  EXPECT_NEAR(r.pushed_m, 0.2, 1e-3);
  EXPECT_GT(MeasuredToolPose(f.robot, ArmSide::kLeft).translation().z(), 0.15);  // retracted
}

TEST(PushTest, TooHeavyWhenTheForceExceedsTheLimit) {
  FakeRobot f;
  f.world.wall_x_m = 0.6;
  f.PlaceTool(ArmSide::kLeft, {0.4, 0.2, 0.5});
  const PushResult r = Push(f.robot, {0.5, 0.2, 0.1}, {0.7, 0.2, 0.1});
  EXPECT_EQ(r.outcome, PushOutcome::kTooHeavy);
  EXPECT_NEAR(r.pushed_m, 0.1, 0.01);
  EXPECT_GT(r.max_force_N, PushParams{}.force_limit_N);
  EXPECT_LT(MeasuredToolPose(f.robot, ArmSide::kLeft).translation().x(), 0.6);  // backed off
}

// The rod's poses for a stroke, from where the base stands, and a base pose for a stroke beyond
// them: the Push skill and the loop's base move answer alike, and the push says where it began.
TEST(PushTest, PushPosesAndThePushBasePoseAgree) {
  FakeRobot f;
  f.kin.reach_m = 0.8;
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  EXPECT_TRUE(PushPoses(f.kin, {0.5, 0.2, 0.1}, {0.7, 0.2, 0.1}, {}, q0));
  const Eigen::Vector3d start(1.1, 0.2, 0.1), end(1.3, 0.2, 0.1);
  EXPECT_FALSE(PushPoses(f.kin, start, end, {}, q0));
  BasePlacementParams p;
  p.max_x_m = 1.0;
  const auto base = FindPushBasePose(f.kin, start, end, {}, q0, p);
  ASSERT_TRUE(base);
  EXPECT_TRUE(PushPoses(f.kin, start, end, *base, q0));
  f.base.MoveTo(*base);
  f.PlaceTool(ArmSide::kLeft, {base->x_m + 0.4, 0.2, 0.5});
  const PushResult r = Push(f.robot, start, end);
  EXPECT_EQ(r.outcome, PushOutcome::kDone);
  EXPECT_NEAR(r.base.x_m, base->x_m, 1e-9);
  p.max_x_m = 0.0;
  EXPECT_FALSE(FindPushBasePose(f.kin, start, end, {}, q0, p));
}

TEST(BasePlacementTest, FindsTheClosestBasePoseThatReaches) {
  testing::FakeKinematics k;
  k.reach_m = 0.8;
  const Eigen::Isometry3d X = RodPose({1.2, 0.0, 0.1}, Eigen::Vector3d::UnitX());
  EXPECT_FALSE(Reachable(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7)));
  BasePlacementParams p;
  p.max_x_m = 1.0;
  const auto pose = FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p);
  ASSERT_TRUE(pose.has_value());
  EXPECT_TRUE(Reachable(k, ArmSide::kRight, X, *pose, Eigen::VectorXd::Zero(7)));
  EXPECT_NEAR(pose->x_m, 0.4, p.step_m + 1e-9);
  EXPECT_NEAR(pose->y_m, 0.0, 1e-9);
  p.max_x_m = 0.0;
  EXPECT_FALSE(FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p));
}

// The cell found reaches the target moved by the margin toward and away from it, so a base that
// stops a little off the cell, or a target perceived a little elsewhere, is still in reach; with
// several poses every one must be reached from the cell.
TEST(BasePlacementTest, TheFoundPoseReachesEveryTargetWithItsMargin) {
  testing::FakeKinematics k;
  k.reach_m = 0.8;
  const Eigen::Isometry3d X = RodPose({1.2, 0.0, 0.1}, Eigen::Vector3d::UnitX());
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  BasePlacementParams p;
  p.max_x_m = 1.0;
  p.target_margin_m = 0.0;
  const auto bare = FindBasePose(k, ArmSide::kRight, X, {}, q0, p);
  p.target_margin_m = 0.06;
  const auto kept = FindBasePose(k, ArmSide::kRight, X, {}, q0, p);
  ASSERT_TRUE(bare && kept);
  EXPECT_GT(kept->x_m, bare->x_m + 0.5 * p.step_m);  // a cell deeper into the reach
  for (const double shift : {-0.06, 0.06}) {
    Eigen::Isometry3d Y = X;
    Y.translation().x() += shift;
    EXPECT_TRUE(Reachable(k, ArmSide::kRight, Y, *kept, q0)) << shift;
  }
  Eigen::Isometry3d far = X;
  far.translation().x() = 1.4;
  const Eigen::Isometry3d both[2] = {X, far};
  const auto pose = FindBasePose(k, ArmSide::kRight, both, {}, q0, p);
  ASSERT_TRUE(pose);
  EXPECT_TRUE(Reachable(k, ArmSide::kRight, far, *pose, q0));
  EXPECT_GT(pose->x_m, kept->x_m);
  EXPECT_THROW(FindBasePose(k, ArmSide::kRight, std::span<const Eigen::Isometry3d>(), {}, q0, p),
               std::invalid_argument);
  p.target_margin_m = -0.01;
  EXPECT_THROW(FindBasePose(k, ArmSide::kRight, X, {}, q0, p), std::invalid_argument);
}

// A kinematics that counts its IK calls.
class CountingKinematics final : public Kinematics {
 public:
  int num_joints(ArmSide s) const override { return k.num_joints(s); }
  JointLimits Limits(ArmSide s) const override { return k.Limits(s); }
  Eigen::Isometry3d ToolPose(ArmSide s, const Eigen::VectorXd& q) const override {
    return k.ToolPose(s, q);
  }
  IkResult SolveIk(ArmSide s, const Eigen::Isometry3d& X, const Eigen::VectorXd& q) const override {
    ++calls;
    return k.SolveIk(s, X, q);
  }
  testing::FakeKinematics k;
  mutable int calls = 0;
};

TEST(BasePlacementTest, KeepOutBoxesAndTheTargetDistanceLimitTheCellsTried) {
  CountingKinematics k;
  k.k.reach_m = 0.8;
  const Eigen::Isometry3d X = RodPose({1.2, 0.0, 0.1}, Eigen::Vector3d::UnitX());
  BasePlacementParams p;
  p.max_x_m = 1.0;
  const auto all = FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p);
  const int all_calls = k.calls;
  ASSERT_TRUE(all.has_value());
  // The same answer with only the cells within the arm's reach of the target tried.
  k.calls = 0;
  p.max_target_distance_m = 0.85;
  const auto near = FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p);
  ASSERT_TRUE(near.has_value());
  EXPECT_NEAR(near->x_m, all->x_m, 1e-9);
  EXPECT_LT(k.calls, all_calls / 2);
  // A keep-out box over the nearest cells pushes the base beyond it.
  p.keep_out_W = {Eigen::AlignedBox2d(Eigen::Vector2d(0.3, -1.0), Eigen::Vector2d(0.7, 1.0))};
  const auto kept = FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p);
  ASSERT_TRUE(kept.has_value());
  EXPECT_GT(kept->x_m, 0.7);
  EXPECT_TRUE(Reachable(k, ArmSide::kRight, X, *kept, Eigen::VectorXd::Zero(7)));
  p.keep_out_W = {Eigen::AlignedBox2d(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1))};
  EXPECT_THROW(FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p),
               std::invalid_argument);
  p.keep_out_W.clear();
  p.max_target_distance_m = -1;
  EXPECT_THROW(FindBasePose(k, ArmSide::kRight, X, {}, Eigen::VectorXd::Zero(7), p),
               std::invalid_argument);
}

TEST(BasePlacementTest, RelocateMovesOnlyWhenNeeded) {
  FakeRobot f;
  f.kin.reach_m = 0.8;
  BasePlacementParams p;
  p.max_x_m = 1.0;
  EXPECT_EQ(
      RelocateBase(f.robot, ArmSide::kRight, RodPose({0.5, 0, 0.1}, Eigen::Vector3d::UnitX()), p),
      RelocateOutcome::kNotNeeded);
  EXPECT_EQ(
      RelocateBase(f.robot, ArmSide::kRight, RodPose({1.2, 0, 0.1}, Eigen::Vector3d::UnitX()), p),
      RelocateOutcome::kMoved);
  EXPECT_EQ(f.base.moves, 1);
}

TEST(SafePoseTest, GoesThroughReadyToSafe) {
  FakeRobot f;
  SafePoseParams p;
  p.q_ready = Eigen::VectorXd::Constant(7, 0.5);
  p.q_safe = Eigen::VectorXd::Constant(7, -0.5);
  MoveToSafePose(f.robot, ArmSide::kRight, p);
  EXPECT_TRUE(f.arm.JointPositions().isApprox(p.q_safe));
  EXPECT_GT(f.arm.servo_calls, 100);
  p.q_safe.resize(0);
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(RodPoseTest, PointsDownWithXAlongTheLine) {
  const Eigen::Isometry3d X = RodPose({1, 2, 3}, {0, 2, 5});
  EXPECT_TRUE(X.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(X.linear().col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace pushgrasp::robot
