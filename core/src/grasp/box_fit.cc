#include "pushgrasp/core/grasp/box_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "../perception/simd.h"

namespace pushgrasp {
namespace {

float Cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

using detail::I8;
using detail::Splat;
using detail::V8;

// Points p[0..7] as x and y lanes.
inline void Deinterleave2(const Eigen::Vector2f* p, V8* x, V8* y) {
  const V8 a = detail::Load(p->data()), b = detail::Load(p->data() + 8);
#if defined(__clang__)
  *x = __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14);
  *y = __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15);
#else
  *x = __builtin_shuffle(a, b, I8{0, 2, 4, 6, 8, 10, 12, 14});
  *y = __builtin_shuffle(a, b, I8{1, 3, 5, 7, 9, 11, 13, 15});
#endif
}

// The first point of the maximum of each key x, x+y, y, y-x and of the minimum of each (the
// maximum of its negation): e[0..7] counter-clockwise. n >= 1.
PUSHGRASP_CLONES
void Extremes(const Eigen::Vector2f* p, std::size_t n, std::size_t e[8]) {
  float best[8];
  const auto keys = [](float x, float y, float* k) {
    k[0] = x, k[1] = x + y, k[2] = y, k[3] = y - x;
  };
  keys(p[0].x(), p[0].y(), best);
  for (int d = 0; d < 4; ++d) best[d + 4] = best[d];
  std::fill(e, e + 8, 0);
  std::size_t i = 0;
  if (n >= 16 && detail::HasAvx2()) {
    V8 hi[4], lo[4];
    I8 hi_i[4], lo_i[4];
    for (int d = 0; d < 4; ++d) hi[d] = lo[d] = Splat(best[d]), hi_i[d] = lo_i[d] = I8{};
    const I8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
    for (; i + detail::kLanes <= n; i += detail::kLanes) {
      V8 x, y;
      Deinterleave2(p + i, &x, &y);
      const V8 k[4] = {x, x + y, y, y - x};
      const I8 idx = lane + static_cast<std::int32_t>(i);
      for (int d = 0; d < 4; ++d) {
        const I8 gt = k[d] > hi[d], lt = k[d] < lo[d];
        hi[d] = gt ? k[d] : hi[d];
        hi_i[d] = gt ? idx : hi_i[d];
        lo[d] = lt ? k[d] : lo[d];
        lo_i[d] = lt ? idx : lo_i[d];
      }
    }
    // Lanes to one: the extreme value, its first index on ties.
    for (int d = 0; d < 4; ++d) {
      for (int j = 0; j < detail::kLanes; ++j) {
        const auto hj = static_cast<std::size_t>(hi_i[d][j]);
        const auto lj = static_cast<std::size_t>(lo_i[d][j]);
        if (hi[d][j] > best[d] || (hi[d][j] == best[d] && hj < e[d])) best[d] = hi[d][j], e[d] = hj;
        if (lo[d][j] < best[d + 4] || (lo[d][j] == best[d + 4] && lj < e[d + 4])) {
          best[d + 4] = lo[d][j], e[d + 4] = lj;
        }
      }
    }
  }
  for (; i < n; ++i) {
    float k[4];
    keys(p[i].x(), p[i].y(), k);
    for (int d = 0; d < 4; ++d) {
      if (k[d] > best[d]) best[d] = k[d], e[d] = i;
      if (k[d] < best[d + 4]) best[d + 4] = k[d], e[d + 4] = i;
    }
  }
}

// Moves the points that are not strictly inside the octagon (counter-clockwise vertices) to the
// front, in order; returns how many. Inside the box [x0, x1] x [y0, y1] is inside the octagon.
PUSHGRASP_CLONES
std::size_t DropInsideOctagon(Eigen::Vector2f* p, std::size_t n, const Eigen::Vector2f oct[8],
                              float x0, float x1, float y0, float y1) {
  std::size_t kept = 0, i = 0;
  for (; detail::HasAvx2() && i + detail::kLanes <= n; i += detail::kLanes) {
    V8 x, y;
    Deinterleave2(p + i, &x, &y);
    const I8 in_box = (x > Splat(x0)) & (x < Splat(x1)) & (y > Splat(y0)) & (y < Splat(y1));
    I8 inside = ~I8{};
    for (int d = 0; d < 8; ++d) {
      const Eigen::Vector2f& o = oct[d];
      const Eigen::Vector2f& q = oct[(d + 1) % 8];
      const V8 cross =
          Splat(q.x() - o.x()) * (y - Splat(o.y())) - Splat(q.y() - o.y()) * (x - Splat(o.x()));
      inside &= cross > Splat(0.0f);
    }
    const I8 keep = ~(in_box | inside);
    for (int j = 0; j < detail::kLanes; ++j) {
      if (keep[j]) p[kept++] = Eigen::Vector2f(x[j], y[j]);
    }
  }
  for (; i < n; ++i) {
    const Eigen::Vector2f q = p[i];
    if (q.x() > x0 && q.x() < x1 && q.y() > y0 && q.y() < y1) continue;
    bool inside = true;
    for (int d = 0; d < 8 && inside; ++d) inside = Cross(oct[d], oct[(d + 1) % 8], q) > 0;
    if (!inside) p[kept++] = q;
  }
  return kept;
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
    std::size_t e[8];  // extremes of x, x+y, y, y-x, -x, -x-y, -y, x-y: counter-clockwise
    Extremes(points.data(), n, e);
    Eigen::Vector2f oct[8];
    for (int d = 0; d < 8; ++d) oct[d] = points[e[d]];
    // Inside the octagon <=> inside its inscribed axis-aligned box, or all 8 edge tests pass.
    const float box_x0 = std::max({oct[3].x(), oct[4].x(), oct[5].x()});
    const float box_x1 = std::min({oct[7].x(), oct[0].x(), oct[1].x()});
    const float box_y0 = std::max({oct[5].y(), oct[6].y(), oct[7].y()});
    const float box_y1 = std::min({oct[1].y(), oct[2].y(), oct[3].y()});
    const std::size_t kept =
        DropInsideOctagon(points.data(), n, oct, box_x0, box_x1, box_y0, box_y1);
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

std::size_t KeepColumnExtremes(std::span<Eigen::Vector2f> points, int columns) {
  constexpr int kMaxColumns = 1024;
  columns = std::clamp(columns, 1, kMaxColumns);
  const std::size_t n = points.size();
  if (n <= 2 * static_cast<std::size_t>(columns)) return n;
  float x0 = points[0].x(), x1 = x0;
  for (const Eigen::Vector2f& p : points) x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
  if (!(x1 > x0)) return n;
  const float scale = static_cast<float>(columns) / (x1 - x0);
  std::array<std::int32_t, kMaxColumns> lo, hi;
  std::fill(lo.begin(), lo.begin() + columns, -1);
  std::fill(hi.begin(), hi.begin() + columns, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = std::min(columns - 1, static_cast<int>((points[i].x() - x0) * scale));
    const auto k = static_cast<std::int32_t>(i);
    if (lo[c] < 0 || points[i].y() < points[lo[c]].y()) lo[c] = k;
    if (hi[c] < 0 || points[i].y() > points[hi[c]].y()) hi[c] = k;
  }
  std::array<Eigen::Vector2f, 2 * kMaxColumns> kept;
  std::size_t m = 0;
  for (int c = 0; c < columns; ++c) {
    if (lo[c] < 0) continue;
    kept[m++] = points[lo[c]];
    if (hi[c] != lo[c]) kept[m++] = points[hi[c]];
  }
  std::copy(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(m), points.begin());
  return m;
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
