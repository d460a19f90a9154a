#pragma once
// A small fake robot for the skills' logic tests: ideal joints, a tool whose position is q[0..2]
// and heading q[3] (pointing down), a flat stiff surface at surface_z_m for the F/T sensor, and a
// GoogleMock hand.

#include <gmock/gmock.h>

#include <cmath>
#include <vector>

#include "pushgrasp/robot/interfaces.h"
#include "pushgrasp/robot/kinematics.h"
#include "pushgrasp/robot/skills.h"

namespace pushgrasp::robot::testing {

class FakeKinematics final : public Kinematics {
 public:
  double reach_m = 1.0;  ///< tool positions farther than this from the base origin: unreachable
  int num_joints(ArmSide) const override { return 7; }
  JointLimits Limits(ArmSide) const override {
    JointLimits l;
    l.lower = Eigen::VectorXd::Constant(7, -4.0);
    l.upper = Eigen::VectorXd::Constant(7, 4.0);
    return l;
  }
  Eigen::Isometry3d ToolPose(ArmSide, const Eigen::VectorXd& q) const override {
    return RodPose(q.head<3>(), Eigen::Vector3d(std::cos(q[3]), std::sin(q[3]), 0));
  }
  IkResult SolveIk(ArmSide, const Eigen::Isometry3d& X,
                   const Eigen::VectorXd& seed) const override {
    IkResult r;
    r.q = seed;
    const Eigen::Vector3d z = X.linear().col(2), x = X.linear().col(0);
    r.q.head<3>() = X.translation();
    // The heading nearest the seed's (a seeded solver does not jump a turn).
    r.q[3] = seed[3] + std::remainder(std::atan2(x.y(), x.x()) - seed[3], 2 * M_PI);
    r.reachable = X.translation().norm() <= reach_m && z.z() < -0.999;
    return r;
  }
};

struct FakeWorld {
  double surface_z_m = -1e9;  ///< stiff floor under the tool
  double wall_x_m = 1e9;      ///< stiff wall the tool runs into along +x
  double stiffness_N_m = 2e4;
  double load_N = 0.0;  ///< weight hanging below the wrist (pulls the sensor down)
  double time_s = 0.0;
};

class FakeArm final : public Arm {
 public:
  explicit FakeArm(FakeWorld* w) : w_(w), q_(Eigen::VectorXd::Zero(7)) {}
  int num_joints() const override { return 7; }
  Eigen::VectorXd JointPositions() const override { return q_; }
  void Servo(const Eigen::VectorXd& q, double dt_s) override {
    q_ = q;
    w_->time_s += dt_s;
    ++servo_calls;
    tool_positions.push_back(q.head<3>());
    commanded.push_back(q);
  }
  void Set(const Eigen::VectorXd& q) { q_ = q; }
  int servo_calls = 0;
  std::vector<Eigen::Vector3d> tool_positions;  ///< after every Servo (FakeKinematics' tool)
  std::vector<Eigen::VectorXd> commanded;       ///< every Servo's joint positions

 private:
  FakeWorld* w_;
  Eigen::VectorXd q_;
};

class FakeFt final : public ForceTorqueSensor {
 public:
  FakeFt(FakeWorld* w, const FakeArm* arm, const FakeKinematics* k) : w_(w), arm_(arm), k_(k) {}
  Wrench Read() const override {
    const Eigen::Isometry3d X = k_->ToolPose(ArmSide::kRight, arm_->JointPositions());
    Eigen::Vector3d f_W(0, 0, -w_->load_N);
    const double pen_z = w_->surface_z_m - X.translation().z();
    if (pen_z > 0) f_W.z() += w_->stiffness_N_m * pen_z;
    const double pen_x = X.translation().x() - w_->wall_x_m;
    if (pen_x > 0) f_W.x() -= w_->stiffness_N_m * pen_x;
    Wrench r;
    r.force_N = X.linear().transpose() * f_W;
    return r;
  }

 private:
  FakeWorld* w_;
  const FakeArm* arm_;
  const FakeKinematics* k_;
};

class MockHand : public Hand {
 public:
  MOCK_METHOD(void, CommandClosure, (double closure), (override));
  MOCK_METHOD(Eigen::VectorXd, FingerAngles, (), (const, override));
  MOCK_METHOD(void, Wait, (double duration_s), (override));
  MOCK_METHOD(double, EmptyClosedAngleSum, (), (const, override));
};

class FixedBase final : public MobileBase {
 public:
  bool MoveTo(const Pose2d& p) override {
    pose = p;
    ++moves;
    return true;
  }
  Pose2d Odometry() const override { return pose; }
  Pose2d pose;
  int moves = 0;
};

/// The fake world's time (the arms' servo ticks advance it too); counts what was waited.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(FakeWorld* w) : w_(w) {}
  double Now() const override { return w_->time_s; }
  void Wait(double duration_s) override {
    w_->time_s += duration_s;
    waited_s += duration_s;
  }
  double waited_s = 0.0;

 private:
  FakeWorld* w_;
};

/// Six finger angles summing to `sum`.
inline Eigen::VectorXd Fingers(double sum) { return Eigen::VectorXd::Constant(6, sum / 6.0); }

/// Everything wired together; the hand is a NiceMock whose defaults read "holding something".
struct FakeRobot {
  FakeRobot()
      : arm(&world),
        left(&world),
        ft(&world, &arm, &kin),
        left_ft(&world, &left, &kin),
        clock(&world) {
    using ::testing::Return;
    ON_CALL(hand, EmptyClosedAngleSum()).WillByDefault(Return(9.6));
    ON_CALL(hand, FingerAngles()).WillByDefault(Return(Fingers(5.0)));
    robot.right_arm = &arm;
    robot.left_arm = &left;
    robot.right_ft = &ft;
    robot.left_ft = &left_ft;
    robot.hand = &hand;
    robot.base = &base;
    robot.kinematics = &kin;
    robot.clock = &clock;
  }
  void PlaceTool(ArmSide side, const Eigen::Vector3d& p) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
    q.head<3>() = p;
    (side == ArmSide::kRight ? arm : left).Set(q);
  }
  FakeWorld world;
  FakeKinematics kin;
  FakeArm arm, left;
  FakeFt ft, left_ft;
  ::testing::NiceMock<MockHand> hand;
  FixedBase base;
  FakeClock clock;
  Robot robot;
};

}  // namespace pushgrasp::robot::testing
