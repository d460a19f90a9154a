#include "pushgrasp/sim/grasp_samples.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace pushgrasp::sim {
namespace {

TEST(BedGraspHypothesesTest, OnTheBedApproachedFromAboveWithinTheSizes) {
  const BedParams bed;
  const BedGraspSampleParams p;
  const auto hyps = BedGraspHypotheses(bed, 200, p);
  ASSERT_EQ(hyps.size(), 200u);
  for (const FilteredHypothesis& h : hyps) {
    const Eigen::Isometry3d X = h.hypothesis.X_FG.cast<double>();
    const Eigen::Vector3d t = X.translation();
    EXPECT_LE(std::abs(t.x() - bed.center_x_m), 0.5 * bed.length_m - p.margin_m + 1e-6);
    EXPECT_LE(std::abs(t.y() - bed.center_y_m), 0.5 * bed.width_m - p.margin_m + 1e-6);
    const double h_m = h.hypothesis.box.height;
    EXPECT_GE(h_m, p.min_size_m - 1e-6);
    EXPECT_LE(h_m, p.max_size_m + 1e-6);
    EXPECT_NEAR(t.z(), bed.surface_z_m + 0.5 * h_m, 1e-5);
    EXPECT_LT((X.linear().col(2) + Eigen::Vector3d::UnitZ()).norm(), 1e-6);  // z_G down
    EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-5);
    EXPECT_NEAR(X.linear().col(0).z(), 0.0, 1e-6);
    EXPECT_LE(h.hypothesis.box.footprint.width, h.hypothesis.box.footprint.length);
    EXPECT_FLOAT_EQ(h.hypothesis.opening_m, h.hypothesis.box.footprint.width);
    EXPECT_EQ(h.support, p.support);
  }
}

TEST(BedGraspHypothesesTest, DeterministicAndPrefixStable) {
  const BedParams bed;
  const auto a = BedGraspHypotheses(bed, 50), b = BedGraspHypotheses(bed, 10);
  ASSERT_EQ(b.size(), 10u);
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_TRUE(a[i].hypothesis.X_FG.isApprox(b[i].hypothesis.X_FG, 0.0f));
  }
  BedGraspSampleParams other;
  other.seed = 2;
  EXPECT_FALSE(BedGraspHypotheses(bed, 1, other)[0].hypothesis.X_FG.isApprox(a[0].hypothesis.X_FG));
}

TEST(BedGraspHypothesesTest, BadParamsNameTheField) {
  BedGraspSampleParams p;
  p.max_size_m = 0.01;
  try {
    BedGraspHypotheses(BedParams{}, 1, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_size_m"), std::string::npos);
  }
  EXPECT_THROW(BedGraspHypotheses(BedParams{}, -1), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::sim
