#include "pushgrasp/core/push/push.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../check.h"

namespace pushgrasp {

using detail::Check;
using detail::Finite;

void PushPlannerParams::Validate() const {
  Check(Finite(push_length_m) && push_length_m > 0, "push_length_m", "must be finite and > 0",
        push_length_m);
  Check(Finite(approach_m) && approach_m > 0, "approach_m", "must be finite and > 0", approach_m);
  Check(Finite(tip_height_m) && tip_height_m >= 0, "tip_height_m", "must be finite and >= 0",
        tip_height_m);
  Check(Finite(border_depth_m) && border_depth_m > 0, "border_depth_m", "must be finite and > 0",
        border_depth_m);
  Check(Finite(centre_tolerance_m) && centre_tolerance_m >= 0, "centre_tolerance_m",
        "must be finite and >= 0", centre_tolerance_m);
  Check(Finite(max_turn_rad) && max_turn_rad >= 0 && max_turn_rad <= std::numbers::pi,
        "max_turn_rad", "must be in [0, pi]", max_turn_rad);
  Check(turn_steps >= 1, "turn_steps", "must be >= 1", turn_steps);
  Check(Finite(obstacle_clearance_m) && obstacle_clearance_m >= 0, "obstacle_clearance_m",
        "must be finite and >= 0", obstacle_clearance_m);
}

void ValidatePushArea(const std::optional<Eigen::AlignedBox2d>& area_W, const char* field) {
  Check(!area_W || (area_W->min().allFinite() && area_W->max().allFinite() &&
                    (area_W->max().array() > area_W->min().array()).all()),
        field, "needs finite corners with max > min", 0);
}

std::string_view ToString(PushKind kind) {
  switch (kind) {
    case PushKind::kMoveObject:
      return "move_object";
    case PushKind::kSplit:
      return "split";
    case PushKind::kBorder:
      return "border";
  }
  return "unknown";
}

namespace {

// The extent of the box footprint from point q along direction d: max over corners of (c - q).d.
double Support(const Rectangle2& r, const Eigen::Vector2d& q, const Eigen::Vector2d& d) {
  const Eigen::Vector2d a(std::cos(r.yaw), std::sin(r.yaw)), b(-a.y(), a.x());
  double best = -1e30;
  for (const double su : {-0.5, 0.5}) {
    for (const double sv : {-0.5, 0.5}) {
      const Eigen::Vector2d c = r.center.cast<double>() + su * r.length * a + sv * r.width * b;
      best = std::max(best, (c - q).dot(d));
    }
  }
  return best;
}

// The corners of r shifted by `shift` (in P), in the x, y of W.
void AddCornersW(const Rectangle2& r, const Eigen::Vector2d& shift, const Eigen::Isometry3d& X_WP,
                 std::vector<Eigen::Vector2d>* out) {
  const Eigen::Vector2d a(std::cos(r.yaw), std::sin(r.yaw)), b(-a.y(), a.x());
  for (const double su : {-0.5, 0.5}) {
    for (const double sv : {-0.5, 0.5}) {
      const Eigen::Vector2d c = r.center.cast<double>() + su * r.length * a + sv * r.width * b;
      out->push_back((X_WP * Eigen::Vector3d(c.x() + shift.x(), c.y() + shift.y(), 0)).head<2>());
    }
  }
}

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Convex hull, counter-clockwise (Andrew's monotone chain); at least one point in.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() < v.x() || (u.x() == v.x() && u.y() < v.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// The largest gap between the projections of two convex polygons over both polygons' edge
// normals (separating axes): > 0 apart by at least that much, <= 0 touching or overlapping.
double Separation(const std::vector<Eigen::Vector2d>& u, const std::vector<Eigen::Vector2d>& v) {
  double best = -1e30;
  for (const std::vector<Eigen::Vector2d>* poly : {&u, &v}) {
    const std::size_t n = poly->size();
    for (std::size_t i = 0; i < n && n >= 2; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % n] - (*poly)[i];
      if (e.norm() < 1e-12) continue;
      const Eigen::Vector2d axis = Eigen::Vector2d(-e.y(), e.x()).normalized();
      double u_lo = 1e30, u_hi = -1e30, v_lo = 1e30, v_hi = -1e30;
      for (const Eigen::Vector2d& q : u) {
        u_lo = std::min(u_lo, q.dot(axis));
        u_hi = std::max(u_hi, q.dot(axis));
      }
      for (const Eigen::Vector2d& q : v) {
        v_lo = std::min(v_lo, q.dot(axis));
        v_hi = std::max(v_hi, q.dot(axis));
      }
      best = std::max(best, std::max(v_lo - u_hi, u_lo - v_hi));
    }
  }
  return best;
}

}  // namespace

bool CorridorClear(const PushTarget& target, const PushPlan& plan, const PushTarget& obstacle,
                   double clearance_m) {
  const Eigen::Isometry3d P_W = target.X_WP.inverse();
  const Eigen::Vector2d start = (P_W * plan.start_W).head<2>();
  const Eigen::Vector2d end = (P_W * plan.end_W).head<2>();
  const Eigen::Vector2d through = (P_W * plan.through_W).head<2>();
  const Eigen::Vector2d d = (end - start).normalized();
  const Rectangle2& r = target.box.footprint;
  // The rod meets the footprint's back side and carries the stone to the stroke's end; the sweep
  // starts a little ahead of where the stone lies, so that a stone touching the obstacle may still
  // be pushed away from it.
  const double behind = std::max(0.0, Support(r, through, -d));
  const double travel = behind + (end - through).norm();
  const double near = std::min(travel, 2.0 * clearance_m);
  std::vector<Eigen::Vector2d> swept, now, block;
  AddCornersW(r, near * d, target.X_WP, &swept);
  AddCornersW(r, travel * d, target.X_WP, &swept);
  AddCornersW(r, Eigen::Vector2d::Zero(), target.X_WP, &now);
  AddCornersW(obstacle.box.footprint, Eigen::Vector2d::Zero(), obstacle.X_WP, &block);
  block = ConvexHull(std::move(block));
  if (Separation({plan.start_W.head<2>()}, block) <= clearance_m) return false;
  // A stone already closer than the clearance (touching, or its footprint overlapping) may move
  // along or away, never closer.
  const double margin = std::min(clearance_m, Separation(ConvexHull(std::move(now)), block) - 1e-6);
  return Separation(ConvexHull(std::move(swept)), block) > margin;
}

PushPlan PlanPush(const PushTarget& target, PushKind kind, const Eigen::Vector3d& centre_W,
                  const PushPlannerParams& params, Rng* rng,
                  const std::optional<Eigen::AlignedBox2d>& area_W,
                  std::span<const PushTarget> obstacles) {
  params.Validate();
  ValidatePushArea(area_W, "area_W");
  const Rectangle2& r = target.box.footprint;
  const Eigen::Vector2d box_centre = r.center.cast<double>();
  const Eigen::Vector2d centre_P = (target.X_WP.inverse() * centre_W).head<2>();
  Eigen::Vector2d toward = centre_P - box_centre;
  if (toward.norm() < params.centre_tolerance_m) {
    const double a = rng->Uniform(0.0, 2.0 * std::numbers::pi);
    toward = {std::cos(a), std::sin(a)};
  }
  toward.normalize();
  Eigen::Vector2d split_point = box_centre;
  if (kind == PushKind::kSplit && !target.footprint_P.empty()) {
    split_point = target.footprint_P[rng->Index(target.footprint_P.size())].cast<double>();
  }
  const double side = kind == PushKind::kBorder && rng->Uniform() < 0.5 ? -1.0 : 1.0;

  const double z = params.tip_height_m;
  const auto plan_along = [&](const Eigen::Vector2d& d) {
    const Eigen::Vector2d n(-d.y(), d.x());
    Eigen::Vector2d through = split_point;
    if (kind == PushKind::kBorder) {
      const double half = Support(r, box_centre, side * n);
      // Overlap the footprint by border_depth_m, or by half of a half width narrower than that.
      through = box_centre + side * n * (half - std::min(params.border_depth_m, 0.5 * half));
    }
    const double behind = std::max(0.0, Support(r, through, -d));
    const Eigen::Vector2d start = through - d * (behind + params.approach_m);
    const Eigen::Vector2d end = through + d * params.push_length_m;
    PushPlan plan;
    plan.kind = kind;
    plan.segment_id = target.segment_id;
    plan.start_W = target.X_WP * Eigen::Vector3d(start.x(), start.y(), z);
    plan.end_W = target.X_WP * Eigen::Vector3d(end.x(), end.y(), z);
    plan.through_W = target.X_WP * Eigen::Vector3d(through.x(), through.y(), z);
    return plan;
  };
  const auto fits = [&](const PushPlan& p) {
    return !area_W || area_W->contains(p.start_W.head<2>());
  };
  const auto clear = [&](const PushPlan& p) {
    return std::all_of(obstacles.begin(), obstacles.end(), [&](const PushTarget& o) {
      return CorridorClear(target, p, o, params.obstacle_clearance_m);
    });
  };
  // Directions by how far they turn from the centre direction, alternately to either side; up to
  // max_turn_rad for a wall, all the way round for an obstacle.
  const double step = params.max_turn_rad > 0 ? params.max_turn_rad / params.turn_steps
                                              : std::numbers::pi / params.turn_steps;
  const int wall_turns = params.max_turn_rad > 0 ? params.turn_steps : 0;
  const int all_turns = static_cast<int>(std::ceil(std::numbers::pi / step - 1e-9));
  std::vector<double> turns = {0.0};  // radians, in the order they are tried
  for (int k = 1; k <= all_turns; ++k) {
    for (const double sign : {1.0, -1.0}) {
      if (k * step > std::numbers::pi + 1e-9 || (sign < 0 && k * step >= std::numbers::pi - 1e-9))
        continue;  // the half turn once
      turns.push_back(sign * k * step);
    }
  }
  const auto plan_turned = [&](double a) { return plan_along(Eigen::Rotation2Dd(a) * toward); };
  const std::size_t within_wall_turns =
      std::min(turns.size(), 1 + 2 * static_cast<std::size_t>(wall_turns));
  std::optional<PushPlan> first_clear;
  bool any_blocked = false;
  for (std::size_t i = 0; i < within_wall_turns; ++i) {
    PushPlan p = plan_turned(turns[i]);
    if (!clear(p)) {
      any_blocked = true;
    } else if (fits(p)) {
      return p;
    } else if (!first_clear) {
      first_clear = p;
    }
  }
  if (any_blocked) {  // turning further only to keep clear of an obstacle
    for (std::size_t i = within_wall_turns; i < turns.size(); ++i) {
      PushPlan p = plan_turned(turns[i]);
      if (fits(p) && clear(p)) return p;
    }
  }
  // Nothing fits: the first clear one within the wall turns (it fails on the wall, which the
  // pipeline escalates), as the straight stroke does without obstacles.
  if (first_clear) return *first_clear;
  PushPlan blocked = plan_turned(0.0);
  blocked.blocked = true;
  return blocked;
}

}  // namespace pushgrasp
