#include "pushgrasp/core/grasp/box_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace pushgrasp {
namespace {

float Cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

Rectangle2 MakeRectangle(const Eigen::Vector2f& center, const Eigen::Vector2f& e, float along_e,
                         float along_n) {
  Rectangle2 r;
  r.center = center;
  const Eigen::Vector2f axis = along_e >= along_n ? e : Eigen::Vector2f(-e.y(), e.x());
  r.yaw = WrapAxisAngle(std::atan2(axis.y(), axis.x()));
  r.length = std::max(along_e, along_n);
  r.width = std::min(along_e, along_n);
  return r;
}

}  // namespace

float WrapAxisAngle(float yaw) {
  constexpr float kPi = std::numbers::pi_v<float>;
  yaw = std::fmod(yaw, kPi);
  if (yaw >= 0.5f * kPi) yaw -= kPi;
  if (yaw < -0.5f * kPi) yaw += kPi;
  return yaw;
}

void ConvexHull(std::span<Eigen::Vector2f> points, std::vector<Eigen::Vector2f>* hull) {
  hull->clear();
  std::size_t n = points.size();
  if (n == 0) return;
  // Akl-Toussaint: points strictly inside the octagon of the extremes along x, y, x+y and x-y
  // cannot be hull vertices; drop them before sorting.
  if (n > 64) {
    std::size_t e[8] = {};  // extremes of x, x+y, y, y-x, -x, -x-y, -y, x-y: counter-clockwise
    float best[8];
    const auto keys = [](const Eigen::Vector2f& p, float* k) {
      k[0] = p.x();
      k[1] = p.x() + p.y();
      k[2] = p.y();
      k[3] = p.y() - p.x();
      k[4] = -k[0];
      k[5] = -k[1];
      k[6] = -k[2];
      k[7] = -k[3];
    };
    keys(points[0], best);
    for (std::size_t i = 1; i < n; ++i) {
      float k[8];
      keys(points[i], k);
      for (int d = 0; d < 8; ++d) {
        if (k[d] > best[d]) best[d] = k[d], e[d] = i;
      }
    }
    Eigen::Vector2f oct[8];
    for (int d = 0; d < 8; ++d) oct[d] = points[e[d]];
    // Inside the octagon <=> inside its inscribed axis-aligned box, or all 8 edge tests pass.
    const float box_x0 = std::max({oct[3].x(), oct[4].x(), oct[5].x()});
    const float box_x1 = std::min({oct[7].x(), oct[0].x(), oct[1].x()});
    const float box_y0 = std::max({oct[5].y(), oct[6].y(), oct[7].y()});
    const float box_y1 = std::min({oct[1].y(), oct[2].y(), oct[3].y()});
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2f p = points[i];
      const bool in_box =
          (p.x() > box_x0) & (p.x() < box_x1) & (p.y() > box_y0) & (p.y() < box_y1);
      bool inside = true;  // branch-free, all 8 edges
      for (int d = 0; d < 8; ++d) inside &= Cross(oct[d], oct[(d + 1) % 8], p) > 0;
      points[kept] = p;
      kept += !(in_box | inside);
    }
    n = kept;
  }
  const auto pts = points.first(n);
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  hull->resize(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && Cross((*hull)[k - 2], (*hull)[k - 1], pts[i]) <= 0) --k;
    (*hull)[k++] = pts[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && Cross((*hull)[k - 2], (*hull)[k - 1], pts[i - 1]) <= 0) --k;
    (*hull)[k++] = pts[i - 1];
  }
  hull->resize(k > 1 ? k - 1 : k);
  if (hull->size() == 2 && (*hull)[0] == (*hull)[1]) hull->resize(1);
}

Rectangle2 MinAreaRectangle(std::span<const Eigen::Vector2f> hull) {
  const std::size_t m = hull.size();
  if (m == 0) return {};
  if (m == 1) return MakeRectangle(hull[0], Eigen::Vector2f::UnitX(), 0.0f, 0.0f);
  if (m == 2) {
    const Eigen::Vector2f d = hull[1] - hull[0];
    const float len = d.norm();
    const Eigen::Vector2f e = len > 0 ? Eigen::Vector2f(d / len) : Eigen::Vector2f::UnitX();
    return MakeRectangle(0.5f * (hull[0] + hull[1]), e, len, 0.0f);
  }
  auto edge = [&](std::size_t i) {
    return Eigen::Vector2f((hull[(i + 1) % m] - hull[i]).normalized());
  };
  auto dot = [&](std::size_t j, const Eigen::Vector2f& a) { return hull[j % m].dot(a); };
  // Rotating calipers: the extreme vertices along the edge (right, left) and along its inward
  // normal (top) only move forward as the edge index advances.
  std::size_t right = 0, top = 0, left = 0;
  {
    const Eigen::Vector2f e = edge(0);
    const Eigen::Vector2f nrm(-e.y(), e.x());
    for (std::size_t j = 1; j < m; ++j) {
      if (dot(j, e) > dot(right, e)) right = j;
      if (dot(j, nrm) > dot(top, nrm)) top = j;
      if (dot(j, e) < dot(left, e)) left = j;
    }
  }
  float best_area = std::numeric_limits<float>::infinity();
  Rectangle2 best;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector2f e = edge(i);
    const Eigen::Vector2f nrm(-e.y(), e.x());
    for (std::size_t s = 0; s < m && dot(right + 1, e) >= dot(right, e); ++s)
      right = (right + 1) % m;
    for (std::size_t s = 0; s < m && dot(top + 1, nrm) >= dot(top, nrm); ++s) top = (top + 1) % m;
    for (std::size_t s = 0; s < m && dot(left + 1, e) <= dot(left, e); ++s) left = (left + 1) % m;
    const float e_min = dot(left, e);
    const float e_max = dot(right, e);
    const float n_min = dot(i, nrm);
    const float n_max = dot(top, nrm);
    const float area = (e_max - e_min) * (n_max - n_min);
    if (area < best_area) {
      best_area = area;
      const Eigen::Vector2f center = 0.5f * (e_min + e_max) * e + 0.5f * (n_min + n_max) * nrm;
      best = MakeRectangle(center, e, e_max - e_min, n_max - n_min);
    }
  }
  return best;
}

}  // namespace pushgrasp
