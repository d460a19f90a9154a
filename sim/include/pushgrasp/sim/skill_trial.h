#pragma once
// One skill on a freshly generated scene, the way `pushgrasp sim skill` and the skill tests run it:
// build and settle the scenario with the robot, capture a head frame, detect (S1 organized
// segmenter + S2 hypotheses), pick the target from what was detected, run the skill through the
// robot interfaces, and record the ground truth beside the robot's own verdict. The decisions use
// the frame and the robot's sensors only; the ground truth is read after the skill, for scoring.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pushgrasp/core/push/push.h"
#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/sim_robot.h"

namespace pushgrasp::sim {

enum class TrialSkill { kGrasp, kPush, kBoulderPush };
std::string ToString(TrialSkill s);
/// "grasp", "push", "boulder-push"; throws std::invalid_argument for anything else.
TrialSkill ParseTrialSkill(const std::string& name);

struct SkillTrialParams {
  std::string scenario = "single";  ///< preset name or file (ResolveScenario)
  std::uint64_t seed = 1;
  TrialSkill skill = TrialSkill::kGrasp;
  bool transport = true;  ///< grasp: carry a lifted stone to the container
  /// Grasp attempts, each from a freshly captured and detected frame (the paper's loop retries
  /// after a sensed failure), >= 1.
  int grasp_attempts = 1;
  SimRobotParams robot;
  robot::SweepGraspParams grasp;
  robot::TransportParams carry;
  robot::PushParams push;
  PushPlannerParams planner;  ///< S5's stroke geometry, as the loop plans it
  /// Called after every physics step while the stone is carried (tests use it to knock the stone
  /// out of the hand).
  std::function<void(Simulation&)> during_transport;
};

struct SkillTrialResult {
  // What the robot saw and did.
  int num_segments = 0;
  int num_hypotheses = 0;
  bool has_target = false;  ///< a hypothesis (grasp) or a segment (push) to act on
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  robot::GraspSkillResult grasp;  ///< the last attempt
  struct Attempt {
    robot::GraspOutcome outcome;
    bool truth_lifted;
  };
  std::vector<Attempt> attempts;
  bool transported = false;
  robot::TransportResult transport;
  robot::PushResult push;
  // Ground truth, read after the skill.
  bool truth_lifted = false;           ///< stone 0 more than 3 cm above the gravel after the lift
  bool truth_in_container = false;     ///< stone 0 in the robot's container at the end
  double truth_stone_moved_m = 0.0;    ///< horizontal displacement of stone 0
  double truth_boulder_moved_m = 0.0;  ///< displacement of the boulder (it is static)
  double max_penetration_m = 0.0;      ///< robot into bed, table, walls, static container
  std::string penetration_geom;
  double cycle_wall_s = 0.0;  ///< wall time of the skill (grasp + transport, or the push)
  double total_wall_s = 0.0;  ///< including scene generation and settling
  double sim_time_s = 0.0;
};

/// A scenario's world with the robot in it, built and settled: the scene of a skill trial. The
/// robot's seed is derived from the scenario's, as `pushgrasp run` derives it.
struct RobotScene {
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<SimRobot> robot;
};
RobotScene MakeRobotScene(const ScenarioParams& scenario, const SimRobotParams& robot);

/// Runs the trial. Throws std::invalid_argument / ScenarioError for bad params.
SkillTrialResult RunSkillTrial(const SkillTrialParams& params);

}  // namespace pushgrasp::sim
