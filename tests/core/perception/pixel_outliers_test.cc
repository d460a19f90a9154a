#include "perception/pixel_outliers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace pushgrasp::detail {
namespace {

// A fronto-parallel plane at depth z with a square step `step` metres nearer in the middle.
PointCloud Plane(int w, int h, float z, float step = 0.0f) {
  PointCloud cloud{w, h, {}};
  const float f = 500.0f;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const bool inner = u >= w / 4 && u < 3 * w / 4 && v >= h / 4 && v < 3 * h / 4;
      const float d = z - (inner ? step : 0.0f);
      cloud.points.emplace_back((u - w / 2) * d / f, (v - h / 2) * d / f, d);
    }
  }
  return cloud;
}

std::vector<std::uint8_t> Valid(const PointCloud& c) {
  std::vector<std::uint8_t> k;
  for (const auto& p : c.points) k.push_back(std::isfinite(p.z()));
  return k;
}

TEST(PixelOutliersTest, RemovesFlyingPixelsAndKeepsStepEdges) {
  PointCloud cloud = Plane(64, 48, 1.0f, 0.05f);
  const std::size_t flying[] = {5 * 64 + 5, 40 * 64 + 60, 24 * 64 + 32};
  for (std::size_t i : flying) cloud.points[i] *= 0.9f;  // 10 cm toward the camera
  auto kept = Valid(cloud);
  PixelOutlierWorkspace ws;
  const int removed = RemovePixelOutliers(cloud, 4, 1.0, true, &ws, &kept);
  for (std::size_t i : flying) EXPECT_EQ(kept[i], 0) << i;
  // The rim of the 5 cm step stays but for its 4 convex corners, which (like the 4 image corners)
  // have only 3 neighbours on their own surface, fewer than k = 4.
  EXPECT_EQ(removed, 3 + 4 + 4);
  for (int u = 64 / 4 + 1; u < 3 * 64 / 4 - 1; ++u) {
    EXPECT_EQ(kept[48 / 4 * 64 + u], 1) << u;
    EXPECT_EQ(kept[(48 / 4 - 1) * 64 + u], 1) << u;  // just outside the step
  }
}

TEST(PixelOutliersTest, PixelsWithoutKValidNeighboursAreOutliers) {
  PointCloud cloud = Plane(16, 16, 1.0f);
  for (auto& p : cloud.points) p = Eigen::Vector3f::Constant(NAN);
  cloud.points[8 * 16 + 8] = {0, 0, 1};  // an isolated point...
  cloud.points[8 * 16 + 9] = {0.002f, 0, 1};
  cloud.points[9 * 16 + 8] = {0, 0.002f, 1};
  cloud.points[9 * 16 + 9] = {0.002f, 0.002f, 1};  // ...in a block of four: 3 neighbours each
  auto kept = Valid(cloud);
  PixelOutlierWorkspace ws;
  EXPECT_EQ(RemovePixelOutliers(cloud, 3, 1.0, true, &ws, &kept), 0);
  kept = Valid(cloud);
  EXPECT_EQ(RemovePixelOutliers(cloud, 4, 1.0, true, &ws, &kept), 4);
}

TEST(PixelOutliersTest, DepthNormalisationTreatsNearAndFarAlike) {
  // Two fronto-parallel planes with 0.5 % depth noise, at 0.5 m (the left 3/4) and 2 m: the far
  // one's pixels are 4 times as far apart.
  PointCloud cloud{80, 60, {}};
  std::uint64_t state = 1;
  for (int v = 0; v < 60; ++v) {
    for (int u = 0; u < 80; ++u) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const float noise = static_cast<float>(state >> 40) / static_cast<float>(1 << 24) - 0.5f;
      const float z = (u < 60 ? 0.5f : 2.0f) * (1.0f + 0.01f * noise);
      const bool hole = (u == 59 || u == 60) && (v == 0 || v == 59);
      cloud.points.emplace_back(
          hole ? Eigen::Vector3f::Constant(NAN)
               : Eigen::Vector3f((u - 40) * z / 300.0f, (v - 30) * z / 300.0f, z));
    }
  }
  // (The holes where the depth edge meets the border leave every pixel next to it 4 neighbours on
  // its own surface, so no gross outlier inflates sigma.)
  auto removed_far = [&](bool normalized, int* removed_near) {
    PixelOutlierWorkspace ws;
    auto kept = Valid(cloud);
    RemovePixelOutliers(cloud, 4, 1.0, normalized, &ws, &kept);
    int far = 0;
    *removed_near = 0;
    for (int v = 1; v < 59; ++v) {
      for (int u = 1; u < 79; ++u) {
        const bool gone = !kept[v * 80 + u] && std::isfinite(cloud.points[v * 80 + u].z());
        (u < 60 ? *removed_near : far) += gone;
      }
    }
    return far;
  };
  int near = 0;
  const int far = removed_far(true, &near);
  EXPECT_LT(far / (19.0 * 58), 2.0 * near / (59.0 * 58) + 0.05) << far << " " << near;
  EXPECT_GT(removed_far(false, &near), 0.95 * 19 * 58);  // unnormalised: the far plane goes
}

// The statistic as first written: the 8 squared distances sorted, the square roots of the k
// smallest summed in ascending order, divided by k (and the depth). The optimised kernel computes
// each pair's distance once and selects after the square root; the floats must be the same.
// With radius 2, the same over the 24 neighbours of the 5x5 window.
float ReferenceMean(const PointCloud& c, const std::vector<std::uint8_t>& keep, int u, int v, int k,
                    bool normalized, int radius = 1) {
  const Eigen::Vector3f& p = c.points[v * c.width + u];
  std::vector<float> d;
  for (int dv = -radius; dv <= radius; ++dv) {
    for (int du = -radius; du <= radius; ++du) {
      if (du == 0 && dv == 0) continue;
      const int uu = u + du, vv = v + dv;
      const bool in =
          uu >= 0 && uu < c.width && vv >= 0 && vv < c.height && keep[vv * c.width + uu];
      const Eigen::Vector3f q = in ? c.points[vv * c.width + uu] : Eigen::Vector3f::Constant(1e9f);
      const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
      d.push_back(dx * dx + dy * dy + dz * dz);
    }
  }
  std::sort(d.begin(), d.end());
  float s = 0.0f;
  for (int j = 0; j < k; ++j) s += std::sqrt(d[j]);
  return s * (1.0f / (static_cast<float>(k) * (normalized ? p.z() : 1.0f)));
}

TEST(PixelOutliersTest, MeansMatchTheScalarReference) {
  for (const int w : {37, 64}) {
    PointCloud cloud = Plane(w, 29, 1.0f, 0.05f);
    std::uint64_t state = 7;
    for (auto& p : cloud.points) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      p *= 1.0f + 0.01f * (static_cast<float>(state >> 40) / static_cast<float>(1 << 24) - 0.5f);
      if ((state >> 33) % 23 == 0) p = Eigen::Vector3f::Constant(NAN);
    }
    const auto keep = Valid(cloud);
    for (const int k : {1, 3, 4, 8}) {
      for (const bool normalized : {true, false}) {
        PixelOutlierWorkspace ws;
        const OutlierStatistics stats =
            ComputePixelOutlierMeans(cloud, k, 1.0, normalized, nullptr, &ws);
        int valid = 0;
        double sum = 0, sq = 0;
        int used = 0;
        for (int v = 0; v < cloud.height; ++v) {
          for (int u = 0; u < w; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * w + u;
            valid += keep[i];
            if (!keep[i]) {
              EXPECT_EQ(ws.mean[i], INFINITY);
              continue;
            }
            const float m = ReferenceMean(cloud, keep, u, v, k, normalized);
            if (m < 1e6f) {
              EXPECT_EQ(ws.mean[i], m) << u << " " << v << " k " << k;
              sum += m, sq += double{m} * m, ++used;
            } else {
              EXPECT_EQ(ws.mean[i], INFINITY) << u << " " << v << " k " << k;
            }
          }
        }
        EXPECT_EQ(stats.num_valid, valid);
        const double mu = sum / used;
        const double sigma = std::sqrt((sq - sum * sum / used) / (used - 1));
        EXPECT_NEAR(stats.threshold, mu + sigma, 1e-5 * (mu + sigma));
      }
    }
  }
}

TEST(PixelOutliersTest, WideWindowMeansMatchTheScalarReference) {
  for (const int w : {5, 37, 64}) {
    PointCloud cloud = Plane(w, 29, 1.0f, 0.05f);
    std::uint64_t state = 11;
    for (auto& p : cloud.points) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      p *= 1.0f + 0.01f * (static_cast<float>(state >> 40) / static_cast<float>(1 << 24) - 0.5f);
      if ((state >> 33) % 23 == 0) p = Eigen::Vector3f::Constant(NAN);
    }
    const auto keep = Valid(cloud);
    for (const int k : {1, 5, 8, 20, 24}) {
      PixelOutlierWorkspace ws;
      const OutlierStatistics stats = ComputeWidePixelOutlierMeans(cloud, k, 1.0, nullptr, &ws);
      int valid = 0;
      double sum = 0, sq = 0;
      int used = 0;
      for (int v = 0; v < cloud.height; ++v) {
        for (int u = 0; u < w; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * w + u;
          valid += keep[i];
          if (!keep[i]) {
            EXPECT_EQ(ws.mean[i], INFINITY);
            continue;
          }
          const float m = ReferenceMean(cloud, keep, u, v, k, false, 2);
          if (m < 1e6f) {
            EXPECT_EQ(ws.mean[i], m) << u << " " << v << " k " << k;
            sum += m, sq += double{m} * m, ++used;
          } else {
            EXPECT_EQ(ws.mean[i], INFINITY) << u << " " << v << " k " << k;
          }
        }
      }
      EXPECT_EQ(stats.num_valid, valid);
      if (used > 1) {
        const double mu = sum / used;
        const double sigma = std::sqrt((sq - sum * sum / used) / (used - 1));
        EXPECT_NEAR(stats.threshold, mu + sigma, 1e-5 * (mu + sigma));
      }
    }
  }
}

TEST(PixelOutliersTest, WideWindowConsidersOnlyKeptPixels) {
  PointCloud cloud = Plane(20, 12, 1.0f);
  std::vector<std::uint8_t> keep(cloud.size(), 1);
  keep[5 * 20 + 7] = 0;
  PixelOutlierWorkspace ws;
  const OutlierStatistics stats = ComputeWidePixelOutlierMeans(cloud, 8, 1.0, keep.data(), &ws);
  EXPECT_EQ(stats.num_valid, 20 * 12 - 1);
  EXPECT_EQ(ws.mean[5 * 20 + 7], INFINITY);
  EXPECT_EQ(ws.mean[5 * 20 + 8], ReferenceMean(cloud, keep, 8, 5, 8, false, 2));
}

TEST(PixelOutliersTest, OnlyKeptPixelsAreConsidered) {
  PointCloud cloud = Plane(32, 32, 1.0f);
  std::vector<std::uint8_t> kept(cloud.size(), 0);
  PixelOutlierWorkspace ws;
  EXPECT_EQ(RemovePixelOutliers(cloud, 4, 1.0, true, &ws, &kept), 0);
  for (auto k : kept) EXPECT_EQ(k, 0);
}

}  // namespace
}  // namespace pushgrasp::detail
