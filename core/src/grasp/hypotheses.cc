#include "pushgrasp/core/grasp/hypotheses.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "../check.h"

namespace pushgrasp {

using detail::Check;
using detail::Finite;

void HandParams::Validate() const {
  Check(Finite(max_opening_m) && max_opening_m > 0, "max_opening_m", "must be finite and > 0",
        max_opening_m);
  Check(Finite(min_width_m) && min_width_m >= 0 && min_width_m < max_opening_m, "min_width_m",
        "must be in [0, max_opening_m)", min_width_m);
  Check(Finite(min_height_m) && min_height_m >= 0, "min_height_m", "must be finite and >= 0",
        min_height_m);
  Check(Finite(max_height_m) && max_height_m > min_height_m, "max_height_m",
        "must be finite and > min_height_m", max_height_m);
  Check(Finite(max_length_m) && max_length_m >= max_opening_m, "max_length_m",
        "must be finite and >= max_opening_m", max_length_m);
}

void GraspParams::Validate() const {
  Check(Finite(trim_fraction) && trim_fraction >= 0 && trim_fraction < 0.5, "trim_fraction",
        "must be in [0, 0.5)", trim_fraction);
  Check(min_points >= 3, "min_points", "must be >= 3", min_points);
  detail::WithPrefix("hand.", [&] { hand.Validate(); });
}

std::string_view ToString(BoxVerdict verdict) {
  switch (verdict) {
    case BoxVerdict::kGraspable:
      return "graspable";
    case BoxVerdict::kTooFewPoints:
      return "too_few_points";
    case BoxVerdict::kTooWide:
      return "too_wide";
    case BoxVerdict::kTooTall:
      return "too_tall";
    case BoxVerdict::kTooSmall:
      return "too_small";
  }
  return "unknown";
}

namespace {

// Hull candidates: the extremes of 512 columns, so the hull costs one pass over a large segment
// and is within 1/512 of its x extent of the exact one (0.2 mm across a 10 cm stone).
constexpr int kHullColumns = 512;

OrientedBox FitBox(std::vector<Eigen::Vector2f>& projected, float height,
                   std::vector<Eigen::Vector2f>* hull) {
  const std::size_t m = KeepColumnExtremes(projected, kHullColumns);
  ConvexHull(std::span<Eigen::Vector2f>(projected).first(m), hull);
  OrientedBox box;
  box.footprint = MinAreaRectangle(*hull);
  box.height = std::max(height, 0.0f);
  return box;
}

// The range [lo, hi] that drops about `cut` of `values` at each end (at the top only when
// `top_only`), from a histogram: a value is dropped only when its whole bin lies beyond the cut, so
// the range is at most one bin (1/1024 of the extent) wider than the exact order statistic.
std::pair<float, float> TrimRange(const std::vector<float>& values, std::size_t cut, bool top_only,
                                  std::vector<int>* bins) {
  constexpr int kBins = 1024;
  const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
  const float lo = *mn, hi = *mx;
  if (!(hi > lo)) return {lo, hi};
  const float scale = static_cast<float>(kBins) / (hi - lo);
  bins->assign(kBins, 0);
  for (const float x : values) ++(*bins)[std::min(kBins - 1, static_cast<int>((x - lo) * scale))];
  auto edge = [&](int b) { return lo + static_cast<float>(b) / scale; };
  float out_lo = lo;
  if (!top_only) {
    std::size_t below = 0;
    int b = 0;
    while (below + static_cast<std::size_t>((*bins)[b]) <= cut) below += (*bins)[b++];
    out_lo = edge(b);
  }
  std::size_t above = 0;
  int b = kBins - 1;
  while (above + static_cast<std::size_t>((*bins)[b]) <= cut) above += (*bins)[b--];
  return {out_lo, b == kBins - 1 ? hi : edge(b + 1)};
}

BoxVerdict Judge(const OrientedBox& box, const HandParams& hand) {
  const Eigen::Vector3f s = box.size();
  if (s.y() < hand.min_width_m || s.z() < hand.min_height_m) return BoxVerdict::kTooSmall;
  if (s.z() > hand.max_height_m) return BoxVerdict::kTooTall;
  if (s.y() > hand.max_opening_m || s.x() > hand.max_length_m) return BoxVerdict::kTooWide;
  return BoxVerdict::kGraspable;
}

GraspHypothesis MakeHypothesis(int segment_id, const OrientedBox& box, float closing_yaw,
                               float opening, const Eigen::Isometry3f& X_FP) {
  const Eigen::Vector3f x(std::cos(closing_yaw), std::sin(closing_yaw), 0.0f);
  const Eigen::Vector3f z = -Eigen::Vector3f::UnitZ();
  Eigen::Isometry3f X_PG = Eigen::Isometry3f::Identity();
  X_PG.linear().col(0) = x;
  X_PG.linear().col(1) = z.cross(x);
  X_PG.linear().col(2) = z;
  X_PG.translation() = box.center_P();
  GraspHypothesis g;
  g.segment_id = segment_id;
  g.box = box;
  g.X_FG = X_FP * X_PG;
  g.opening_m = opening;
  const float to_width =
      WrapAxisAngle(closing_yaw - box.footprint.yaw - 0.5f * std::numbers::pi_v<float>);
  g.closing_to_width_rad = std::abs(to_width);
  return g;
}

}  // namespace

SegmentBox FitSegmentBox(int segment_id, std::span<const Eigen::Vector3f> points_P,
                         const GraspParams& params, GraspWorkspace* ws) {
  SegmentBox out;
  out.segment_id = segment_id;
  const std::size_t n = points_P.size();
  if (n < static_cast<std::size_t>(params.min_points)) return out;
  ws->projected.resize(n);
  float max_h = 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    ws->projected[i] = points_P[i].head<2>();
    max_h = std::max(max_h, points_P[i].z());
  }
  out.raw = FitBox(ws->projected, max_h, &ws->hull);
  out.trimmed = out.raw;

  const std::size_t cut = static_cast<std::size_t>(params.trim_fraction * static_cast<double>(n));
  if (cut > 0) {
    const Rectangle2& r = out.raw.footprint;
    const Eigen::Vector2f a(std::cos(r.yaw), std::sin(r.yaw));
    const Eigen::Vector2f b(-a.y(), a.x());
    ws->u.resize(n);
    ws->v.resize(n);
    ws->h.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2f q = points_P[i].head<2>() - r.center;
      ws->u[i] = q.dot(a);
      ws->v[i] = q.dot(b);
      ws->h[i] = points_P[i].z();
    }
    const auto [u_lo, u_hi] = TrimRange(ws->u, cut, false, &ws->bins);
    const auto [v_lo, v_hi] = TrimRange(ws->v, cut, false, &ws->bins);
    const float h_hi = TrimRange(ws->h, cut, true, &ws->bins).second;
    ws->projected.clear();
    float kept_h = 0.0f;
    for (std::size_t i = 0; i < n; ++i) {
      const float u = ws->u[i], v = ws->v[i], h = ws->h[i];
      if (u < u_lo || u > u_hi || v < v_lo || v > v_hi || h > h_hi) continue;
      ws->projected.push_back(points_P[i].head<2>());
      kept_h = std::max(kept_h, h);
    }
    if (ws->projected.size() >= 3) out.trimmed = FitBox(ws->projected, kept_h, &ws->hull);
  }
  out.verdict = Judge(out.trimmed, params.hand);
  return out;
}

void GenerateHypotheses(const SegmentationResult& segmentation, const GraspParams& params,
                        GraspWorkspace* ws, GraspResult* result) {
  const auto t0 = std::chrono::steady_clock::now();
  result->boxes.clear();
  result->hypotheses.clear();
  for (const Segment& s : segmentation.segments) {
    const SegmentBox box = FitSegmentBox(s.id, segmentation.SegmentPoints(s), params, ws);
    result->boxes.push_back(box);
    if (box.verdict != BoxVerdict::kGraspable) continue;
    const Rectangle2& r = box.trimmed.footprint;
    constexpr float kHalfPi = 0.5f * std::numbers::pi_v<float>;
    if (params.canonical_yaw_when_free &&
        std::hypot(r.length, r.width) <= params.hand.max_opening_m) {
      // The footprint's extent along P's x and y axes.
      const float c = std::abs(std::cos(r.yaw)), sn = std::abs(std::sin(r.yaw));
      const float along_x = r.length * c + r.width * sn, along_y = r.length * sn + r.width * c;
      result->hypotheses.push_back(
          MakeHypothesis(s.id, box.trimmed, 0.0f, along_x, segmentation.X_CP));
      if (params.both_orientations) {
        result->hypotheses.push_back(
            MakeHypothesis(s.id, box.trimmed, WrapAxisAngle(kHalfPi), along_y, segmentation.X_CP));
      }
      continue;
    }
    result->hypotheses.push_back(MakeHypothesis(s.id, box.trimmed, WrapAxisAngle(r.yaw + kHalfPi),
                                                r.width, segmentation.X_CP));
    if (params.both_orientations && r.length <= params.hand.max_opening_m) {
      result->hypotheses.push_back(
          MakeHypothesis(s.id, box.trimmed, r.yaw, r.length, segmentation.X_CP));
    }
  }
  result->timing.total_ms = detail::MsSince(t0);
}

GraspHypothesis TransformHypothesis(const Eigen::Isometry3f& X_AF, const GraspHypothesis& g) {
  GraspHypothesis out = g;
  out.X_FG = X_AF * g.X_FG;
  return out;
}

}  // namespace pushgrasp
