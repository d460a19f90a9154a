#include "pushgrasp/core/grasp/box_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace pushgrasp {
namespace {

// Brute force: the best of 3600 directions.
float BruteForceMinArea(const std::vector<Eigen::Vector2f>& pts) {
  float best = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 3600; ++k) {
    const float t = static_cast<float>(k) * std::numbers::pi_v<float> / 3600.0f;
    const Eigen::Vector2f a(std::cos(t), std::sin(t)), b(-a.y(), a.x());
    float a0 = 1e9f, a1 = -1e9f, b0 = 1e9f, b1 = -1e9f;
    for (const auto& p : pts) {
      a0 = std::min(a0, p.dot(a));
      a1 = std::max(a1, p.dot(a));
      b0 = std::min(b0, p.dot(b));
      b1 = std::max(b1, p.dot(b));
    }
    best = std::min(best, (a1 - a0) * (b1 - b0));
  }
  return best;
}

TEST(ConvexHullTest, SquareWithInteriorAndCollinearPoints) {
  std::vector<Eigen::Vector2f> pts = {{0, 0},    {1, 0},    {1, 1},       {0, 1}, {0.5f, 0.5f},
                                      {0.5f, 0}, {1, 0.5f}, {0.2f, 0.7f}, {0, 0}};
  std::vector<Eigen::Vector2f> hull;
  ConvexHull(pts, &hull);
  ASSERT_EQ(hull.size(), 4u);
  float area = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& p = hull[i];
    const auto& q = hull[(i + 1) % hull.size()];
    area += p.x() * q.y() - q.x() * p.y();
  }
  EXPECT_NEAR(0.5f * area, 1.0f, 1e-6f);  // positive: counter-clockwise
}

TEST(ConvexHullTest, ColumnExtremesKeepTheHullWithinOneColumn) {
  // 20000 points in a disc of radius 0.05 m: the hull of the kept column extremes is within one
  // column width (0.1 m / 64) of the exact hull, and keeps far fewer points.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::vector<Eigen::Vector2f> pts;
  while (pts.size() < 20000) {
    const Eigen::Vector2f p(u(rng), u(rng));
    if (p.norm() <= 0.05f) pts.push_back(p);
  }
  std::vector<Eigen::Vector2f> all = pts, exact, approx;
  ConvexHull(all, &exact);
  const std::size_t m = KeepColumnExtremes(pts, 64);
  EXPECT_LE(m, 128u);
  ConvexHull(std::span<Eigen::Vector2f>(pts).first(m), &approx);
  // Every exact vertex lies within a column width of the approximate hull (inside or near it).
  const float column = 0.1f / 64.0f;
  for (const Eigen::Vector2f& v : exact) {
    float worst_out = -1e9f;  // the largest signed distance outside any edge; <= 0 inside
    float best = -1e9f;
    for (std::size_t i = 0; i < approx.size(); ++i) {
      const Eigen::Vector2f a = approx[i], b = approx[(i + 1) % approx.size()];
      const Eigen::Vector2f e = (b - a).normalized();
      const float out = (v - a).x() * e.y() - (v - a).y() * e.x();  // > 0 right of a->b: outside
      worst_out = std::max(worst_out, out);
      best = worst_out;
    }
    EXPECT_LE(best, column) << v.transpose();
  }
  // Small sets are left as they are.
  std::vector<Eigen::Vector2f> few(pts.begin(), pts.begin() + 100);
  EXPECT_EQ(KeepColumnExtremes(few, 64), 100u);
}

TEST(ConvexHullTest, DegenerateInputs) {
  std::vector<Eigen::Vector2f> hull;
  std::vector<Eigen::Vector2f> none;
  ConvexHull(none, &hull);
  EXPECT_TRUE(hull.empty());
  std::vector<Eigen::Vector2f> same = {{1, 2}, {1, 2}, {1, 2}};
  ConvexHull(same, &hull);
  EXPECT_EQ(hull.size(), 1u);
  std::vector<Eigen::Vector2f> line = {{0, 0}, {1, 1}, {2, 2}, {0.5f, 0.5f}};
  ConvexHull(line, &hull);
  EXPECT_EQ(hull.size(), 2u);
  const Rectangle2 r = MinAreaRectangle(hull);
  EXPECT_NEAR(r.length, std::sqrt(8.0f), 1e-5f);
  EXPECT_NEAR(r.width, 0.0f, 1e-6f);
  EXPECT_NEAR(r.yaw, std::numbers::pi_v<float> / 4, 1e-5f);
}

TEST(ConvexHullTest, LargeSetsAreEnclosedByAConvexHullOfInputPoints) {
  std::mt19937_64 rng(3);
  std::normal_distribution<float> N(0.0f, 1.0f);
  for (int n : {65, 500, 20000}) {
    std::vector<Eigen::Vector2f> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(0.05f * N(rng), 0.02f * N(rng) + 0.01f * N(rng));
    const std::vector<Eigen::Vector2f> copy = pts;
    std::vector<Eigen::Vector2f> hull;
    ConvexHull(pts, &hull);
    ASSERT_GE(hull.size(), 3u);
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2f& a = hull[i];
      const Eigen::Vector2f& b = hull[(i + 1) % hull.size()];
      const Eigen::Vector2f& c = hull[(i + 2) % hull.size()];
      EXPECT_GT((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x(), 0.0f);  // strictly convex
      EXPECT_NE(std::find(copy.begin(), copy.end(), a), copy.end());
    }
    for (const auto& p : copy) {
      for (std::size_t i = 0; i < hull.size(); ++i) {
        const Eigen::Vector2f& a = hull[i];
        const Eigen::Vector2f& b = hull[(i + 1) % hull.size()];
        ASSERT_GE((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x(), -1e-9f);
      }
    }
  }
}

TEST(MinAreaRectangleTest, RecoversRotatedRectangles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    const float l = 0.03f + 0.1f * U(rng), w = 0.02f + (l - 0.02f) * U(rng);
    const float yaw = (U(rng) - 0.5f) * std::numbers::pi_v<float> * 0.999f;
    const Eigen::Vector2f c(U(rng), U(rng));
    const Eigen::Rotation2Df R(yaw);
    std::vector<Eigen::Vector2f> pts;
    for (int i = 0; i < 200; ++i) {
      pts.push_back(c + R * Eigen::Vector2f((U(rng) - 0.5f) * l, (U(rng) - 0.5f) * w));
    }
    for (float sx : {-0.5f, 0.5f}) {
      for (float sy : {-0.5f, 0.5f}) pts.push_back(c + R * Eigen::Vector2f(sx * l, sy * w));
    }
    std::vector<Eigen::Vector2f> hull;
    ConvexHull(pts, &hull);
    const Rectangle2 r = MinAreaRectangle(hull);
    EXPECT_NEAR(r.length, l, 1e-5f);
    EXPECT_NEAR(r.width, w, 1e-5f);
    EXPECT_NEAR((r.center - c).norm(), 0.0f, 1e-5f);
    if (l - w > 0.005f) {
      EXPECT_NEAR(std::abs(std::sin(r.yaw - yaw)), 0.0f, 1e-4f);
    }
    EXPECT_GE(r.yaw, -std::numbers::pi_v<float> / 2);
    EXPECT_LT(r.yaw, std::numbers::pi_v<float> / 2);
  }
}

TEST(MinAreaRectangleTest, MatchesBruteForceOnRandomPolygons) {
  std::mt19937_64 rng(11);
  std::normal_distribution<float> N(0.0f, 1.0f);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Eigen::Vector2f> pts;
    const int n = 3 + trial * 3;
    for (int i = 0; i < n; ++i) pts.emplace_back(N(rng), 0.4f * N(rng) + 0.3f * N(rng));
    const std::vector<Eigen::Vector2f> copy = pts;
    std::vector<Eigen::Vector2f> hull;
    ConvexHull(pts, &hull);
    const Rectangle2 r = MinAreaRectangle(hull);
    const float brute = BruteForceMinArea(copy);
    EXPECT_LE(r.length * r.width, brute * (1 + 1e-4f) + 1e-6f);
    EXPECT_GE(r.length * r.width, brute * (1 - 3e-3f));
    const Eigen::Vector2f a(std::cos(r.yaw), std::sin(r.yaw)), b(-a.y(), a.x());
    for (const auto& p : copy) {  // every point inside the rectangle
      EXPECT_LE(std::abs((p - r.center).dot(a)), 0.5f * r.length + 1e-4f);
      EXPECT_LE(std::abs((p - r.center).dot(b)), 0.5f * r.width + 1e-4f);
    }
  }
}

TEST(WrapAxisAngleTest, WrapsModuloPi) {
  const float pi = std::numbers::pi_v<float>;
  EXPECT_NEAR(WrapAxisAngle(pi), 0.0f, 1e-6f);
  EXPECT_NEAR(WrapAxisAngle(0.75f * pi), -0.25f * pi, 1e-6f);
  EXPECT_NEAR(WrapAxisAngle(-0.75f * pi), 0.25f * pi, 1e-6f);
  EXPECT_NEAR(WrapAxisAngle(5.0f * pi + 0.1f), 0.1f, 1e-5f);
}

}  // namespace
}  // namespace pushgrasp
