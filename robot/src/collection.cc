#include "pushgrasp/robot/collection.h"

#include <chrono>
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
  if (pipeline.num_views != static_cast<int>(views.size())) {
    fail("pipeline.num_views (" + std::to_string(pipeline.num_views) + ") must equal the " +
         std::to_string(views.size()) + " views");
  }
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
  if (const auto base = FindBasePose(kin, ArmSide::kRight, X_WG, here, seed, placement_)) {
    if (const auto d = limit_distance_from(*base)) {
      r.needs_relocation = true;
      r.limit_distance = *d;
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

// False when the base did not get back to the view (it stopped short).
bool ReturnToView(const Robot& robot, const ScanView& view) {
  const Pose2d now = robot.base->Odometry();
  bool ok = true;
  if (std::abs(now.x_m - view.base.x_m) > 1e-3 || std::abs(now.y_m - view.base.y_m) > 1e-3 ||
      std::abs(now.yaw_rad - view.base.yaw_rad) > 1e-3) {
    ok = robot.base->MoveTo(view.base);
  }
  robot.head->LookAt(view.look_at_W);
  return ok;
}

}  // namespace

CollectionResult RunCollection(const Robot& robot, Segmenter& segmenter,
                               const CollectionParams& params, CollectionObserver* observer) {
  params.Validate();
  if (!robot.clock) throw std::invalid_argument("RunCollection: Robot.clock is not set");
  CollectionObserver none;
  CollectionObserver& obs = observer ? *observer : none;
  PipelineState state = MakePipelineState(params.pipeline);
  const KinematicsReachability reachability(robot, params.sweep, params.placement);
  CollectionResult result;

  MoveToSafePose(robot, ArmSide::kRight, params.safe_right);
  MoveToSafePose(robot, ArmSide::kLeft, params.safe_left);
  int view = 0;
  ReturnToView(robot, params.views[0]);

  PointCloud cloud_C;
  SegmentationResult segmentation;
  GraspWorkspace grasp_ws;
  GraspResult grasps;
  int waited = 0;
  int unusable = 0;       // frames in a row whose segmentation found no support plane
  int base_failures = 0;  // base moves in a row that stopped short
  for (;;) {
    robot.clock->Wait(params.frame_period_s);
    const CameraFrame frame = robot.camera->Capture();
    DepthToCloud(frame.depth, frame.intrinsics, &cloud_C);
    if (params.workspace) CropToWorkspace(frame.X_WC, *params.workspace, &cloud_C);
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
      ReturnToView(robot, params.views[static_cast<std::size_t>(view)]);
      ReportScan(view, &state);
      ++result.scans;
      continue;
    }
    result.planning_ms.push_back(planning_ms);
    if (d.type == ActionType::kGrasp) {
      const Eigen::Isometry3d X_WG = d.grasp.X_FG.cast<double>();
      const Candidate& chosen =
          d.selection.candidates[static_cast<std::size_t>(d.selection.chosen)];
      if (!chosen.reach.reachable && RelocateBase(robot, ArmSide::kRight, X_WG, params.placement) ==
                                         RelocateOutcome::kBaseFailed) {
        // Stopped short: the grasp was chosen from elsewhere. Back to the view, perceive again.
        if (++base_failures >= params.max_base_failures) {
          result.stop = StopReason::kRobotFault;
          result.stop_detail = "the base stopped short of its target " +
                               std::to_string(base_failures) + " times in a row";
          break;
        }
        if (!ReturnToView(robot, params.views[static_cast<std::size_t>(view)])) ++base_failures;
        ReportScan(view, &state);
        continue;
      }
      base_failures = 0;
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
      ReturnToView(robot, params.views[static_cast<std::size_t>(view)]);
      ReportGrasp(d.grasp, outcome, params.pipeline, &state);
      obs.OnGrasp(index, g, t ? &*t : nullptr, outcome);
      if (!retreated) {
        result.stop = StopReason::kRobotFault;
        result.stop_detail = "the hand arm did not get back to its safe pose";
        break;
      }
    } else {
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
  return result;
}

}  // namespace pushgrasp::robot
