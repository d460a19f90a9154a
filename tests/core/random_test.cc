#include "pushgrasp/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace pushgrasp {
namespace {

TEST(RngTest, UniformAndNormalHaveTheRightMoments) {
  Rng rng(42);
  double s = 0, s2 = 0, u_min = 1, u_max = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.Normal();
    s += x;
    s2 += x * x;
    const double u = rng.Uniform();
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
  }
  EXPECT_NEAR(s / kN, 0.0, 0.01);
  EXPECT_NEAR(s2 / kN, 1.0, 0.01);
  EXPECT_GE(u_min, 0.0);
  EXPECT_LT(u_max, 1.0);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(rng.Index(7), 7u);
}

TEST(RngTest, SameSeedSameStreamAndDerivedSeedsDiffer) {
  Rng a(7), b(7), c(8);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    if (i == 0) {
      EXPECT_NE(x, c.Normal());
    }
  }
  std::set<std::uint64_t> seeds;
  for (std::uint64_t s = 0; s < 10; ++s)
    for (std::uint64_t k = 0; k < 10; ++k) seeds.insert(DeriveSeed(s, k));
  EXPECT_EQ(seeds.size(), 100u);
}

}  // namespace
}  // namespace pushgrasp
