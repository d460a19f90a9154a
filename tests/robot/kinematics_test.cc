#include "pushgrasp/robot/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushgrasp::robot {
namespace {

JointLimits Limits() {
  JointLimits l;
  l.lower = Eigen::Vector2d(-1.0, 0.0);
  l.upper = Eigen::Vector2d(1.0, 2.0);
  return l;
}

TEST(KinematicsTest, LimitDistanceIsTheWorstJointsFractionOfItsRange) {
  EXPECT_DOUBLE_EQ(LimitDistance(Limits(), Eigen::Vector2d(0.0, 1.0)), 0.5);
  EXPECT_DOUBLE_EQ(LimitDistance(Limits(), Eigen::Vector2d(0.9, 1.0)), 0.05);
  EXPECT_LT(LimitDistance(Limits(), Eigen::Vector2d(0.0, 2.5)), 0.0);
  EXPECT_DOUBLE_EQ(MinLimitDistance(Limits(), {Eigen::Vector2d(0, 1), Eigen::Vector2d(0, 0.2)}),
                   0.1);
  EXPECT_TRUE(std::isinf(MinLimitDistance(Limits(), {})));
}

TEST(KinematicsTest, ContainsChecksEveryJointAndTheSize) {
  EXPECT_TRUE(Limits().Contains(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_FALSE(Limits().Contains(Eigen::Vector2d(1.01, 0.0)));
  EXPECT_FALSE(Limits().Contains(Eigen::Vector3d(0, 0, 0)));
}

TEST(KinematicsTest, PoseErrors) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a;
  b.translation() = Eigen::Vector3d(0.003, 0.004, 0);
  b.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(PositionError(a, b), 0.005, 1e-12);
  EXPECT_NEAR(OrientationError(a, b), 0.2, 1e-12);
}

}  // namespace
}  // namespace pushgrasp::robot
