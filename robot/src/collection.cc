#include "pushgrasp/robot/collection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pushgrasp::robot {

void CollectionParams::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  pipeline.Validate();
  grasp.Validate();
  sweep.Validate();
  transport.Validate();
  push.Validate();
  placement.Validate();
  if (views.empty()) fail("views must hold at least one view");
  if (carry_path_B.empty()) fail("carry_path_B must hold at least the drop pose");
  if (!(frame_period_s > 0)) fail("frame_period_s must be > 0");
  if (max_frames_per_decision < 1) fail("max_frames_per_decision must be >= 1");
  if (max_base_failures < 1) fail("max_base_failures must be >= 1");
  if (workspace) workspace->Validate();
  if (walls) walls->Validate();
  wall_fit.Validate();
  if (!(std::isfinite(refit_after_m) && refit_after_m >= 0)) fail("refit_after_m must be >= 0");
  if (drive_around_W && (!drive_around_W->min().allFinite() || !drive_around_W->max().allFinite() ||
                         drive_around_W->isEmpty())) {
    fail("drive_around_W must be a finite, non-empty box");
  }
  if (!(std::isfinite(drive_clearance_m) && drive_clearance_m > 0)) {
    fail("drive_clearance_m must be > 0");
  }
  look.Validate();
  if (pipeline.num_views != static_cast<int>(views.size())) {
    fail("pipeline.num_views (" + std::to_string(pipeline.num_views) + ") must equal the " +
         std::to_string(views.size()) + " views");
  }
}

void CloserLookMoveParams::Validate() const {
  if (!(std::isfinite(camera_distance_m) && camera_distance_m > 0)) {
    throw std::invalid_argument("look.camera_distance_m must be > 0");
  }
  if (!(std::isfinite(max_advance_m) && max_advance_m >= 0)) {
    throw std::invalid_argument("look.max_advance_m must be >= 0");
  }
  if (!camera_B.allFinite()) throw std::invalid_argument("look.camera_B must be finite");
}

std::vector<ScanView> ToScanViews(const std::vector<PlannedView>& planned) {
  std::vector<ScanView> views;
  for (const PlannedView& v : planned) {
    views.push_back(
        {Pose2d{v.base_W.x(), v.base_W.y(), v.base_yaw_rad}, v.look_at_W, v.coverage_W});
  }
  return views;
}

void SetScanViews(const std::vector<PlannedView>& planned, CollectionParams* params) {
  params->views = ToScanViews(planned);
  params->pipeline.num_views = static_cast<int>(planned.size());
  params->pipeline.view_coverage_W.clear();
  for (const PlannedView& v : planned) params->pipeline.view_coverage_W.push_back(v.coverage_W);
}

namespace {
// True when the segment [a, b] passes through the open inside of `box` (Liang-Barsky clipping);
// running along an edge or touching a corner does not count.
bool CrossesInside(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                   const Eigen::AlignedBox2d& box) {
  constexpr double kEps = 1e-9;
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int i = 0; i < 2; ++i) {
    const double lo = box.min()(i) + kEps, hi = box.max()(i) - kEps;
    if (std::abs(d(i)) < 1e-15) {
      if (a(i) <= lo || a(i) >= hi) return false;
      continue;
    }
    double ta = (lo - a(i)) / d(i), tb = (hi - a(i)) / d(i);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}
}  // namespace

std::vector<Pose2d> RouteAround(const Pose2d& from, const Pose2d& to,
                                const Eigen::AlignedBox2d& box_W, double clearance_m) {
  const Eigen::Vector2d a(from.x_m, from.y_m), b(to.x_m, to.y_m);
  if (!CrossesInside(a, b, box_W)) return {to};
  std::vector<Pose2d> best;
  double best_length = std::numeric_limits<double>::infinity();
  // Lanes: axis 0 runs along x at a fixed y, axis 1 along y at a fixed x.
  for (int axis = 0; axis < 2; ++axis) {
    const int fixed = 1 - axis;
    for (const double lane : {box_W.min()(fixed) - clearance_m, box_W.max()(fixed) + clearance_m}) {
      Eigen::Vector2d p = a, q = b;
      p(fixed) = lane;
      q(fixed) = lane;
      if (CrossesInside(a, p, box_W) || CrossesInside(p, q, box_W) || CrossesInside(q, b, box_W)) {
        continue;
      }
      const double length = (p - a).norm() + (q - p).norm() + (b - q).norm();
      if (length >= best_length) continue;
      best_length = length;
      best = {Pose2d{p.x(), p.y(), from.yaw_rad}, Pose2d{q.x(), q.y(), to.yaw_rad}, to};
    }
  }
  if (best.empty()) return {to};
  return best;
}

Pose2d CloserLookPose(const Pose2d& from, const Eigen::Vector3d& spot_W,
                      const CloserLookMoveParams& params, const BasePlacementParams& placement) {
  params.Validate();
  placement.Validate();
  const Eigen::Isometry3d X_WB = from.ToIsometry();
  const Eigen::Vector2d camera = (X_WB * params.camera_B).head<2>();
  const Eigen::Vector2d to_spot = spot_W.head<2>() - camera;
  const double distance = to_spot.norm();
  Pose2d pose = from;
  if (distance > params.camera_distance_m) {
    const double advance = std::min(params.max_advance_m, distance - params.camera_distance_m);
    const Eigen::Vector2d step = advance * to_spot / distance;
    pose.x_m = std::clamp(from.x_m + step.x(), std::min(placement.min_x_m, from.x_m),
                          std::max(placement.max_x_m, from.x_m));
    pose.y_m = std::clamp(from.y_m + step.y(), std::min(placement.min_y_m, from.y_m),
                          std::max(placement.max_y_m, from.y_m));
  }
  return pose;
}

KinematicsReachability::KinematicsReachability(const Robot& robot, const SweepGraspParams& sweep,
                                               const BasePlacementParams& placement)
    : robot_(robot), sweep_(sweep), placement_(placement) {}

Reachability KinematicsReachability::Check(const Eigen::Isometry3d& X_WG) const {
  const Kinematics& kin = *robot_.kinematics;
  const JointLimits limits = kin.Limits(ArmSide::kRight);
  const Eigen::VectorXd seed = robot_.right_arm->JointPositions();
  auto limit_distance_from = [&](const Pose2d& base) -> std::optional<double> {
    std::optional<double> best;
    for (const double flip : {0.0, std::numbers::pi}) {
      const Eigen::Isometry3d X = X_WG * Eigen::AngleAxisd(flip, Eigen::Vector3d::UnitZ());
      Eigen::Isometry3d X_pre = X;
      X_pre.translation() -= sweep_.approach_height_m * X.linear().col(2);
      Eigen::VectorXd q_pre, q;
      if (!Reachable(kin, ArmSide::kRight, X_pre, base, seed, &q_pre)) continue;
      if (!Reachable(kin, ArmSide::kRight, X, base, q_pre, &q)) continue;
      const double d = MinLimitDistance(limits, {q_pre, q});
      if (!best || d > *best) best = d;
    }
    return best;
  };
  Reachability r;
  const Pose2d here = robot_.base->Odometry();
  if (const auto d = limit_distance_from(here)) {
    r.reachable = true;
    r.limit_distance = *d;
    return r;
  }
  // Placed for the pre-grasp and the grasp in turn, either way round the closing axis.
  for (const double flip : {0.0, std::numbers::pi}) {
    const Eigen::Isometry3d X = X_WG * Eigen::AngleAxisd(flip, Eigen::Vector3d::UnitZ());
    Eigen::Isometry3d X_pre = X;
    X_pre.translation() -= sweep_.approach_height_m * X.linear().col(2);
    const Eigen::Isometry3d poses[2] = {X_pre, X};
    const auto base = FindBasePose(kin, ArmSide::kRight, poses, here, seed, placement_);
    if (!base) continue;
    if (const auto d = limit_distance_from(*base)) {
      r.needs_relocation = true;
      r.limit_distance = *d;
      r.base_xy_yaw = Eigen::Vector3d(base->x_m, base->y_m, base->yaw_rad);
      return r;
    }
  }
  return r;
}

namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Straight up first, then the joint-space move to the safe pose: a joint-space path from a tool
// down on the gravel can sweep through the bed or the box walls. A move that stopped short (a
// servo timeout) is tried once more from where the arm is, above the bed by then. False when the
// arm did not get to its safe pose (then it may hide the workspace from the camera).
bool Retreat(const Robot& robot, ArmSide side, const SafePoseParams& safe) {
  constexpr double kLift = 0.15;
  constexpr double kTolerance = 0.05;  // rad, joint-space distance to the safe pose
  Eigen::Isometry3d X = MeasuredToolPose(robot, side);
  X.translation().z() += kLift;
  MoveToolLinear(robot, side, X);
  if (!MoveToSafePose(robot, side, safe)) MoveToSafePose(robot, side, safe);
  return (robot.arm(side).JointPositions() - safe.q_safe).norm() < kTolerance;
}

// Base moves, measured: odometry distance and clock time, reported to the pipeline (its frames are
// stale after any move, and its site memory's tolerances grow with the distance).
struct Driver {
  const Robot& robot;
  const CollectionParams& params;
  PipelineState& state;
  CollectionResult& result;

  // False when the base stopped short.
  bool Drive(const Pose2d& target) {
    const Pose2d before = robot.base->Odometry();
    if (std::abs(before.x_m - target.x_m) <= 1e-3 && std::abs(before.y_m - target.y_m) <= 1e-3 &&
        std::abs(std::remainder(before.yaw_rad - target.yaw_rad, 2 * std::numbers::pi)) <= 1e-3) {
      return true;
    }
    const double t0 = robot.clock->Now();
    const std::vector<Pose2d> legs =
        params.drive_around_W
            ? RouteAround(before, target, *params.drive_around_W, params.drive_clearance_m)
            : std::vector<Pose2d>{target};
    bool ok = true;
    double driven = 0.0;
    Pose2d at = before;
    for (std::size_t i = 0; ok && i < legs.size(); ++i) {
      ok = robot.base->MoveTo(legs[i]);
      const Pose2d after = robot.base->Odometry();
      driven += std::hypot(after.x_m - at.x_m, after.y_m - at.y_m);
      at = after;
    }
    result.driven_m += driven;
    result.driving_s += robot.clock->Now() - t0;
    ReportDrive(driven, &state);
    return ok;
  }

  // False when the base did not get back to the view (it stopped short).
  bool ReturnToView(int view) {
    const ScanView& v = params.views[static_cast<std::size_t>(view)];
    const bool ok = Drive(v.base);
    robot.head->LookAt(v.look_at_W);
    return ok;
  }
};

}  // namespace

CollectionResult RunCollection(const Robot& robot, Segmenter& segmenter,
                               const CollectionParams& params_in, CollectionObserver* observer) {
  params_in.Validate();
  if (!robot.clock) throw std::invalid_argument("RunCollection: Robot.clock is not set");
  CollectionParams params = params_in;
  if (params.pipeline.view_coverage_W.empty() &&
      std::all_of(params.views.begin(), params.views.end(),
                  [](const ScanView& v) { return v.coverage_W.has_value(); })) {
    for (const ScanView& v : params.views) params.pipeline.view_coverage_W.push_back(*v.coverage_W);
    params.Validate();
  }
  CollectionObserver none;
  CollectionObserver& obs = observer ? *observer : none;
  PipelineState state = MakePipelineState(params.pipeline);
  const KinematicsReachability reachability(robot, params.sweep, params.placement);
  CollectionResult result;
  Driver driver{robot, params, state, result};

  MoveToSafePose(robot, ArmSide::kRight, params.safe_right);
  MoveToSafePose(robot, ArmSide::kLeft, params.safe_left);
  int view = 0;
  driver.ReturnToView(0);

  PointCloud cloud_C;
  SegmentationResult segmentation;
  GraspWorkspace grasp_ws;
  GraspResult grasps;
  int waited = 0;
  int unusable = 0;       // frames in a row whose segmentation found no support plane
  int base_failures = 0;  // base moves that stopped short since the last action
  int relocated = 0;      // relocations since the last action
  Eigen::Vector3d last_relocation_W = Eigen::Vector3d::Zero();  // the spot the last one was for
  bool away = false;  // the base is not at the view's pose (relocated, or looking closer)
  for (;;) {
    robot.clock->Wait(params.frame_period_s);
    const CameraFrame frame = robot.camera->Capture();
    DepthToCloud(frame.depth, frame.intrinsics, &cloud_C);
    if (params.workspace) {
      WorkspaceRegion crop = *params.workspace;
      if (params.walls && result.driven_m >= params.refit_after_m) {
        // The map's crop where the walls are seen: per axis, from the walls seen across it.
        const WallFit fit = FitBedWalls(cloud_C, frame.X_WC, *params.walls, params.wall_fit);
        if (fit.walls_x > 0) result.crop_offset_W.x() = fit.offset_W.x();
        if (fit.walls_y > 0) result.crop_offset_W.y() = fit.offset_W.y();
        result.wall_fits += fit.walls_x + fit.walls_y > 0;
        crop.min_W += result.crop_offset_W;
        crop.max_W += result.crop_offset_W;
      }
      CropToWorkspace(frame.X_WC, crop, &cloud_C);
    }
    segmenter.Segment(cloud_C, std::nullopt, &segmentation);
    GenerateHypotheses(segmentation, params.grasp, &grasp_ws, &grasps);
    Observation o;
    o.X_WC = frame.X_WC;
    o.segmentation = &segmentation;
    o.grasps = &grasps;
    o.view = view;
    Observe(o, params.pipeline, &state);
    ++result.frames;
    obs.OnFrame(frame, cloud_C, segmentation, grasps);
    unusable = segmentation.status == SegmentationStatus::kOk ? 0 : unusable + 1;
    if (unusable >= params.max_frames_per_decision) {
      result.stop = StopReason::kRobotFault;
      result.stop_detail = "the camera gave " + std::to_string(unusable) +
                           " frames in a row without a support plane (segmentation status " +
                           std::string(ToString(segmentation.status)) + ")";
      break;
    }
    // A frame without a plane (no valid depth, say) tells nothing: capture the next one.
    if (segmentation.status != SegmentationStatus::kOk) continue;

    const auto t0 = std::chrono::steady_clock::now();
    const Decision d = Decide(params.pipeline, reachability, &state);
    const double planning_ms = MsSince(t0);
    if (d.type == ActionType::kObserve) {
      if (++waited > params.max_frames_per_decision) {
        throw std::runtime_error("a decision waited for more than max_frames_per_decision frames");
      }
      continue;
    }
    waited = 0;
    const int index = state.counts.actions;
    obs.OnDecision(index, d, state, planning_ms);
    if (d.type == ActionType::kStop) {
      result.stop = d.stop;
      result.stop_detail = d.reason;
      break;
    }
    if (d.type == ActionType::kScan) {
      view = d.next_view;
      if (!driver.ReturnToView(view) && ++base_failures >= params.max_base_failures) {
        result.stop = StopReason::kRobotFault;
        result.stop_detail = "the base stopped short of its target " +
                             std::to_string(base_failures) + " times in a row";
        break;
      }
      away = false;
      ReportScan(view, &state);
      ++result.scans;
      continue;
    }
    if (d.type == ActionType::kLook) {
      const Pose2d target =
          CloserLookPose(robot.base->Odometry(), d.look_at_W, params.look, params.placement);
      driver.Drive(target);
      robot.head->LookAt(d.look_at_W);
      away = true;
      ReportLook(d.look_at_W, params.pipeline, &state);
      ++result.looks;
      continue;
    }
    result.planning_ms.push_back(planning_ms);
    if (d.type == ActionType::kGrasp) {
      const Eigen::Isometry3d X_WG = d.grasp.X_FG.cast<double>();
      const Candidate& chosen =
          d.selection.candidates[static_cast<std::size_t>(d.selection.chosen)];
      if (!chosen.reach.reachable) {
        // theta_reloc: drive to the base pose the reachability check placed for the pre-grasp
        // and the grasp (with a margin for drift), then perceive again from there; the grasp is
        // decided on the fresh frames (the odometry drifted on the way). The same spot still out
        // of reach from there, a base that stopped short, or relocations from spot to spot
        // without a grasp: the spot is marked unreachable (chosen no more until a push moves
        // it) and the base goes back to the view.
        const Eigen::Vector3d spot_W = X_WG.translation();
        const bool again = relocated > 0 && (spot_W - last_relocation_W).head<2>().norm() <
                                                params.pipeline.selection.eps_discard_m;
        bool moved = true;
        if (!again && relocated < params.max_base_failures) {
          ++result.relocations;
          ++relocated;
          last_relocation_W = spot_W;
          const std::optional<Eigen::Vector3d>& base = chosen.reach.base_xy_yaw;
          moved = base && driver.Drive(Pose2d{base->x(), base->y(), base->z()});
          robot.head->LookAt(spot_W);
          ReportRelocation(&state);
          away = true;
          if (moved) continue;
        }
        ReportUnreachable(d.grasp, params.pipeline, &state);
        if (!moved && ++base_failures >= params.max_base_failures) {
          result.stop = StopReason::kRobotFault;
          result.stop_detail = "the base stopped short of its target " +
                               std::to_string(base_failures) + " times in a row";
          break;
        }
        if (!driver.ReturnToView(view)) ++base_failures;
        away = false;
        relocated = 0;
        ReportScan(view, &state);
        continue;
      }
      base_failures = 0;
      relocated = 0;
      if (params.safe_right.q_ready.size() > 0) {
        MoveJoints(robot, ArmSide::kRight, params.safe_right.q_ready, params.safe_right.duration_s);
      }
      const GraspSkillResult g = SweepGrasp(robot, X_WG, params.sweep);
      std::optional<TransportResult> t;
      if (g.outcome == GraspOutcome::kGrasped) {
        const Eigen::Isometry3d X_WB = robot.base->Odometry().ToIsometry();
        std::vector<Eigen::Isometry3d> path_W;
        for (const Eigen::Isometry3d& X_BT : params.carry_path_B) path_W.push_back(X_WB * X_BT);
        t = Transport(robot, path_W, params.transport);
      }
      const bool collected = t && t->outcome == TransportOutcome::kDelivered;
      const auto outcome = collected ? GraspReport::kCollected : GraspReport::kFailed;
      const bool retreated = Retreat(robot, ArmSide::kRight, params.safe_right);
      // Back to the view's pose (also when the grasp's forces nudged the base) and its target.
      driver.ReturnToView(view);
      ReportGrasp(d.grasp, outcome, params.pipeline, &state);
      if (away) ReportScan(view, &state);
      away = false;
      obs.OnGrasp(index, g, t ? &*t : nullptr, outcome);
      if (!retreated) {
        result.stop = StopReason::kRobotFault;
        result.stop_detail = "the hand arm did not get back to its safe pose";
        break;
      }
    } else {
      base_failures = 0;
      relocated = 0;
      // A stroke out of the rod's reach from here (the edge of the band a view works on): the
      // base moves to where it is in reach and pushes from there, on the plan made from the view
      // (a stroke tolerates the drift of a short drive), then goes back to the view.
      const Eigen::VectorXd q_rod = robot.left_arm->JointPositions();
      if (!PushPoses(*robot.kinematics, d.push.start_W, d.push.end_W, robot.base->Odometry(),
                     q_rod)) {
        if (const std::optional<Pose2d> target =
                FindPushBasePose(*robot.kinematics, d.push.start_W, d.push.end_W,
                                 robot.base->Odometry(), q_rod, params.placement)) {
          ++result.relocations;
          driver.Drive(*target);
          robot.head->LookAt(d.push.through_W);
          away = true;
        }
      }
      if (params.safe_left.q_ready.size() > 0) {
        MoveJoints(robot, ArmSide::kLeft, params.safe_left.q_ready, params.safe_left.duration_s);
      }
      const PushResult p = Push(robot, d.push.start_W, d.push.end_W, params.push);
      // An unreachable push (or one whose approach timed out) cannot change the scene either:
      // the pipeline treats it as failed.
      const auto outcome =
          p.outcome == PushOutcome::kDone ? PushReport::kDone
          : p.outcome == PushOutcome::kUnreachable || p.outcome == PushOutcome::kTimeout
              ? PushReport::kUnreachable
              : PushReport::kTooHeavy;
      const bool retreated = Retreat(robot, ArmSide::kLeft, params.safe_left);
      ReportPush(d.push, outcome, params.pipeline, &state);
      if (away) {
        driver.ReturnToView(view);
        ReportScan(view, &state);
      }
      away = false;
      obs.OnPush(index, p, outcome);
      if (!retreated) {
        result.stop = StopReason::kRobotFault;
        result.stop_detail = "the rod arm did not get back to its safe pose";
        break;
      }
    }
  }
  result.counts = state.counts;
  result.too_heavy = static_cast<int>(state.too_heavy_W.size());
  result.view_status = state.view_status;
  result.site = state.site;
  return result;
}

}  // namespace pushgrasp::robot
