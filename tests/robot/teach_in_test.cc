#include "pushgrasp/robot/teach_in.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace pushgrasp::robot {
namespace {

TEST(TeachInTest, DefaultIsValidAndTheDataFileHoldsTheSameSamples) {
  const SweepTrajectory d = DefaultSweepTrajectory();
  EXPECT_NO_THROW(d.Validate());
  const SweepTrajectory f =
      LoadSweepTrajectory(std::string(PUSHGRASP_SOURCE_DIR) + "/data/teach_in/sweep_grasp.yaml");
  EXPECT_EQ(f.t_s, d.t_s);
  EXPECT_EQ(f.wrist_rotation_rad, d.wrist_rotation_rad);
  EXPECT_EQ(f.hand_distance_m, d.hand_distance_m);
  EXPECT_EQ(f.closure, d.closure);
}

TEST(TeachInTest, SampleInterpolatesAndClamps) {
  const SweepTrajectory s =
      ParseSweepTrajectory("samples:\n  - [0, 0, 0, 0]\n  - [1, 0.2, -0.01, 1]\n", "t");
  double r, d, c;
  s.Sample(0.5, &r, &d, &c);
  EXPECT_DOUBLE_EQ(r, 0.1);
  EXPECT_DOUBLE_EQ(d, -0.005);
  EXPECT_DOUBLE_EQ(c, 0.5);
  s.Sample(5.0, &r, &d, &c);
  EXPECT_DOUBLE_EQ(c, 1.0);
  s.Sample(-1.0, &r, &d, &c);
  EXPECT_DOUBLE_EQ(c, 0.0);
}

TEST(TeachInTest, ErrorsNameTheSourceAndTheProblem) {
  EXPECT_THAT([] { ParseSweepTrajectory("samples: 3", "a.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("a.yaml")));
  EXPECT_THAT([] { ParseSweepTrajectory("samples:\n  - [0, 0, 0]\n", "b.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("samples[0]")));
  EXPECT_THAT(
      [] { ParseSweepTrajectory("samples:\n  - [0, 0, 0, 0]\n  - [1, 0, 0, 2]\n", "c.yaml"); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("closure")));
  EXPECT_THAT(
      [] { ParseSweepTrajectory("samples:\n  - [0, 0, 0, 0]\n  - [0, 0, 0, 1]\n", "d.yaml"); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("t_s")));
  EXPECT_THROW(LoadSweepTrajectory("/nonexistent.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::robot
