#pragma once
// Each subcommand of the pushgrasp CLI registers itself on the root app.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

#include "pushgrasp/io/error.h"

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

/// Reads a configuration file the command line names (--config, --teach-in): a file that cannot
/// be read or parsed is a bad configuration like one with a bad value, so its IoError becomes a
/// ConfigError (exit code 2).
template <typename Read>
auto ReadConfiguration(Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const IoError& e) {
    throw ConfigError(e.what());
  }
}

/// Reads input data (frames, their camera files): any problem with it, an out-of-range camera
/// value or a path that cannot be resolved (a symlink loop, a name too long) included, is an
/// IoError (exit code 3).
template <typename Read>
auto ReadInput(Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const ConfigError& e) {
    throw IoError(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    throw IoError(e.what());
  }
}

/// Checks, before any work, that the folder an option names for the output (`--out DIR`) can be
/// made and written: it, or the nearest of its parents that exists, must be a folder that takes a
/// new file. Creates nothing. Throws ConfigError (exit code 2) naming the option, the folder and
/// the reason (a file, /proc, a read-only parent, a symlink loop, a name too long).
void CheckOutputDir(const char* option, const std::filesystem::path& dir);

/// A CLI11 check for a seed: a whole number >= 0 ("-5" is refused instead of wrapped or ignored).
inline const CLI::Validator kNonNegativeSeed(
    [](std::string& text) {
      return !text.empty() && text[0] == '-' ? "must be >= 0, got " + text : std::string();
    },
    "SEED>=0");

/// Runs a subcommand's body and records its exit code for main(). Exceptions become exit codes
/// with one line on stderr naming the command: ConfigError and CLI::ValidationError → kExitUsage,
/// IoError and std::invalid_argument → kExitBadInput, anything else → kExitFailure.
void RunCommand(const char* name, const std::function<int()>& body);
/// The exit code recorded by the last RunCommand (kExitOk if none ran).
int LastExitCode();

void AddDetectCommand(CLI::App& app);
void AddViewCommand(CLI::App& app);
void AddConfigCommand(CLI::App& app);
void AddScoreCommand(CLI::App& app);
void AddSimCommand(CLI::App& app);    ///< only when built with PUSHGRASP_BUILD_SIM
void AddBenchCommand(CLI::App& app);  ///< only when built with PUSHGRASP_BUILD_SIM
void AddRunCommand(CLI::App& app);    ///< only when built with PUSHGRASP_BUILD_SIM
void AddEvalCommand(CLI::App& app);   ///< only when built with PUSHGRASP_BUILD_SIM
/// `sim skill` on the `sim` subcommand (apps/sim_skill.cc); only with PUSHGRASP_BUILD_SIM.
void AddSimSkillCommand(CLI::App& sim_cmd);
/// `sim grasp-survey` on the `sim` subcommand (apps/sim_skill.cc); only with PUSHGRASP_BUILD_SIM.
void AddSimGraspSurveyCommand(CLI::App& sim_cmd);

/// Writes the replay page of the run folder `run_dir` (apps/view.cc) to `page`. Throws IoError
/// (exit code 3) for a run folder that cannot be read or whose log or summary is malformed (naming
/// the file and the line), ConfigError (2) for a page that cannot be written.
void WriteRunReplay(const std::filesystem::path& run_dir, const std::filesystem::path& page);

/// `--teach-in FILE` on a command that grasps (`run`, `sim skill`, `sim grasp-survey`), into
/// `file` (apps/sim_skill.cc); only with PUSHGRASP_BUILD_SIM.
void AddTeachInOption(CLI::App& cmd, std::string* file);
/// The sweep `--teach-in` names: the file's, or robot::DefaultSweepTrajectory() when `file` is
/// empty. Throws ConfigError naming the file (and the sample).
robot::SweepTrajectory LoadTeachIn(const std::string& file);

}  // namespace pushgrasp::apps
