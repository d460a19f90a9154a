#include "pushgrasp/core/action/selection.h"

#include <chrono>
#include <cmath>

#include "../check.h"

namespace pushgrasp {

void SelectionParams::Validate() const {
  detail::Check(detail::Finite(eps_discard_m) && eps_discard_m >= 0, "eps_discard_m",
                "must be finite and >= 0", eps_discard_m);
  detail::Check(short_side_max_angle_rad >= 0 && short_side_max_angle_rad <= 0.5 * M_PI,
                "short_side_max_angle_rad", "must be in [0, pi/2]", short_side_max_angle_rad);
  detail::Check(detail::Finite(short_side_min_aspect) && short_side_min_aspect >= 1,
                "short_side_min_aspect", "must be finite and >= 1", short_side_min_aspect);
  detail::Check(detail::Finite(short_side_max_height_m) && short_side_max_height_m > 0,
                "short_side_max_height_m", "must be finite and > 0", short_side_max_height_m);
  detail::Check(detail::Finite(close_toward_centre_min_m) && close_toward_centre_min_m >= 0,
                "close_toward_centre_min_m", "must be finite and >= 0", close_toward_centre_min_m);
  detail::Check(detail::Finite(shove_obstacle_m) && shove_obstacle_m >= 0, "shove_obstacle_m",
                "must be finite and >= 0", shove_obstacle_m);
}

namespace {
bool ClosesAcrossShortSide(const GraspHypothesis& g, const SelectionParams& p) {
  const Rectangle2& r = g.box.footprint;
  return g.closing_to_width_rad <= p.short_side_max_angle_rad &&
         r.length >= p.short_side_min_aspect * r.width && g.box.height <= p.short_side_max_height_m;
}

// Whether the hand should close the other way (SelectionParams::close_toward_centre), in the
// plane of W.
bool WantsFlip(const GraspHypothesis& g, const GraspSurroundings& around,
               const SelectionParams& params) {
  const Eigen::Vector2d p = g.X_FG.translation().cast<double>().head<2>();
  const Eigen::Vector2d x = g.X_FG.linear().col(0).cast<double>().head<2>().normalized();
  bool ahead = false, behind = false;
  for (const Eigen::Vector3d& o : around.obstacles_W) {
    const Eigen::Vector2d d = o.head<2>() - p;
    if (d.norm() > params.shove_obstacle_m) continue;
    (d.dot(x) > 0 ? ahead : behind) = true;
  }
  if (ahead != behind) return ahead;
  return (around.centre_W->head<2>() - p).dot(x) < -params.close_toward_centre_min_m;
}

bool Executable(const Reachability& r) { return r.reachable || r.needs_relocation; }
}  // namespace

std::string_view ToString(CandidateStatus status) {
  switch (status) {
    case CandidateStatus::kExecutable:
      return "executable";
    case CandidateStatus::kNearFailed:
      return "near_failed";
    case CandidateStatus::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

GraspSelection SelectGrasp(std::span<const FilteredHypothesis> theta_prime_W,
                           std::span<const Eigen::Vector3d> failed_W,
                           const ReachabilityModel& reachability, const SelectionParams& params,
                           const GraspSurroundings& around) {
  params.Validate();
  const bool turn = params.close_toward_centre && around.centre_W.has_value();
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const Clock::time_point t0 = Clock::now();
  GraspSelection out;
  const double eps2 = params.eps_discard_m * params.eps_discard_m;
  for (const FilteredHypothesis& h : theta_prime_W) {
    Candidate c;
    c.hypothesis = h;
    const Eigen::Vector3d p = h.hypothesis.X_FG.translation().cast<double>();
    bool near_failed = false;
    for (const Eigen::Vector3d& f : failed_W) near_failed |= (p - f).squaredNorm() < eps2;
    if (near_failed) {
      c.status = CandidateStatus::kNearFailed;
    } else {
      if (turn && WantsFlip(h.hypothesis, around, params)) {
        // The flip first; the hypothesis as it is when the flip is not reachable from here and
        // the hypothesis is executable.
        FilteredHypothesis f = h;
        f.hypothesis.X_FG.linear() =
            h.hypothesis.X_FG.linear() *
            Eigen::AngleAxisf(static_cast<float>(M_PI), Eigen::Vector3f::UnitZ())
                .toRotationMatrix();
        const Reachability rf = reachability.Check(f.hypothesis.X_FG.cast<double>());
        ++out.num_reachability_checks;
        if (rf.reachable) {
          c.hypothesis = f, c.reach = rf, c.flipped = true;
        } else {
          c.reach = reachability.Check(h.hypothesis.X_FG.cast<double>());
          ++out.num_reachability_checks;
          if (!Executable(c.reach) && rf.needs_relocation) {
            c.hypothesis = f, c.reach = rf, c.flipped = true;
          }
        }
      } else {
        c.reach = reachability.Check(h.hypothesis.X_FG.cast<double>());
        ++out.num_reachability_checks;
      }
      c.status = Executable(c.reach) ? CandidateStatus::kExecutable : CandidateStatus::kUnreachable;
    }
    out.num_executable += c.status == CandidateStatus::kExecutable;
    out.candidates.push_back(c);
  }
  const Clock::time_point t1 = Clock::now();
  // Ranked by (theta_noreloc first, short side first when preferred, limit distance).
  int best = -1;
  bool best_reloc = true, best_short = false;
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    const Candidate& c = out.candidates[i];
    if (c.status != CandidateStatus::kExecutable) continue;
    const bool reloc = !c.reach.reachable;
    const bool short_side =
        params.prefer_short_side && ClosesAcrossShortSide(c.hypothesis.hypothesis, params);
    const bool better =
        best < 0 || (best_reloc && !reloc) ||
        (reloc == best_reloc &&
         (short_side > best_short ||
          (short_side == best_short &&
           c.reach.limit_distance >
               out.candidates[static_cast<std::size_t>(best)].reach.limit_distance)));
    if (better) {
      best = static_cast<int>(i);
      best_reloc = reloc;
      best_short = short_side;
    }
  }
  out.chosen = best;
  out.exec_ms = ms(t0, t1);
  out.choice_ms = ms(t1, Clock::now());
  return out;
}

}  // namespace pushgrasp
