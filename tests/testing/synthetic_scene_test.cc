#include "testing/synthetic_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pushgrasp::testing {
namespace {

SyntheticSceneParams Clean(int width, int height) {
  SyntheticSceneParams p;
  p.width = width;
  p.height = height;
  p.noise_sigma_m = 0.0;
  p.flying_fraction = 0.0;
  return p;
}

float FootprintRadius(const SyntheticObject& o) {
  return o.kind == SyntheticObject::Kind::kBox ? 0.5f * o.size.head<2>().norm()
                                               : 0.5f * o.size.head<2>().maxCoeff();
}

TEST(SyntheticSceneTest, CameraAndPlane) {
  SyntheticSceneParams p = Clean(320, 240);
  const SyntheticScene s = MakeSyntheticScene(p);
  EXPECT_DOUBLE_EQ(s.intrinsics.fx, 160.0 / std::tan(0.5 * p.hfov_rad));
  EXPECT_DOUBLE_EQ(s.intrinsics.fy, s.intrinsics.fx);
  EXPECT_DOUBLE_EQ(s.intrinsics.cx, 159.5);
  EXPECT_DOUBLE_EQ(s.intrinsics.cy, 119.5);
  EXPECT_NEAR(s.plane_C.normal.norm(), 1.0f, 1e-6f);
  EXPECT_GT(s.plane_C.d, 0.0f);
  EXPECT_NEAR(std::acos(-s.plane_C.normal.z()), p.tilt_rad, 1e-6);
  EXPECT_NEAR(s.plane_C.SignedDistance({0.0f, 0.0f, static_cast<float>(p.distance_m)}), 0.0f,
              1e-6f);
  EXPECT_TRUE(s.X_CP.isApprox(PlaneFrame(s.plane_C)));
  ASSERT_EQ(s.cloud_C.width, 320);
  ASSERT_EQ(s.cloud_C.height, 240);
  PointCloud expected;
  DepthToCloud(s.depth, s.intrinsics, &expected);
  EXPECT_EQ(s.cloud_C.points, expected.points);
  EXPECT_EQ(s.labels.size(), s.cloud_C.size());
}

TEST(SyntheticSceneTest, ObjectsAreSizedAndSeparated) {
  const SyntheticSceneParams p = Clean(160, 120);
  const SyntheticScene s = MakeSyntheticScene(p);
  ASSERT_EQ(s.objects.size(), 10u);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SyntheticObject& a = s.objects[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(a.size[k], p.min_size_m - 1e-6);
      EXPECT_LE(a.size[k], p.max_size_m + 1e-6);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const SyntheticObject& b = s.objects[j];
      EXPECT_GE((a.center_P - b.center_P).norm(),
                FootprintRadius(a) + FootprintRadius(b) + p.min_gap_m - 1e-6);
    }
  }
}

// Without noise every pixel lies exactly on the surface its label names.
TEST(SyntheticSceneTest, NoiselessPixelsLieOnTheirSurface) {
  const SyntheticScene s = MakeSyntheticScene(Clean(320, 240));
  const Eigen::Isometry3f X_PC = s.X_CP.inverse();
  std::vector<int> counts(s.objects.size() + 1, 0);
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    const Eigen::Vector3f& p_C = s.cloud_C.points[i];
    ASSERT_TRUE(p_C.allFinite());
    const int label = s.labels[i];
    ++counts[label];
    if (label == 0) {
      EXPECT_NEAR(s.plane_C.SignedDistance(p_C), 0.0f, 1e-5f);
      continue;
    }
    const SyntheticObject& o = s.objects[label - 1];
    const Eigen::Vector3f p_P = X_PC * p_C;
    const Eigen::Vector2f q = Eigen::Rotation2Df(-o.yaw) * (p_P.head<2>() - o.center_P);
    const Eigen::Vector3f p_O(q.x(), q.y(), p_P.z());
    const Eigen::Vector3f half(0.5f * o.size.x(), 0.5f * o.size.y(), o.size.z());
    constexpr float kEps = 1e-5f;
    EXPECT_GE(p_O.z(), -kEps);
    if (o.kind == SyntheticObject::Kind::kBox) {
      EXPECT_LE(std::abs(p_O.x()), half.x() + kEps);
      EXPECT_LE(std::abs(p_O.y()), half.y() + kEps);
      EXPECT_LE(p_O.z(), half.z() + kEps);
      const float to_face = std::min(
          {half.x() - std::abs(p_O.x()), half.y() - std::abs(p_O.y()), half.z() - p_O.z()});
      EXPECT_LE(to_face, kEps);
    } else {
      EXPECT_NEAR(p_O.cwiseQuotient(half).norm(), 1.0f, 1e-4f);
    }
  }
  for (std::size_t k = 1; k < counts.size(); ++k) EXPECT_GT(counts[k], 50) << "object " << k - 1;
}

TEST(SyntheticSceneTest, NoiseAndFlyingPixels) {
  SyntheticSceneParams p = Clean(320, 240);
  const SyntheticScene clean = MakeSyntheticScene(p);

  p.noise_sigma_m = 0.002;
  const SyntheticScene noisy = MakeSyntheticScene(p);
  EXPECT_EQ(noisy.labels, clean.labels);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < clean.depth.depth_m.size(); ++i) {
    const double e = noisy.depth.depth_m[i] - clean.depth.depth_m[i];
    sum_sq += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(clean.depth.depth_m.size())), 0.002, 1e-4);

  p.noise_sigma_m = 0.0;
  p.flying_fraction = 0.01;
  const SyntheticScene flying = MakeSyntheticScene(p);
  int moved = 0;
  for (std::size_t i = 0; i < clean.depth.depth_m.size(); ++i) {
    moved += flying.depth.depth_m[i] != clean.depth.depth_m[i] ? 1 : 0;
  }
  EXPECT_EQ(moved, static_cast<int>(std::llround(0.01 * 320 * 240)));
}

TEST(SyntheticSceneTest, SameSeedSameScene) {
  SyntheticSceneParams p;
  p.width = 214;
  p.height = 160;
  const SyntheticScene a = MakeSyntheticScene(p);
  const SyntheticScene b = MakeSyntheticScene(p);
  EXPECT_EQ(a.depth.depth_m, b.depth.depth_m);
  EXPECT_EQ(a.labels, b.labels);
  p.seed = 2;
  EXPECT_NE(MakeSyntheticScene(p).depth.depth_m, a.depth.depth_m);
}

TEST(SyntheticSceneTest, HandPlacedObjects) {
  SyntheticSceneParams p = Clean(320, 240);
  const SyntheticScene base = MakeSyntheticScene(p);
  SyntheticObject box;
  box.center_P = (base.X_CP.inverse() * Eigen::Vector3f(0.0f, 0.0f, 0.8f)).head<2>();
  box.size = {0.06f, 0.04f, 0.05f};
  p.objects = {box};
  const SyntheticScene s = MakeSyntheticScene(p);
  ASSERT_EQ(s.objects.size(), 1u);
  // The top face is 5 cm above the plane point on the optical axis, seen near the image centre.
  const std::size_t centre = 120 * 320 + 160;
  EXPECT_EQ(s.labels[centre], 1);
  EXPECT_NEAR(s.plane_C.SignedDistance(s.cloud_C.points[centre]), 0.05f, 1e-5f);
}

TEST(SyntheticSceneTest, BadParamsThrow) {
  SyntheticSceneParams p;
  p.max_size_m = 0.01;
  EXPECT_THAT([&] { MakeSyntheticScene(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("max_size_m")));
  p = SyntheticSceneParams{};
  p.num_objects = 200;
  EXPECT_THAT([&] { MakeSyntheticScene(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("num_objects")));
}

}  // namespace
}  // namespace pushgrasp::testing
