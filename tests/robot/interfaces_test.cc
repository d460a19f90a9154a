#include "pushgrasp/robot/interfaces.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace pushgrasp::robot {
namespace {

using ::testing::_;

class MockArm final : public Arm {
 public:
  MOCK_METHOD(int, num_joints, (), (const, override));
  MOCK_METHOD(Eigen::VectorXd, JointPositions, (), (const, override));
  MOCK_METHOD(void, Servo, (const Eigen::VectorXd& q, double dt_s), (override));
};

class MockHand final : public Hand {
 public:
  MOCK_METHOD(void, CommandClosure, (double closure), (override));
  MOCK_METHOD(Eigen::VectorXd, FingerAngles, (), (const, override));
  MOCK_METHOD(void, Wait, (double duration_s), (override));
  MOCK_METHOD(double, EmptyClosedAngleSum, (), (const, override));
};

TEST(InterfacesTest, Pose2dToIsometry) {
  const Eigen::Isometry3d X = Pose2d{1.0, 2.0, M_PI / 2}.ToIsometry();
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(InterfacesTest, FollowJointTrajectoryStreamsServoAtTheTick) {
  MockArm arm;
  ON_CALL(arm, num_joints()).WillByDefault(::testing::Return(2));
  ON_CALL(arm, JointPositions()).WillByDefault(::testing::Return(Eigen::Vector2d(0, 0)));
  EXPECT_CALL(arm, num_joints()).Times(::testing::AnyNumber());
  EXPECT_CALL(arm, JointPositions()).Times(::testing::AnyNumber());
  ::testing::Sequence s;
  EXPECT_CALL(arm, Servo(_, ::testing::DoubleNear(0.01, 1e-12))).Times(9).InSequence(s);
  EXPECT_CALL(arm,
              Servo(Eigen::VectorXd(Eigen::Vector2d(1, 2)), ::testing::DoubleNear(0.01, 1e-12)))
      .InSequence(s);
  arm.FollowJointTrajectory({{0.1}, {Eigen::Vector2d(1, 2)}});
}

TEST(InterfacesTest, FollowJointTrajectoryRejectsBadInput) {
  MockArm arm;
  ON_CALL(arm, num_joints()).WillByDefault(::testing::Return(2));
  ON_CALL(arm, JointPositions()).WillByDefault(::testing::Return(Eigen::Vector2d(0, 0)));
  EXPECT_THROW(
      arm.FollowJointTrajectory({{0.1, 0.1}, {Eigen::Vector2d(1, 2), Eigen::Vector2d(0, 0)}}),
      std::invalid_argument);
  EXPECT_THROW(arm.FollowJointTrajectory({{0.1}, {Eigen::Vector3d(1, 2, 3)}}),
               std::invalid_argument);
  EXPECT_THROW(arm.FollowJointTrajectory({{0.1}, {}}), std::invalid_argument);
}

TEST(InterfacesTest, HandOpenCloseAndClosureTrajectory) {
  MockHand hand;
  ::testing::InSequence s;
  EXPECT_CALL(hand, CommandClosure(0.0));
  EXPECT_CALL(hand, Wait(0.4));
  EXPECT_CALL(hand, CommandClosure(1.0));
  EXPECT_CALL(hand, Wait(0.6));
  hand.Open();
  hand.Close();
  EXPECT_CALL(hand, CommandClosure(0.0));
  EXPECT_CALL(hand, Wait(0.5));
  EXPECT_CALL(hand, CommandClosure(::testing::DoubleNear(0.5, 1e-9)));
  EXPECT_CALL(hand, Wait(0.5));
  EXPECT_CALL(hand, CommandClosure(1.0));
  EXPECT_CALL(hand, Wait(0.5));
  hand.FollowClosureTrajectory({0.0, 1.0}, {0.0, 1.0}, 0.5);
}

}  // namespace
}  // namespace pushgrasp::robot
