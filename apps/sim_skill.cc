// pushgrasp sim skill: one robot skill on a freshly generated scene, outcome beside ground truth.
// pushgrasp sim grasp-survey: the sweeping grasp on every stone of some scenes, at its true pose.

#include <array>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "commands.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/robot/teach_in.h"
#include "pushgrasp/sim/grasp_survey.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/skill_trial.h"

namespace pushgrasp::apps {
namespace {

struct SkillOptions {
  std::string scenario = "single";
  std::int64_t seed = 1;
  std::string skill = "grasp";
  bool no_transport = false;
  std::string teach_in;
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
  p.grasp.sweep = LoadTeachIn(o.teach_in);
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

struct SurveyOptions {
  std::string scenario = "pile";
  int seeds = 1;
  std::uint64_t first_seed = 1;
  std::string csv;
  bool quiet = false;
  std::string teach_in;
};

int RunSurvey(const SurveyOptions& o) {
  if (o.seeds < 1) throw ConfigError("--seeds must be >= 1");
  const robot::SweepTrajectory sweep = LoadTeachIn(o.teach_in);
  struct Band {
    const char* name;
    double below_m;
    std::array<int, 2> lifted{}, tried{};
  };
  std::array<Band, 4> bands = {Band{"< 2.2 cm", 0.022}, Band{"2.2-2.7 cm", 0.027},
                               Band{"2.7-3.2 cm", 0.032}, Band{">= 3.2 cm", 1e9}};
  std::ostringstream csv;
  csv << "seed,stone,axis,size_m,top_above_bed_m,outcome,truth_lifted,moved_m\n";
  int total = 0, agree = 0;
  for (int i = 0; i < o.seeds; ++i) {
    sim::GraspSurveyParams p;
    p.scenario = o.scenario;
    p.seed = o.first_seed + static_cast<std::uint64_t>(i);
    p.grasp.sweep = sweep;
    std::vector<sim::GraspSurveyAttempt> attempts;
    try {
      attempts = sim::RunGraspSurvey(p, [&](int done, int n) {
        if (!o.quiet) {
          std::fprintf(stderr, "\rseed %llu (%d of %d): attempt %d of %d   ",
                       static_cast<unsigned long long>(p.seed), i + 1, o.seeds, done, n);
        }
      });
    } catch (const sim::ScenarioError& e) {
      throw ConfigError(e.what());
    }
    for (const sim::GraspSurveyAttempt& a : attempts) {
      const int axis = a.axis == sim::ClosingAxis::kAcrossShort ? 0 : 1;
      for (Band& b : bands) {
        if (a.top_above_bed_m >= b.below_m) continue;
        ++b.tried[axis];
        b.lifted[axis] += a.truth_lifted;
        break;
      }
      ++total;
      agree += a.truth_lifted == (a.outcome == robot::GraspOutcome::kGrasped);
      csv << p.seed << "," << a.stone << "," << sim::ToString(a.axis) << "," << a.size_m << ","
          << a.top_above_bed_m << "," << robot::ToString(a.outcome) << "," << a.truth_lifted << ","
          << a.moved_m << "\n";
    }
  }
  if (!o.quiet) std::fprintf(stderr, "\n");
  if (!o.csv.empty()) WriteTextFile(o.csv, csv.str());
  std::printf("grasp survey: scenario %s, seeds %llu-%llu, each stone alone at its true pose\n",
              o.scenario.c_str(), static_cast<unsigned long long>(o.first_seed),
              static_cast<unsigned long long>(o.first_seed + o.seeds - 1));
  std::printf("teach-in: %s\n", o.teach_in.empty() ? "the default" : o.teach_in.c_str());
  if (total == 0) {
    std::printf("no stone lies on the bed in these scenes: nothing was grasped\n");
    return kExitOk;
  }
  std::printf("%-18s %-16s %-16s\n", "stands out by", "across short", "across long");
  for (const Band& b : bands) {
    std::printf("%-18s %3d of %-9d %3d of %-9d\n", b.name, b.lifted[0], b.tried[0], b.lifted[1],
                b.tried[1]);
  }
  std::printf("skill verdict agrees with the truth in %d of %d attempts\n", agree, total);
  if (!o.csv.empty()) std::printf("attempts: %s\n", o.csv.c_str());
  return kExitOk;
}

}  // namespace

void AddTeachInOption(CLI::App& cmd, std::string* file) {
  cmd.add_option("--teach-in", *file,
                 "sweep trajectory YAML for the grasp (format: data/teach_in/sweep_grasp.yaml; "
                 "default: the compiled-in one, the same samples)");
}

robot::SweepTrajectory LoadTeachIn(const std::string& file) {
  if (file.empty()) return robot::DefaultSweepTrajectory();
  try {
    return robot::LoadSweepTrajectory(file);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());  // a configuration: exit code 2 like --config
  }
}

void AddSimGraspSurveyCommand(CLI::App& sim_cmd) {
  auto opt = std::make_shared<SurveyOptions>();
  CLI::App* cmd = sim_cmd.add_subcommand(
      "grasp-survey",
      "The sweeping grasp's mechanics apart from perception: every stone of each scene, alone on\n"
      "the gravel (the others moved off the bed), grasped at its true position closing across\n"
      "its footprint's short axis and across its long one. Ground truth places and scores the\n"
      "grasps (a diagnostic of the skill, not the pipeline). Prints the lifts by how far the\n"
      "stones stand out of the gravel.");
  cmd->add_option("--scenario", opt->scenario, "preset or scenario .yaml")->capture_default_str();
  cmd->add_option("--seeds", opt->seeds, "scenes: seeds first-seed .. first-seed + seeds - 1")
      ->capture_default_str();
  cmd->add_option("--first-seed", opt->first_seed, "seed of the first scene")
      ->check(kNonNegativeSeed)
      ->capture_default_str();
  cmd->add_option("--csv", opt->csv, "write one row per attempt to this CSV file");
  cmd->add_flag("--quiet", opt->quiet, "no progress line");
  AddTeachInOption(*cmd, &opt->teach_in);
  cmd->callback([opt] { RunCommand("sim grasp-survey", [&] { return RunSurvey(*opt); }); });
}

void AddSimSkillCommand(CLI::App& sim_cmd) {
  auto opt = std::make_shared<SkillOptions>();
  CLI::App* cmd = sim_cmd.add_subcommand(
      "skill",
      "Run one robot skill on a freshly generated scene (robot in the world, head camera frame, "
      "detection, then the skill through the robot interfaces) and print its outcome beside the "
      "ground truth");
  cmd->add_option("--scenario", opt->scenario, "preset or scenario .yaml")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "scenario seed")
      ->check(kNonNegativeSeed)
      ->capture_default_str();
  cmd->add_option("--skill", opt->skill, "grasp | push | boulder-push")->capture_default_str();
  cmd->add_flag("--no-transport", opt->no_transport, "grasp: stop after the lift");
  AddTeachInOption(*cmd, &opt->teach_in);
  cmd->callback([opt] { RunCommand("sim skill", [&] { return RunSkill(*opt); }); });
}

}  // namespace pushgrasp::apps
