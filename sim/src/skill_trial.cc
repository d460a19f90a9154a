#include "pushgrasp/sim/skill_trial.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/core/push/push.h"
#include "pushgrasp/core/random.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"

namespace pushgrasp::sim {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Eigen::Vector3d BodyPos(const Simulation& sim, const char* name) {
  const int b = mj_name2id(sim.model(), mjOBJ_BODY, name);
  if (b < 0) return Eigen::Vector3d::Zero();
  const double* p = sim.data()->xpos + 3 * b;
  return {p[0], p[1], p[2]};
}

}  // namespace

std::string ToString(TrialSkill s) {
  switch (s) {
    case TrialSkill::kGrasp:
      return "grasp";
    case TrialSkill::kPush:
      return "push";
    case TrialSkill::kBoulderPush:
      return "boulder-push";
  }
  return "?";
}

TrialSkill ParseTrialSkill(const std::string& name) {
  if (name == "grasp") return TrialSkill::kGrasp;
  if (name == "push") return TrialSkill::kPush;
  if (name == "boulder-push") return TrialSkill::kBoulderPush;
  throw std::invalid_argument("skill: expected grasp, push or boulder-push, got '" + name + "'");
}

RobotScene MakeRobotScene(const ScenarioParams& scenario, const SimRobotParams& robot) {
  WorldSpec spec = BuildScenarioWorld(scenario);
  AddRobot(&spec, robot.model);
  RobotScene scene;
  scene.sim = std::make_unique<Simulation>(std::move(spec));
  SimRobotParams rp = robot;
  rp.seed = DeriveSeed(scenario.seed, 0x40b07);
  scene.robot = std::make_unique<SimRobot>(*scene.sim, rp);
  scene.sim->Settle(scenario);
  return scene;
}

SkillTrialResult RunSkillTrial(const SkillTrialParams& p) {
  const auto t_start = Clock::now();
  SkillTrialResult res;
  ScenarioParams sp = ResolveScenario(p.scenario);
  sp.seed = p.seed;
  const RobotScene scene = MakeRobotScene(sp, p.robot);
  Simulation& sim = *scene.sim;
  SimRobot& robot = *scene.robot;
  const robot::Robot& R = robot.robot();
  const bool has_stone = sim.num_stones() > 0;
  const Eigen::Vector3d stone0 = has_stone
                                     ? Eigen::Vector3d(sim.Truth().stones[0].X_WS.translation())
                                     : Eigen::Vector3d::Zero();
  const Eigen::Vector3d boulder0 = BodyPos(sim, "boulder");

  // Perception on one head frame (arms in their safe pose, out of view).
  OrganizedSegmenter segmenter;
  SegmentationResult seg;
  GraspWorkspace ws;
  GraspResult grasps;
  PointCloud cloud;
  Eigen::Isometry3f X_WC = Eigen::Isometry3f::Identity();
  auto detect = [&] {
    const robot::CameraFrame frame = R.camera->Capture();
    DepthToCloud(frame.depth, frame.intrinsics, &cloud);
    segmenter.Segment(cloud, std::nullopt, &seg);
    GraspParams gp;
    // The hand closes across a stone's narrow side (thumb opposite two fingers); hypotheses that
    // close across the long side fail more often with it.
    gp.both_orientations = false;
    GenerateHypotheses(seg, gp, &ws, &grasps);
    X_WC = frame.X_WC.cast<float>();
  };
  detect();
  res.num_segments = static_cast<int>(seg.segments.size());
  res.num_hypotheses = static_cast<int>(grasps.hypotheses.size());
  const auto t_skill = Clock::now();

  if (p.skill == TrialSkill::kGrasp) {
    const robot::JointLimits limits = R.kinematics->Limits(robot::ArmSide::kRight);
    const Eigen::VectorXd q_ready = robot.ReadyPose(robot::ArmSide::kRight);
    for (int attempt = 0; attempt < p.grasp_attempts; ++attempt) {
      if (attempt > 0) detect();  // a fresh frame: the failed sweep may have moved the stone
      // Among the hypotheses, the reachable one farthest from the joint limits (S4's criterion).
      double best = -std::numeric_limits<double>::infinity();
      bool found = false;
      Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
      for (const auto& h : grasps.hypotheses) {
        const Eigen::Isometry3d X = TransformHypothesis(X_WC, h).X_FG.cast<double>();
        Eigen::VectorXd q;
        if (!robot::Reachable(*R.kinematics, robot::ArmSide::kRight, X, R.base->Odometry(), q_ready,
                              &q))
          continue;
        const double d = robot::LimitDistance(limits, q);
        if (d > best) best = d, X_WG = X, found = true;
      }
      if (!found) break;
      res.has_target = true;
      res.target_W = X_WG.translation();
      robot::MoveJoints(R, robot::ArmSide::kRight, q_ready, 1.0);
      res.grasp = robot::SweepGrasp(R, X_WG, p.grasp);
      res.truth_lifted = has_stone && sim.Truth().stones[0].clearance_above_bed_m > 0.03;
      res.attempts.push_back({res.grasp.outcome, res.truth_lifted});
      if (res.grasp.outcome == robot::GraspOutcome::kGrasped) break;
      robot::MoveToSafePose(R, robot::ArmSide::kRight, robot.SafeMotion(robot::ArmSide::kRight));
    }
    if (res.has_target) {
      if (p.transport && res.grasp.outcome == robot::GraspOutcome::kGrasped) {
        if (p.during_transport) robot.set_step_callback(p.during_transport);
        res.transport = robot::Transport(R, robot.ContainerPath(), p.carry);
        robot.set_step_callback({});
        res.transported = true;
      }
      robot::MoveToSafePose(R, robot::ArmSide::kRight, robot.SafeMotion(robot::ArmSide::kRight));
    }
  } else {
    // Push target: the graspable-sized segment (loose stone) or the largest segment that is not
    // the bed's walls (boulder), from the frame only.
    const bool boulder = p.skill == TrialSkill::kBoulderPush;
    int target = -1;
    double target_size = boulder ? 0.0 : std::numeric_limits<double>::infinity();
    for (const auto& b : grasps.boxes) {
      const Eigen::Vector3f size = b.trimmed.size();
      const double extent = std::max(size.x(), size.y());
      if (extent > 0.4) continue;  // the walls around the bed
      const bool big = b.verdict == BoxVerdict::kTooWide || b.verdict == BoxVerdict::kTooTall;
      const bool ok = boulder ? (big && extent > target_size)
                              : (b.verdict == BoxVerdict::kGraspable && extent < target_size);
      if (ok) target = b.segment_id, target_size = extent;
    }
    // The loop's own S5 planner: a stroke through the box centre toward the workspace centre,
    // starting outside the footprint, the rod tip just above the support plane.
    PushTarget push_target;
    push_target.segment_id = target;
    push_target.X_WP = X_WC.cast<double>() * seg.X_CP.cast<double>();
    for (const auto& b : grasps.boxes) {
      if (b.segment_id != target) continue;
      res.has_target = true;
      push_target.box = b.trimmed;
      res.target_W = push_target.X_WP * b.trimmed.center_P().cast<double>();
    }
    if (res.has_target) {
      const BedParams& bed = sim.spec().params.bed;
      Rng rng(DeriveSeed(p.seed, 0x5e5));
      const PushPlan plan = PlanPush(
          push_target, PushKind::kMoveObject,
          Eigen::Vector3d(bed.center_x_m, bed.center_y_m, bed.surface_z_m), p.planner, &rng);
      robot::MoveJoints(R, robot::ArmSide::kLeft, robot.ReadyPose(robot::ArmSide::kLeft), 1.0);
      res.push = robot::Push(R, plan.start_W, plan.end_W, p.push);
      robot::MoveToSafePose(R, robot::ArmSide::kLeft, robot.SafeMotion(robot::ArmSide::kLeft));
    }
  }
  res.cycle_wall_s = Since(t_skill);
  if (has_stone) {
    const Eigen::Vector3d s1 = sim.Truth().stones[0].X_WS.translation();
    res.truth_stone_moved_m = (s1 - stone0).head<2>().norm();
    const auto in = robot.StonesInContainer();
    res.truth_in_container = std::find(in.begin(), in.end(), 0) != in.end();
  }
  res.truth_boulder_moved_m = (BodyPos(sim, "boulder") - boulder0).norm();
  res.max_penetration_m = robot.max_world_penetration_m();
  res.penetration_geom = robot.max_penetration_geom();
  res.sim_time_s = sim.time();
  res.total_wall_s = Since(t_start);
  return res;
}

}  // namespace pushgrasp::sim
