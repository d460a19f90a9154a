#pragma once
// Each subcommand of the pushgrasp CLI registers itself on the root app.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace pushgrasp::robot {
struct SweepTrajectory;
}

namespace pushgrasp::apps {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kExitOk = 0,          ///< the command did its work (whatever it found)
  kExitFailure = 1,     ///< an unexpected runtime failure
  kExitUsage = 2,       ///< bad command line or configuration
  kExitBadInput = 3,    ///< an input file is missing, unreadable or malformed
  kExitEmptyInput = 4,  ///< the input holds no valid depth at all
};

/// Runs a subcommand's body and records its exit code for main(). Exceptions become exit codes
/// with one line on stderr naming the command: ConfigError and CLI::ValidationError → kExitUsage,
/// IoError and std::invalid_argument → kExitBadInput, anything else → kExitFailure.
void RunCommand(const char* name, const std::function<int()>& body);
/// The exit code recorded by the last RunCommand (kExitOk if none ran).
int LastExitCode();

void AddDetectCommand(CLI::App& app);
void AddConfigCommand(CLI::App& app);
void AddSimCommand(CLI::App& app);    ///< only when built with PUSHGRASP_BUILD_SIM
void AddBenchCommand(CLI::App& app);  ///< only when built with PUSHGRASP_BUILD_SIM
void AddRunCommand(CLI::App& app);    ///< only when built with PUSHGRASP_BUILD_SIM
void AddEvalCommand(CLI::App& app);   ///< only when built with PUSHGRASP_BUILD_SIM
/// `sim skill` on the `sim` subcommand (apps/sim_skill.cc); only with PUSHGRASP_BUILD_SIM.
void AddSimSkillCommand(CLI::App& sim_cmd);
/// `sim grasp-survey` on the `sim` subcommand (apps/sim_skill.cc); only with PUSHGRASP_BUILD_SIM.
void AddSimGraspSurveyCommand(CLI::App& sim_cmd);

/// `--teach-in FILE` on a command that grasps (`run`, `sim skill`, `sim grasp-survey`), into
/// `file` (apps/sim_skill.cc); only with PUSHGRASP_BUILD_SIM.
void AddTeachInOption(CLI::App& cmd, std::string* file);
/// The sweep `--teach-in` names: the file's, or robot::DefaultSweepTrajectory() when `file` is
/// empty. Throws std::invalid_argument naming the file (and the sample).
robot::SweepTrajectory LoadTeachIn(const std::string& file);

}  // namespace pushgrasp::apps
