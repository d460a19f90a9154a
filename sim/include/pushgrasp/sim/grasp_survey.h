#pragma once
// The sweeping grasp's mechanics apart from perception: every stone of a scenario, alone on the
// gravel, grasped at its true position, closing across its footprint's short axis and across its
// long one. Ground truth places the grasp and scores it: a diagnostic of the skill (which stones
// the hand can lift at all), never part of the pipeline's decisions. `pushgrasp sim grasp-survey`
// runs it over seeds and tabulates the lifts by how far the stones stand out of the gravel.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/sim_robot.h"

namespace pushgrasp::sim {

struct GraspSurveyParams {
  std::string scenario = "pile";  ///< preset name or file (ResolveScenario)
  std::uint64_t seed = 1;
  SimRobotParams robot;
  robot::SweepGraspParams grasp;
};

/// The hand's closing direction relative to the principal axes of the stone's footprint (its
/// vertices projected on the floor).
enum class ClosingAxis { kAcrossShort, kAcrossLong };
std::string_view ToString(ClosingAxis axis);

struct GraspSurveyAttempt {
  int stone = 0;
  ClosingAxis axis = ClosingAxis::kAcrossShort;
  double size_m = 0.0;           ///< the stone's longest extent
  double top_above_bed_m = 0.0;  ///< how far it stood out of the gravel before the grasp
  robot::GraspOutcome outcome = robot::GraspOutcome::kNoContact;  ///< the skill's own verdict
  bool truth_lifted = false;  ///< more than 3 cm above the gravel after the lift
  double moved_m = 0.0;       ///< horizontal displacement of the stone by the grasp
};

/// Two attempts per stone, each on a freshly built and settled scene (same seed, so the same
/// scene) with the other stones moved off the bed. `progress` (may be empty) is called after each
/// attempt with (done, total). Throws ScenarioError for an unknown scenario.
std::vector<GraspSurveyAttempt> RunGraspSurvey(const GraspSurveyParams& params,
                                               const std::function<void(int, int)>& progress = {});

}  // namespace pushgrasp::sim
