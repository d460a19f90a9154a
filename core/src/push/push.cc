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

}  // namespace

PushPlan PlanPush(const PushTarget& target, PushKind kind, const Eigen::Vector3d& centre_W,
                  const PushPlannerParams& params, Rng* rng,
                  const std::optional<Eigen::AlignedBox2d>& area_W) {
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
  const PushPlan straight = plan_along(toward);
  if (!area_W || area_W->contains(straight.start_W.head<2>())) return straight;
  const double step = params.max_turn_rad / params.turn_steps;
  for (int k = 1; k <= params.turn_steps; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const PushPlan turned = plan_along(Eigen::Rotation2Dd(sign * k * step) * toward);
      if (area_W->contains(turned.start_W.head<2>())) return turned;
    }
  }
  return straight;
}

}  // namespace pushgrasp
