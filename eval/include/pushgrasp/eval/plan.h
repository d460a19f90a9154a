#pragma once
// The trial plan of `pushgrasp eval`: which `pushgrasp run` trials an experiment consists of, each
// with its id, scenario, seed and flags (paper section IV; DESIGN.md, Experiments). Pure: no files,
// no processes.
//
//   e1         the 5-stone pile, with and without pushing (variants push, no_push)
//   e2         a stone beside a boulder: near, far, line (variants of the scenario boulder_<side>)
//   e3         computation (Table I): `pushgrasp bench`, no trials
//   ablations  on E1: no_trim, no_filter, no_failure_memory, no_border_push, no_look, each
//              against the full system, whose trials are E1's `push` trials (same ids, run once)
//   faults     the pile with faults injected into the simulated robot (`run --faults`), one
//              variant per fault class (sim/faults.h presets) and all at once, against `none`
//              (the same seeds without faults); not part of "all"
//   field      the field scenario (a bed larger than one view: scanning, relocation); not part of
//              "all"

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::eval {

/// A named set of seeds (docs/RESULTS.md, validation protocol): parameters are tuned on the
/// tuning set and every claim is measured on the validation set, 20 seeds each.
struct SeedSet {
  std::string name;  ///< "tuning", "validation", or the range "A-B" as given
  std::uint64_t first = 1;
  int count = 0;  ///< seeds first .. first + count - 1
};
inline constexpr std::uint64_t kTuningFirstSeed = 1;
inline constexpr std::uint64_t kValidationFirstSeed = 1001;
inline constexpr int kSeedSetSize = 20;
/// At most this many seeds in a range "A-B".
inline constexpr int kMaxSeedRange = 100000;

/// "tuning" (seeds 1-20), "validation" (1001-1020), or a range "A-B" (A <= B, at most
/// kMaxSeedRange seeds). Throws std::invalid_argument naming --seeds.
SeedSet ResolveSeedSet(const std::string& spec);
/// The named set a seed is in: "tuning", "validation", or "other" (neither).
std::string SeedSetOf(std::uint64_t seed);

struct PlanParams {
  /// Experiment names (e1, e2, e3, ablations, faults, field, all), in any order; duplicates are
  /// ignored.
  std::vector<std::string> experiments = {"e1"};
  /// Seeds per variant, >= 1. Trial index i of every variant runs seed first_seed + i, so the
  /// variants of an experiment are compared on the same scenes.
  int trials = 5;
  std::uint64_t first_seed = 1;       ///< seed of trial index 0
  std::string camera = "S_M";         ///< head camera of every trial: A, S_H, S_M or S_L
  std::string backend = "organized";  ///< S1 backend: organized or pcl
  int max_actions = 0;  ///< action budget passed to every trial; 0 = the run's default
  /// Throws std::invalid_argument naming the field (--experiment, --trials, ...).
  void Validate() const;
};

/// One `pushgrasp run` process.
struct Trial {
  std::string id;          ///< "<experiment>-<variant>-s<seed>", the trial folder's name
  std::string experiment;  ///< e1, e2 or ablations
  std::string variant;     ///< push, no_push, near, far, line, no_trim, ...
  std::string scenario;    ///< scenario preset
  std::uint64_t seed = 1;
  /// Arguments of `pushgrasp run` after `run`, without --config, --out and --quiet.
  std::vector<std::string> run_args;
  /// The variant's YAML config (written to configs/<variant>.yaml and passed as --config), or
  /// empty when the variant runs the defaults.
  std::string config_yaml;
};

struct Plan {
  std::vector<Trial> trials;  ///< in report order: experiment, variant, seed
  bool bench = false;         ///< E3 asked for
};

/// The experiments' names in their canonical order, "all" expanded (to the paper's: e1, e2, e3,
/// ablations); throws std::invalid_argument "--experiment: unknown experiment 'x' (known: e1, e2,
/// e3, ablations, faults, field, all)".
std::vector<std::string> ResolveExperiments(const std::vector<std::string>& names);

Plan MakePlan(const PlanParams& params);

/// The id of a trial: experiment, variant and seed.
std::string TrialId(const std::string& experiment, const std::string& variant, std::uint64_t seed);

struct ParsedTrialId {
  std::string experiment, variant;
  std::uint64_t seed = 0;
};
/// Inverse of TrialId; throws std::invalid_argument naming the id when it is not one.
ParsedTrialId ParseTrialId(const std::string& id);

/// Sort rank of (experiment, variant) in reports: the plan's order, unknown ones last.
int VariantRank(const std::string& experiment, const std::string& variant);

/// The full argument vector of a trial's process: `run`, the trial's arguments, `--config
/// config_path` when the trial has a config, `--quiet --out trial_dir`.
std::vector<std::string> TrialArgv(const Trial& trial, const std::string& config_path,
                                   const std::string& trial_dir);

/// POSIX shell quoting ('...' with embedded quotes escaped) when a word needs it.
std::string ShellQuote(const std::string& word);
/// A command line: the words shell-quoted and joined by spaces.
std::string JoinCommand(const std::vector<std::string>& words);

}  // namespace pushgrasp::eval
