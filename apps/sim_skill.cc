// pushgrasp sim skill: one robot skill on a freshly generated scene, outcome beside ground truth.

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/skill_trial.h"

namespace pushgrasp::apps {
namespace {

struct SkillOptions {
  std::string scenario = "single";
  std::int64_t seed = 1;
  std::string skill = "grasp";
  bool no_transport = false;
};

const char* YesNo(bool b) { return b ? "yes" : "no"; }

int RunSkill(const SkillOptions& o) {
  sim::SkillTrialParams p;
  try {
    p.skill = sim::ParseTrialSkill(o.skill);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  p.scenario = o.scenario;
  p.seed = static_cast<std::uint64_t>(o.seed);
  p.transport = !o.no_transport;
  sim::SkillTrialResult r;
  try {
    r = sim::RunSkillTrial(p);
  } catch (const sim::ScenarioError& e) {
    throw ConfigError(e.what());
  }
  std::printf("sim skill %s: scenario %s, seed %lld\n", sim::ToString(p.skill).c_str(),
              o.scenario.c_str(), static_cast<long long>(o.seed));
  std::printf("  perception: %d segments, %d grasp hypotheses, target %s", r.num_segments,
              r.num_hypotheses, r.has_target ? "found" : "none");
  if (r.has_target)
    std::printf(" at (%.3f, %.3f, %.3f)", r.target_W.x(), r.target_W.y(), r.target_W.z());
  std::printf("\n");
  if (p.skill == sim::TrialSkill::kGrasp) {
    std::printf("  outcome: grasp %s (load %.2f N, finger angle sum %.2f rad)",
                std::string(robot::ToString(r.grasp.outcome)).c_str(), r.grasp.load_N,
                r.grasp.finger_angle_sum_rad);
    if (r.transported)
      std::printf(", transport %s", std::string(robot::ToString(r.transport.outcome)).c_str());
    std::printf("\n  truth:   stone lifted %s, in container %s\n", YesNo(r.truth_lifted),
                YesNo(r.truth_in_container));
  } else {
    std::printf("  outcome: push %s (pushed %.3f m, max force %.1f N)\n",
                std::string(robot::ToString(r.push.outcome)).c_str(), r.push.pushed_m,
                r.push.max_force_N);
    std::printf("  truth:   stone moved %.3f m, boulder moved %.4f m\n", r.truth_stone_moved_m,
                r.truth_boulder_moved_m);
  }
  std::printf(
      "  robot penetration into bed/walls %.1f mm%s%s; skill wall time %.2f s (total %.2f s, "
      "simulated %.1f s)\n",
      1e3 * r.max_penetration_m, r.penetration_geom.empty() ? "" : " at ",
      r.penetration_geom.c_str(), r.cycle_wall_s, r.total_wall_s, r.sim_time_s);
  return kExitOk;
}

}  // namespace

void AddSimSkillCommand(CLI::App& sim_cmd) {
  auto opt = std::make_shared<SkillOptions>();
  CLI::App* cmd = sim_cmd.add_subcommand(
      "skill",
      "Run one robot skill on a freshly generated scene (robot in the world, head camera frame, "
      "detection, then the skill through the robot interfaces) and print its outcome beside the "
      "ground truth");
  cmd->add_option("--scenario", opt->scenario, "preset or scenario .yaml")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "scenario seed")->capture_default_str();
  cmd->add_option("--skill", opt->skill, "grasp | push | boulder-push")->capture_default_str();
  cmd->add_flag("--no-transport", opt->no_transport, "grasp: stop after the lift");
  cmd->callback([opt] { RunCommand("sim skill", [&] { return RunSkill(*opt); }); });
}

}  // namespace pushgrasp::apps
