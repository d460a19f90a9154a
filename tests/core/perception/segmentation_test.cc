#include "pushgrasp/core/perception/segmentation.h"

#include <gtest/gtest.h>

namespace pushgrasp {
namespace {

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SegmentationParamsTest, DefaultsAreValid) { EXPECT_NO_THROW(SegmentationParams{}.Validate()); }

TEST(SegmentationParamsTest, ErrorsNameTheField) {
  SegmentationParams p;
  p.cluster.tolerance_m = -0.01;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("cluster.tolerance_m"), std::string::npos);
  p = {};
  p.outlier.pixel_neighbours_k = 9;  // more than the 8 pixel neighbours
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("outlier.pixel_neighbours_k"), std::string::npos);
  p = {};
  p.plane.max_iterations = 0;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("plane.max_iterations"), std::string::npos);
  p = {};
  p.cluster.max_points = 5;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("cluster.max_points"), std::string::npos);
  p = {};
  p.outlier.stddev_mul = std::nan("");
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("outlier.stddev_mul"), std::string::npos);
  p = {};
  p.cluster.min_core_share = 1.0;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("cluster.min_core_share"), std::string::npos);
  p = {};
  p.cluster.core_radius_m = 0.0;
  EXPECT_NE(ErrorOf([&] { p.Validate(); }).find("cluster.core_radius_m"), std::string::npos);
}

TEST(FitPlaneLeastSquaresTest, RecoversPlaneOrientedTowardOrigin) {
  std::vector<Eigen::Vector3f> pts;
  const Eigen::Vector3f n = Eigen::Vector3f(0.2f, -0.3f, -1.0f).normalized();
  const float d = 0.8f;
  const Eigen::Vector3f a = n.unitOrthogonal();
  const Eigen::Vector3f b = n.cross(a);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) pts.push_back(-d * n + 0.05f * i * a + 0.03f * j * b);
  }
  const auto plane = FitPlaneLeastSquares(pts);
  ASSERT_TRUE(plane);
  EXPECT_GT(plane->d, 0.0f);
  EXPECT_NEAR(plane->d, d, 1e-5f);
  EXPECT_TRUE(plane->normal.isApprox(n, 1e-5f));
}

TEST(FitPlaneLeastSquaresTest, DegenerateInputGivesNothing) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 1}, {1, 0, 1}};
  EXPECT_FALSE(FitPlaneLeastSquares(pts));
  pts = {{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}};
  EXPECT_FALSE(FitPlaneLeastSquares(pts));
}

TEST(AppendSegmentTest, ComputesPlaneFrameStatistics) {
  PointCloud cloud{3, 2, {}};
  for (int i = 0; i < 6; ++i) cloud.points.emplace_back(0.01f * i, 0.0f, 1.0f - 0.02f * i);
  SegmentationResult result;
  result.plane_C.normal = Eigen::Vector3f(0, 0, -1);
  result.plane_C.d = 1.0f;  // the plane z = 1, seen from the origin
  result.X_CP = PlaneFrame(result.plane_C);
  const std::vector<std::int32_t> idx = {1, 3, 5};
  AppendSegment(cloud, idx, &result);
  ASSERT_EQ(result.segments.size(), 1u);
  const Segment& s = result.segments[0];
  EXPECT_EQ(s.id, 1);
  EXPECT_EQ(s.num_points(), 3);
  EXPECT_NEAR(s.max_height_m, 0.10f, 1e-5f);
  EXPECT_NEAR(s.mean_height_m, 0.06f, 1e-5f);
  EXPECT_NEAR(s.centroid_C.x(), 0.03f, 1e-6f);
  const auto pts = result.SegmentPoints(s);
  EXPECT_NEAR(pts[2].z(), 0.10f, 1e-5f);
  EXPECT_EQ(result.SegmentIndices(s)[1], 3);
}

}  // namespace
}  // namespace pushgrasp
