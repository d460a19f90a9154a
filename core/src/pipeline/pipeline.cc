#include "pushgrasp/core/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "../check.h"

namespace pushgrasp {

using detail::Check;

void SiteMemoryParams::Validate() const {
  Check(detail::Finite(match_m) && match_m > 0, "match_m", "must be finite and > 0", match_m);
  Check(detail::Finite(drift_per_m) && drift_per_m >= 0, "drift_per_m", "must be >= 0",
        drift_per_m);
  Check(detail::Finite(max_match_m) && max_match_m >= match_m, "max_match_m", "must be >= match_m",
        max_match_m);
}

void CloserLookParams::Validate() const {
  Check(max_per_view >= 0, "max_per_view", "must be >= 0", max_per_view);
  Check(min_frames >= 1, "min_frames", "must be >= 1", min_frames);
  Check(detail::Finite(min_width_m) && min_width_m >= 0, "min_width_m", "must be >= 0",
        min_width_m);
}

void PipelineParams::Validate() const {
  detail::WithPrefix("filter.", [&] { filter.Validate(); });
  detail::WithPrefix("selection.", [&] { selection.Validate(); });
  detail::WithPrefix("push.", [&] { push.Validate(); });
  Check(fresh_frames >= 1, "fresh_frames", "must be >= 1", fresh_frames);
  Check(max_actions >= 1, "max_actions", "must be >= 1", max_actions);
  Check(target_samples >= 0, "target_samples", "must be >= 0", target_samples);
  Check(num_views >= 1, "num_views", "must be >= 1", num_views);
  Check(view_coverage_W.empty() || static_cast<int>(view_coverage_W.size()) == num_views,
        "view_coverage_W", "must be empty or hold num_views boxes, holds", view_coverage_W.size());
  for (const Eigen::AlignedBox2d& box : view_coverage_W) {
    Check(box.min().allFinite() && box.max().allFinite() && !box.isEmpty(), "view_coverage_W",
          "must hold finite, non-empty boxes", 0);
  }
  Check(other_side_view.empty() || static_cast<int>(other_side_view.size()) == num_views,
        "other_side_view", "must be empty or hold num_views entries, holds",
        other_side_view.size());
  for (std::size_t v = 0; v < other_side_view.size(); ++v) {
    const int o = other_side_view[v];
    Check(o == -1 || (o >= 0 && o < num_views && o != static_cast<int>(v)), "other_side_view",
          "entries must be -1 or another view's index, got", o);
  }
  Check(detail::Finite(action_reach_m) && action_reach_m >= 0, "action_reach_m", "must be >= 0",
        action_reach_m);
  detail::WithPrefix("site.", [&] { site.Validate(); });
  detail::WithPrefix("look.", [&] { look.Validate(); });
  Check(min_segment_frames >= 1 && min_segment_frames <= fresh_frames, "min_segment_frames",
        "must be in [1, fresh_frames]", min_segment_frames);
  Check(detail::Finite(heavy_match_m) && heavy_match_m > 0, "heavy_match_m",
        "must be finite and > 0", heavy_match_m);
  Check(workspace_centre_W.allFinite(), "workspace_centre_W", "must be finite", 0);
  ValidatePushArea(push_area_W, "push_area_W");
}

std::string_view ToString(ActionType type) {
  switch (type) {
    case ActionType::kObserve:
      return "observe";
    case ActionType::kGrasp:
      return "grasp";
    case ActionType::kPush:
      return "push";
    case ActionType::kScan:
      return "scan";
    case ActionType::kStop:
      return "stop";
    case ActionType::kLook:
      return "look";
  }
  return "unknown";
}

std::string_view ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kTargetReached:
      return "target_reached";
    case StopReason::kWorkspaceEmpty:
      return "workspace_empty";
    case StopReason::kActionBudget:
      return "action_budget";
    case StopReason::kNothingToDo:
      return "nothing_to_do";
    case StopReason::kRobotFault:
      return "robot_fault";
  }
  return "unknown";
}

std::string_view ToString(SiteMarkKind kind) {
  switch (kind) {
    case SiteMarkKind::kSegment:
      return "segment";
    case SiteMarkKind::kTooHeavy:
      return "too_heavy";
    case SiteMarkKind::kFailedGrasp:
      return "failed_grasp";
    case SiteMarkKind::kCollected:
      return "collected";
    case SiteMarkKind::kLooked:
      return "looked";
    case SiteMarkKind::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

std::string_view ToString(ViewStatus status) {
  switch (status) {
    case ViewStatus::kUnseen:
      return "unseen";
    case ViewStatus::kEmpty:
      return "empty";
    case ViewStatus::kBlocked:
      return "blocked";
  }
  return "unknown";
}

double MatchTolerance(const SiteMark& mark, double odometer_m, const SiteMemoryParams& params) {
  const double driven = std::max(0.0, odometer_m - mark.odometer_m);
  return std::min(params.max_match_m, params.match_m + params.drift_per_m * driven);
}

const SiteMark* FindMark(const SiteMemory& memory, SiteMarkKind kind, const Eigen::Vector3d& p_W,
                         const SiteMemoryParams& params) {
  const SiteMark* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const SiteMark& m : memory.marks) {
    if (m.kind != kind) continue;
    const double d = (m.p_W - p_W).head<2>().norm();
    if (d < MatchTolerance(m, memory.odometer_m, params) && d < best_d) best = &m, best_d = d;
  }
  return best;
}

bool FloorRect::Contains(const Eigen::Vector2d& p_W, double grow_m) const {
  const Eigen::Vector2d d = p_W - centre_W;
  const Eigen::Vector2d u(std::cos(yaw_rad), std::sin(yaw_rad));
  return std::abs(d.dot(u)) <= half_extent_m.x() + grow_m &&
         std::abs(d.x() * u.y() - d.y() * u.x()) <= half_extent_m.y() + grow_m;
}

void NoteMark(SiteMemory* memory, SiteMarkKind kind, const Eigen::Vector3d& p_W, int view,
              const SiteMemoryParams& params, const std::optional<FloorRect>& footprint_W) {
  if (const SiteMark* m = FindMark(*memory, kind, p_W, params)) {
    SiteMark& mark = memory->marks[static_cast<std::size_t>(m - memory->marks.data())];
    mark.p_W = p_W;
    if (footprint_W) mark.footprint_W = footprint_W;
    mark.odometer_m = memory->odometer_m;
    mark.view = view;
    return;
  }
  memory->marks.push_back({kind, p_W, footprint_W, memory->odometer_m, view});
}

PipelineState MakePipelineState(const PipelineParams& params) {
  params.Validate();
  PipelineState state;
  state.rng = Rng(params.seed);
  state.view_status.assign(static_cast<std::size_t>(params.num_views), ViewStatus::kUnseen);
  return state;
}

namespace {

constexpr int kFootprintSample = 64;

Eigen::Vector3d BoxCentreW(const PushTarget& t) { return t.X_WP * t.box.center_P().cast<double>(); }

FloorRect FootprintW(const PushTarget& t) {
  const Rectangle2& r = t.box.footprint;
  const Eigen::Vector3d c = t.X_WP * Eigen::Vector3d(r.center.x(), r.center.y(), 0.0);
  const Eigen::Vector3d axis =
      t.X_WP.linear() * Eigen::Vector3d(std::cos(r.yaw), std::sin(r.yaw), 0.0);
  return {c.head<2>(), std::atan2(axis.y(), axis.x()), {0.5 * r.length, 0.5 * r.width}};
}

bool TooLarge(BoxVerdict v) { return v == BoxVerdict::kTooWide || v == BoxVerdict::kTooTall; }

// Marked too heavy: in too_heavy_W (within heavy_match_m), or in the site memory (within its
// drift-aware tolerance: the mark may come from another view, before a drive); a segment too
// large to grasp also when its centre and a mark's footprint, or its footprint and a mark's
// centre, meet (grown by the drift part of the tolerance).
bool IsTooHeavy(const PushTarget& t, BoxVerdict verdict, const PipelineParams& params,
                const PipelineState& state) {
  const Eigen::Vector3d c = BoxCentreW(t);
  for (const Eigen::Vector3d& h : state.too_heavy_W) {
    if ((c - h).head<2>().norm() < params.heavy_match_m) return true;
  }
  if (FindMark(state.site, SiteMarkKind::kTooHeavy, c, params.site) != nullptr) return true;
  if (!TooLarge(verdict)) return false;
  const FloorRect f = FootprintW(t);
  for (const SiteMark& m : state.site.marks) {
    if (m.kind != SiteMarkKind::kTooHeavy || !m.footprint_W) continue;
    const double grow = MatchTolerance(m, state.site.odometer_m, params.site) - params.site.match_m;
    if (m.footprint_W->Contains(c.head<2>(), grow) || f.Contains(m.p_W.head<2>(), grow)) {
      return true;
    }
  }
  return false;
}

void MarkTooHeavy(const PushTarget& t, const PipelineParams& params, PipelineState* state) {
  const Eigen::Vector3d c_W = BoxCentreW(t);
  state->too_heavy_W.push_back(c_W);
  NoteMark(&state->site, SiteMarkKind::kTooHeavy, c_W, state->current_view, params.site,
           FootprintW(t));
}

// The newest frame's segment a hypothesis (in W) belongs to: the one whose box centre is nearest,
// among those not too small (a too-small fragment beside a stone is noise, not its segment).
int SegmentOf(const GraspHypothesis& g_W, const PipelineState& state) {
  int best = -1;
  double best_d = 1e30;
  for (std::size_t i = 0; i < state.targets.size(); ++i) {
    if (state.verdicts[i] == BoxVerdict::kTooSmall) continue;
    const double d = (BoxCentreW(state.targets[i]) - g_W.X_FG.translation().cast<double>()).norm();
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

// Distance in the plane from p to the segment [a, b].
double DistanceToStroke(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector2d ab = (b - a).head<2>(), ap = (p - a).head<2>();
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (ap - t * ab).norm();
}

// What the frames since the last viewpoint or action told: gone once the scene or the viewpoint
// changed.
void ClearForNewViewpoint(PipelineState* state) {
  ClearFrames(&state->filter);
  state->fresh_frames = 0;
  state->recent.clear();
}

int CountDone(const PipelineState& state) {
  return static_cast<int>(std::count_if(state.view_status.begin(), state.view_status.end(),
                                        [](ViewStatus v) { return v != ViewStatus::kUnseen; }));
}

// An action whose footprint is the segment [a, b] of the floor plan: the views it may have
// changed are unseen again. A push stopped on force or out of reach moved nothing (`changed`
// false): it leaves them as they are.
void AfterAction(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, bool changed,
                 const PipelineParams& params, PipelineState* state) {
  ClearForNewViewpoint(state);
  state->looks_in_view = 0;
  state->view_status.resize(static_cast<std::size_t>(params.num_views), ViewStatus::kUnseen);
  Eigen::AlignedBox2d footprint(a_W.head<2>());
  footprint.extend(b_W.head<2>());
  for (std::size_t v = 0; changed && v < state->view_status.size(); ++v) {
    if (params.view_coverage_W.empty() ||
        params.view_coverage_W[v].exteriorDistance(footprint) <= params.action_reach_m) {
      state->view_status[v] = ViewStatus::kUnseen;
    }
  }
  state->views_seen_empty = CountDone(*state);
  state->came_from_view = -1;
  ++state->counts.actions;
}

// True for a view that is another view's other side (scanned on demand only).
bool OnDemand(const PipelineParams& params, int view) {
  return std::find(params.other_side_view.begin(), params.other_side_view.end(), view) !=
         params.other_side_view.end();
}

// The segments a decision sees: those of the newest recent frame holding a persistent segment
// that is not too small, keeping its persistent ones only (a segment is persistent when segments
// were seen within heavy_match_m of its box centre in at least min_segment_frames recent frames).
void SelectTargets(const PipelineParams& params, PipelineState* state) {
  state->targets.clear();
  state->verdicts.clear();
  const auto persistent = [&](const PushTarget& t) {
    int frames = 0;
    for (const RecentSegments& f : state->recent) {
      frames += std::any_of(f.targets.begin(), f.targets.end(), [&](const PushTarget& u) {
        return (BoxCentreW(u) - BoxCentreW(t)).head<2>().norm() < params.heavy_match_m;
      });
    }
    return frames >= params.min_segment_frames;
  };
  for (auto f = state->recent.rbegin(); f != state->recent.rend(); ++f) {
    for (std::size_t i = 0; i < f->targets.size(); ++i) {
      if (!persistent(f->targets[i])) continue;
      state->targets.push_back(f->targets[i]);
      state->verdicts.push_back(f->verdicts[i]);
    }
    if (std::any_of(state->verdicts.begin(), state->verdicts.end(),
                    [](BoxVerdict v) { return v != BoxVerdict::kTooSmall; })) {
      return;
    }
    state->targets.clear();
    state->verdicts.clear();
  }
}

// The spot most worth a closer look: a segment too small to confirm seen in at least
// look.min_frames recent frames, not looked at, marked too heavy or collected before; the one
// seen in the most frames.
std::optional<Eigen::Vector3d> LookSpot(const PipelineParams& params, const PipelineState& state) {
  std::optional<Eigen::Vector3d> best;
  int best_frames = 0;
  for (const RecentSegments& f : state.recent) {
    for (const Eigen::Vector3d& c : f.unconfirmed_W) {
      int frames = 0;
      for (const RecentSegments& g : state.recent) {
        frames += std::any_of(g.unconfirmed_W.begin(), g.unconfirmed_W.end(),
                              [&](const Eigen::Vector3d& u) {
                                return (u - c).head<2>().norm() < params.heavy_match_m;
                              });
      }
      if (frames < params.look.min_frames || frames <= best_frames) continue;
      if (FindMark(state.site, SiteMarkKind::kLooked, c, params.site) ||
          FindMark(state.site, SiteMarkKind::kTooHeavy, c, params.site) ||
          FindMark(state.site, SiteMarkKind::kCollected, c, params.site)) {
        continue;
      }
      best = c;
      best_frames = frames;
    }
  }
  return best;
}

Decision Stop(StopReason reason, std::string why, Decision d = {}) {
  d.type = ActionType::kStop;
  d.stop = reason;
  d.reason = std::move(why);
  return d;
}

}  // namespace

void Observe(const Observation& obs, const PipelineParams& params, PipelineState* state) {
  if (!obs.segmentation || !obs.grasps) {
    throw std::invalid_argument("Observe needs the frame's segmentation and grasp results");
  }
  if (obs.segmentation->status != SegmentationStatus::kOk) return;
  const Eigen::Isometry3f X_WC = obs.X_WC.cast<float>();
  std::vector<GraspHypothesis> hyps_W;
  hyps_W.reserve(obs.grasps->hypotheses.size());
  for (const GraspHypothesis& g : obs.grasps->hypotheses) {
    hyps_W.push_back(TransformHypothesis(X_WC, g));
  }
  PushFrame(hyps_W, params.filter, &state->filter);
  ++state->fresh_frames;
  state->current_view = obs.view;

  const SegmentationResult& seg = *obs.segmentation;
  std::vector<PushTarget> targets;
  std::vector<BoxVerdict> verdicts;
  std::vector<Eigen::Vector3d> unconfirmed;
  const Eigen::Isometry3d X_WP = obs.X_WC * seg.X_CP.cast<double>();
  for (std::size_t i = 0; i < seg.segments.size(); ++i) {
    const Segment& s = seg.segments[i];
    PushTarget t;
    t.segment_id = s.id;
    t.X_WP = X_WP;
    const SegmentBox* box = nullptr;
    for (const SegmentBox& b : obs.grasps->boxes) {
      if (b.segment_id == s.id) box = &b;
    }
    const auto pts = seg.SegmentPoints(s);
    if (!box || box->verdict == BoxVerdict::kTooFewPoints ||
        box->verdict == BoxVerdict::kTooSmall) {
      // A spot a closer look may confirm, unless it is a sliver.
      Eigen::AlignedBox2f extent;
      Eigen::Vector3d sum_P = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3f& q : pts) extent.extend(q.head<2>()), sum_P += q.cast<double>();
      if (!pts.empty() && extent.sizes().minCoeff() >= params.look.min_width_m) {
        unconfirmed.push_back(X_WP * (sum_P / static_cast<double>(pts.size())));
      }
    }
    if (!box || box->verdict == BoxVerdict::kTooFewPoints) continue;
    t.box = box->trimmed;
    const std::size_t step = std::max<std::size_t>(1, pts.size() / kFootprintSample);
    for (std::size_t k = 0; k < pts.size(); k += step) t.footprint_P.push_back(pts[k].head<2>());
    targets.push_back(std::move(t));
    verdicts.push_back(box->verdict);
  }
  if (state->recent.size() >= static_cast<std::size_t>(params.fresh_frames)) {
    state->recent.erase(state->recent.begin());
  }
  state->recent.push_back({std::move(targets), std::move(verdicts), std::move(unconfirmed)});
}

Decision Decide(const PipelineParams& params, const ReachabilityModel& reachability,
                PipelineState* state) {
  params.Validate();
  if (params.target_samples > 0 && state->counts.samples >= params.target_samples) {
    return Stop(StopReason::kTargetReached, "collected the requested samples");
  }
  if (state->counts.actions >= params.max_actions) {
    return Stop(StopReason::kActionBudget, "the action budget is used up");
  }
  if (state->fresh_frames < params.fresh_frames) {
    Decision d;
    d.reason = "waiting for fresh frames after the last action";
    return d;
  }
  SelectTargets(params, state);
  for (std::size_t i = 0; i < state->targets.size(); ++i) {
    if (state->verdicts[i] == BoxVerdict::kTooSmall) continue;
    NoteMark(&state->site, SiteMarkKind::kSegment, BoxCentreW(state->targets[i]),
             state->current_view, params.site);
  }
  Decision d;
  using Clock = std::chrono::steady_clock;
  const auto ms_since = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  // Segments marked too heavy in view: no push drives a stone into one.
  const auto heavy_in_view = [&] {
    std::vector<PushTarget> heavy;
    for (std::size_t i = 0; i < state->targets.size(); ++i) {
      if (state->verdicts[i] != BoxVerdict::kTooSmall &&
          IsTooHeavy(state->targets[i], state->verdicts[i], params, *state)) {
        heavy.push_back(state->targets[i]);
      }
    }
    return heavy;
  };
  std::vector<PushTarget> heavy = heavy_in_view();
  if (state->border_pending) {
    const Clock::time_point t0 = Clock::now();
    d.type = ActionType::kPush;
    d.push = PlanPush(*state->border_pending, PushKind::kBorder, params.workspace_centre_W,
                      params.push, &state->rng, params.push_area_W, heavy);
    d.reason = state->border_cause == PushReport::kUnreachable
                   ? "the first push on this segment was out of reach: push only its border"
                   : "the first push on this segment hit a high force: push only its border";
    d.timing.push_generation_ms = ms_since(t0);
    if (!d.push.blocked) return d;
    // Its border cannot be pushed clear of a too-heavy segment: treat it as a failed border push.
    MarkTooHeavy(*state->border_pending, params, state);
    state->border_pending.reset();
    heavy = heavy_in_view();
    d = Decision{};
  }

  const Clock::time_point t_filter = Clock::now();
  std::vector<FilteredHypothesis> theta_prime;
  FilterHypotheses(params.filter, &state->filter, &theta_prime);
  d.timing.filter_ms = ms_since(t_filter);
  // theta_failed, and the spots a relocation could not reach (those whatever failure_memory says:
  // they are not a grasp's failure, and trying them again drives the base to the same place).
  std::vector<Eigen::Vector3d> failed;
  if (params.failure_memory) failed = state->failed_W;
  for (const SiteMark& m : state->site.marks) {
    if (m.kind == SiteMarkKind::kUnreachable) failed.push_back(m.p_W);
  }
  GraspSurroundings around;
  around.centre_W = params.workspace_centre_W;
  for (std::size_t i = 0; i < state->targets.size(); ++i) {
    if (TooLarge(state->verdicts[i])) around.obstacles_W.push_back(BoxCentreW(state->targets[i]));
  }
  d.selection = SelectGrasp(theta_prime, failed, reachability, params.selection, around);
  d.timing.action_selection_ms = d.selection.exec_ms;
  d.timing.grasp_selection_ms = d.selection.choice_ms;
  if (d.selection.chosen >= 0) {
    d.type = ActionType::kGrasp;
    d.grasp =
        d.selection.candidates[static_cast<std::size_t>(d.selection.chosen)].hypothesis.hypothesis;
    d.reason = "theta_exec holds " + std::to_string(d.selection.num_executable) +
               " hypotheses; grasp the one farthest from the joint limits" +
               (d.selection.candidates[static_cast<std::size_t>(d.selection.chosen)].reach.reachable
                    ? ""
                    : " (after a base move)");
    return d;
  }

  std::vector<int> pushable;  // indices into targets, not too heavy
  std::vector<int> too_large;
  std::vector<int> graspable_sized;
  bool any_segment = false;
  for (std::size_t i = 0; i < state->targets.size(); ++i) {
    if (state->verdicts[i] == BoxVerdict::kTooSmall) continue;
    any_segment = true;
    if (IsTooHeavy(state->targets[i], state->verdicts[i], params, *state)) continue;
    pushable.push_back(static_cast<int>(i));
    if (TooLarge(state->verdicts[i])) {
      too_large.push_back(static_cast<int>(i));
    }
    if (state->verdicts[i] == BoxVerdict::kGraspable)
      graspable_sized.push_back(static_cast<int>(i));
  }

  // What a stone pushed toward the centre must not be driven into: the too-heavy segments and,
  // unless switched off, the other segments too large to grasp (a boulder not yet marked, a pile).
  const auto obstacles_for = [&](PushKind kind) {
    std::vector<PushTarget> o = heavy;
    if (kind == PushKind::kMoveObject && params.avoid_large_segments) {
      for (const int i : too_large) o.push_back(state->targets[static_cast<std::size_t>(i)]);
    }
    return o;
  };
  // Pushes a random one of `segments` (indices into targets) whose push is not blocked by an
  // obstacle other than itself; nullopt when every one is.
  bool any_blocked = false;
  auto push_one_of = [&](std::vector<int> segments, PushKind kind,
                         std::string reason) -> std::optional<Decision> {
    const std::vector<PushTarget> all_obstacles = obstacles_for(kind);
    const Clock::time_point t0 = Clock::now();
    while (!segments.empty()) {
      const std::size_t k = state->rng.Index(segments.size());
      const int s = segments[k];
      const PushTarget& target = state->targets[static_cast<std::size_t>(s)];
      std::vector<PushTarget> obstacles;
      for (const PushTarget& o : all_obstacles) {
        if (o.segment_id != target.segment_id) obstacles.push_back(o);
      }
      PushPlan plan = PlanPush(target, kind, params.workspace_centre_W, params.push, &state->rng,
                               params.push_area_W, obstacles);
      if (!plan.blocked) {
        d.type = ActionType::kPush;
        d.push = plan;
        d.reason = std::move(reason);
        d.timing.push_generation_ms = ms_since(t0);
        return d;
      }
      any_blocked = true;
      segments.erase(segments.begin() + static_cast<std::ptrdiff_t>(k));
    }
    d.timing.push_generation_ms += ms_since(t0);
    return std::nullopt;
  };
  if (params.allow_push && !theta_prime.empty()) {
    // Case 1: a random element of theta' whose segment is not too heavy.
    std::vector<int> choices;
    for (std::size_t k = 0; k < theta_prime.size(); ++k) {
      const int s = SegmentOf(theta_prime[k].hypothesis, *state);
      if (s >= 0 && std::find(pushable.begin(), pushable.end(), s) != pushable.end()) {
        choices.push_back(s);
      }
    }
    if (!choices.empty()) {
      if (auto pushed = push_one_of(
              choices, PushKind::kMoveObject,
              "theta' holds " + std::to_string(theta_prime.size()) +
                  " hypotheses but none is executable: push one's segment toward the centre")) {
        return *pushed;
      }
    }
  }
  if (params.allow_push && !too_large.empty()) {
    // Case 2: a random segment too large to grasp, through a random part of it.
    if (auto pushed = push_one_of(
            too_large, PushKind::kSplit,
            "segments too large to grasp: push through a random part of one to split it")) {
      return *pushed;
    }
  }
  if (params.allow_push && !graspable_sized.empty()) {
    // Not in the paper: a graspable-sized segment none of theta' belongs to (the temporal filter
    // never confirmed its hypotheses: seen in fewer than l_min of the last kappa frames) is pushed
    // through its centre, which turns it and moves it into a better view, instead of ending the
    // run beside it.
    if (auto pushed = push_one_of(
            graspable_sized, PushKind::kMoveObject,
            "a graspable-sized segment has no hypothesis the filter confirmed: push it")) {
      return *pushed;
    }
  }
  // Nothing to grasp or push here. Before the view is done, a closer look at a spot that may be a
  // stone too small to confirm from here.
  if (params.look.enabled && state->looks_in_view < params.look.max_per_view) {
    if (const std::optional<Eigen::Vector3d> spot = LookSpot(params, *state)) {
      d.type = ActionType::kLook;
      d.look_at_W = *spot;
      d.reason = "nothing to grasp or push, but a segment too small to confirm: look closer";
      return d;
    }
  }
  const int here = std::clamp(state->current_view, 0, params.num_views - 1);
  if (state->away_from_view) {
    // Seen from where a relocation left the base, not from the view's pose: look again from there.
    d.type = ActionType::kScan;
    d.next_view = here;
    d.reason = "nothing to do from the relocated pose: back to the view before calling it done";
    return d;
  }
  state->view_status.resize(static_cast<std::size_t>(params.num_views), ViewStatus::kUnseen);
  state->view_status[static_cast<std::size_t>(here)] =
      any_segment ? ViewStatus::kBlocked : ViewStatus::kEmpty;
  state->views_seen_empty = CountDone(*state);
  if (any_segment && !heavy.empty() && !params.other_side_view.empty()) {
    const int other = params.other_side_view[static_cast<std::size_t>(here)];
    if (other >= 0 && other != state->came_from_view &&
        state->view_status[static_cast<std::size_t>(other)] == ViewStatus::kUnseen) {
      d.type = ActionType::kScan;
      d.next_view = other;
      d.reason =
          "nothing can be done here beside a segment marked too heavy: look from the "
          "other side of the bed, behind it";
      return d;
    }
  }
  for (int k = 1; k < params.num_views; ++k) {
    const int v = (here + k) % params.num_views;
    if (state->view_status[static_cast<std::size_t>(v)] != ViewStatus::kUnseen) continue;
    if (OnDemand(params, v)) continue;
    d.type = ActionType::kScan;
    d.next_view = v;
    d.reason = any_segment ? "segments here can be neither grasped nor pushed: scan the next "
                             "part of the workspace"
                           : "no segment in this view: scan the next part of the workspace";
    return d;
  }
  bool all_empty = true;
  for (int v = 0; v < params.num_views; ++v) {
    all_empty &= OnDemand(params, v) ||
                 state->view_status[static_cast<std::size_t>(v)] == ViewStatus::kEmpty;
  }
  if (all_empty) {
    return Stop(StopReason::kWorkspaceEmpty, "every view of the workspace is empty", std::move(d));
  }
  return Stop(StopReason::kNothingToDo,
              !params.allow_push ? "segments remain but none can be grasped, and pushing is off"
              : any_blocked      ? "segments remain but every push would drive one into a segment "
                                   "marked too heavy"
                                 : "segments remain but none can be grasped or pushed",
              std::move(d));
}

void ReportGrasp(const GraspHypothesis& grasp_W, GraspReport outcome, const PipelineParams& params,
                 PipelineState* state) {
  ++state->counts.grasps;
  const Eigen::Vector3d p_W = grasp_W.X_FG.translation().cast<double>();
  if (outcome == GraspReport::kCollected) {
    ++state->counts.samples;
    NoteMark(&state->site, SiteMarkKind::kCollected, p_W, state->current_view, params.site);
  } else {
    ++state->counts.grasp_failures;
    state->failed_W.push_back(p_W);
    NoteMark(&state->site, SiteMarkKind::kFailedGrasp, p_W, state->current_view, params.site);
  }
  AfterAction(p_W, p_W, true, params, state);
}

void ReportPush(const PushPlan& plan, PushReport outcome, const PipelineParams& params,
                PipelineState* state) {
  ++state->counts.pushes;
  state->counts.border_pushes += plan.kind == PushKind::kBorder;
  if (outcome == PushReport::kDone) {
    state->border_pending.reset();
    // The stroke moved whatever lay along it: failures recorded there describe a scene that is
    // gone (a stone pushed toward the centre would otherwise land among the old failures).
    const auto on_stroke = [&](const Eigen::Vector3d& p_W) {
      return DistanceToStroke(p_W, plan.start_W, plan.end_W) < params.selection.eps_discard_m;
    };
    std::erase_if(state->failed_W, on_stroke);
    std::erase_if(state->site.marks, [&](const SiteMark& m) {
      return m.kind == SiteMarkKind::kUnreachable && on_stroke(m.p_W);
    });
  } else if (plan.kind == PushKind::kBorder && state->border_pending) {
    ++state->counts.push_failures;
    MarkTooHeavy(*state->border_pending, params, state);
    state->border_pending.reset();
  } else {
    ++state->counts.push_failures;
    for (const PushTarget& t : state->targets) {
      if (t.segment_id != plan.segment_id) continue;
      if (params.border_push) {
        state->border_pending = t;
        state->border_cause = outcome;
      } else {
        MarkTooHeavy(t, params, state);
      }
    }
  }
  AfterAction(plan.start_W, plan.end_W, outcome == PushReport::kDone, params, state);
}

void ReportRelocation(PipelineState* state) { state->away_from_view = true; }

void ReportUnreachable(const GraspHypothesis& grasp_W, const PipelineParams& params,
                       PipelineState* state) {
  NoteMark(&state->site, SiteMarkKind::kUnreachable, grasp_W.X_FG.translation().cast<double>(),
           state->current_view, params.site);
}

void ReportScan(int view, PipelineState* state) {
  state->came_from_view = view == state->current_view ? state->came_from_view : state->current_view;
  state->current_view = view;
  state->away_from_view = false;
  state->looks_in_view = 0;
  ClearForNewViewpoint(state);
}

void ReportDrive(double driven_m, PipelineState* state) {
  if (!(driven_m >= 0) || !std::isfinite(driven_m)) {
    throw std::invalid_argument("ReportDrive: driven_m must be finite and >= 0, got " +
                                std::to_string(driven_m));
  }
  state->site.odometer_m += driven_m;
  ClearForNewViewpoint(state);
}

void ReportLook(const Eigen::Vector3d& spot_W, const PipelineParams& params, PipelineState* state) {
  NoteMark(&state->site, SiteMarkKind::kLooked, spot_W, state->current_view, params.site);
  ++state->looks_in_view;
  ClearForNewViewpoint(state);
}

}  // namespace pushgrasp
