#include "pushgrasp/core/types.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushgrasp {
namespace {

CameraIntrinsics Vga() { return {640, 480, 525.0, 525.0, 319.5, 239.5}; }

TEST(CameraIntrinsicsTest, ValidateNamesTheField) {
  CameraIntrinsics k = Vga();
  EXPECT_NO_THROW(k.Validate());
  k.fx = -1.0;
  try {
    k.Validate();
    FAIL() << "negative fx accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics.fx"), std::string::npos) << e.what();
  }
  k = Vga();
  k.cy = std::nan("");
  EXPECT_THROW(k.Validate(), std::invalid_argument);
  k = Vga();
  k.width = 0;
  EXPECT_THROW(k.Validate(), std::invalid_argument);
}

TEST(DepthToCloudTest, BackProjectsThroughThePinholeModel) {
  DepthImage depth{640, 480, std::vector<float>(640 * 480, 0.0f)};
  depth.depth_m[100 * 640 + 200] = 2.0f;
  depth.depth_m[0] = std::nanf("");
  depth.depth_m[1] = -1.0f;
  PointCloud cloud;
  DepthToCloud(depth, Vga(), &cloud);
  ASSERT_EQ(cloud.width, 640);
  ASSERT_EQ(cloud.height, 480);
  const Eigen::Vector3f p = cloud.points[100 * 640 + 200];
  EXPECT_FLOAT_EQ(p.z(), 2.0f);
  EXPECT_NEAR(p.x(), (200 - 319.5) / 525.0 * 2.0, 1e-6);
  EXPECT_NEAR(p.y(), (100 - 239.5) / 525.0 * 2.0, 1e-6);
  EXPECT_TRUE(std::isnan(cloud.points[0].z()));
  EXPECT_TRUE(std::isnan(cloud.points[1].z()));
  EXPECT_TRUE(std::isnan(cloud.points[2].z()));
}

TEST(DepthToCloudTest, RejectsMismatchedSizes) {
  DepthImage depth{320, 240, std::vector<float>(320 * 240, 1.0f)};
  PointCloud cloud;
  EXPECT_THROW(DepthToCloud(depth, Vga(), &cloud), std::invalid_argument);
  depth = {640, 480, std::vector<float>(10, 1.0f)};
  EXPECT_THROW(DepthToCloud(depth, Vga(), &cloud), std::invalid_argument);
}

TEST(DepthToCloudTest, AViewGivesTheSameCloudAsTheImage) {
  DepthImage depth{640, 480, std::vector<float>(640 * 480, 0.0f)};
  for (std::size_t i = 0; i < depth.depth_m.size(); i += 7) depth.depth_m[i] = 0.5f + 1e-5f * i;
  depth.depth_m[3] = std::nanf("");
  PointCloud from_image, from_view;
  DepthToCloud(depth, Vga(), &from_image);
  DepthToCloud(DepthImageView{640, 480, depth.depth_m}, Vga(), &from_view);
  ASSERT_EQ(from_view.width, 640);
  ASSERT_EQ(from_view.height, 480);
  ASSERT_EQ(from_view.size(), from_image.size());
  for (std::size_t i = 0; i < from_view.size(); ++i) {
    ASSERT_TRUE(from_view.points[i].cwiseEqual(from_image.points[i]).all() ||
                (std::isnan(from_view.points[i].z()) && std::isnan(from_image.points[i].z())))
        << "pixel " << i;
  }
  const std::vector<float> short_buffer(640 * 479, 1.0f);
  EXPECT_THROW(DepthToCloud(DepthImageView{640, 480, short_buffer}, Vga(), &from_view),
               std::invalid_argument);
}

TEST(PointCloudTest, ValidateChecksSize) {
  PointCloud cloud{2, 2, std::vector<Eigen::Vector3f>(3)};
  EXPECT_THROW(cloud.Validate(), std::invalid_argument);
  cloud.points.resize(4);
  EXPECT_NO_THROW(cloud.Validate());
}

TEST(PlaneTest, PlaneFrameHasZAlongNormalAndOriginOnPlane) {
  Plane plane;
  plane.normal = Eigen::Vector3f(0.1f, -0.9f, -0.4f).normalized();
  plane.d = 0.7f;
  const Eigen::Isometry3f X_FP = PlaneFrame(plane);
  EXPECT_TRUE(X_FP.linear().col(2).isApprox(plane.normal, 1e-6f));
  EXPECT_NEAR(plane.SignedDistance(X_FP.translation()), 0.0f, 1e-6f);
  EXPECT_TRUE((X_FP.linear().transpose() * X_FP.linear()).isIdentity(1e-5f));
  EXPECT_NEAR(X_FP.linear().determinant(), 1.0f, 1e-5f);
  const Eigen::Vector3f p_P(0.03f, -0.2f, 0.05f);
  EXPECT_NEAR(plane.SignedDistance(X_FP * p_P), 0.05f, 1e-6f);
}

TEST(PlaneTest, TransformPlaneKeepsSignedDistances) {
  Plane plane_B;
  plane_B.normal = Eigen::Vector3f(0, 0, 1);
  plane_B.d = -0.1f;
  Eigen::Isometry3f X_AB = Eigen::Isometry3f::Identity();
  X_AB.linear() = Eigen::AngleAxisf(0.4f, Eigen::Vector3f(1, 2, 3).normalized()).toRotationMatrix();
  X_AB.translation() = Eigen::Vector3f(0.5f, -1.0f, 2.0f);
  const Plane plane_A = TransformPlane(X_AB, plane_B);
  const Eigen::Vector3f p_B(0.2f, 0.3f, 0.4f);
  EXPECT_NEAR(plane_A.SignedDistance(X_AB * p_B), plane_B.SignedDistance(p_B), 1e-5f);
}

TEST(FitIntrinsicsTest, RecoversThePinholeModel) {
  DepthImage depth{640, 480, std::vector<float>(640 * 480, 0.0f)};
  for (std::size_t i = 0; i < depth.depth_m.size(); i += 7) depth.depth_m[i] = 0.5f + 1e-6f * i;
  const CameraIntrinsics truth{640, 480, 964.36, 960.0, 319.81, 223.36};
  PointCloud cloud;
  DepthToCloud(depth, truth, &cloud);
  const auto k = FitIntrinsics(cloud);
  ASSERT_TRUE(k);
  EXPECT_NEAR(k->fx, truth.fx, 1e-2);
  EXPECT_NEAR(k->fy, truth.fy, 1e-2);
  EXPECT_NEAR(k->cx, truth.cx, 1e-2);
  EXPECT_NEAR(k->cy, truth.cy, 1e-2);
  EXPECT_EQ(k->width, 640);
  PointCloud flat{100, 1, std::vector<Eigen::Vector3f>(100, Eigen::Vector3f(0, 0, 1))};
  EXPECT_FALSE(FitIntrinsics(flat));
}

}  // namespace
}  // namespace pushgrasp
