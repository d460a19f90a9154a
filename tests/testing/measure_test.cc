#include "testing/measure.h"

#include <gtest/gtest.h>

namespace pushgrasp::testing {
namespace {

TEST(MeasureTest, MedianOfOddEvenAndEmpty) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Median({}), 0.0);
}

TEST(MeasureTest, ReadPassSumsEveryCoordinate) {
  PointCloud cloud;
  for (int i = 0; i < 16; ++i) cloud.points.emplace_back(1.0f, 2.0f, static_cast<float>(i));
  EXPECT_FLOAT_EQ(ReadPass(cloud), 16 * 3.0f + 120.0f);
}

TEST(MeasureTest, MappedFindsTheLibrariesOfThisProcessOnly) {
  EXPECT_TRUE(Mapped("libc.so"));
  EXPECT_FALSE(Mapped("libno_such_library_pushgrasp"));
}

TEST(MeasureTest, ThreadCpuTimeAdvancesWithWork) {
  const double t0 = ThreadCpuMs();
  volatile double x = 0;
  for (int i = 0; i < 20000000; ++i) x = x + 1e-9 * i;
  EXPECT_GT(ThreadCpuMs(), t0);
}

}  // namespace
}  // namespace pushgrasp::testing
