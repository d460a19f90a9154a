#pragma once
// One row per trial: what a trial's summary.json says (or why it failed), and results.csv, the
// table of every trial of an eval. Pure: text in, text out.

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::eval {

struct TrialResult {
  std::string id;  ///< the trial id (plan.h)
  std::string experiment;
  std::string variant;
  std::string scenario;
  std::uint64_t seed = 0;
  std::string camera;
  bool ok = false;     ///< the trial ran to its end and wrote a complete summary.json
  std::string reason;  ///< when !ok: why ("timeout after 600 s", "killed by signal 11", ...)
  // From summary.json (zero when !ok).
  int stones_total = 0;
  int stones_collected = 0;  ///< stones in the container at the end (simulation truth)
  int stones_sensed = 0;     ///< grasps the robot judged successful (its own count, by force)
  /// Stones that fell off the bed or out of the hand or container (simulation truth).
  int stones_lost = 0;
  int stones_lost_container = 0;  ///< of those, stones that left the container (truth)
  int faults_injected = 0;        ///< faults the simulator injected (summary's faults_injected)
  int grasps = 0;                 ///< grasp attempts
  int grasp_failures = 0;
  int pushes = 0;
  int push_failures = 0;
  int border_pushes = 0;  ///< pushes of kind border
  int too_heavy = 0;      ///< segments marked too heavy (their pushes failed: force or reach)
  int actions = 0;        ///< grasps + pushes
  int frames = 0;
  std::string stop_reason;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;             ///< measured: differs between runs
  double planning_ms_per_action = 0.0;  ///< measured: differs between runs
  // Measured, the split of the decision time (summary.json's decision_ms):
  double action_selection_ms = 0.0;  ///< per action: theta' and theta_exec (IK, base placement)
  double grasp_selection_ms = 0.0;   ///< per grasp: the choice among theta_exec
  double push_generation_ms = 0.0;   ///< per push: S5's planning
  // Scanning and driving (summary.json since the field scenario; 0 in older ones):
  int views = 0;        ///< scan views of the workspace
  int scans = 0;        ///< moves to another view
  int looks = 0;        ///< closer looks
  int relocations = 0;  ///< base moves to reach a grasp
  double metres_driven = 0.0;
  double driving_s = 0.0;  ///< simulated seconds of base motion
  /// Stones lying beside a boulder at the start (simulation truth), and of those, collected.
  int stones_beside_boulder = 0;
  int beside_boulder_collected = 0;
};

/// A result from a trial's summary.json text: the identity from `id` (ParseTrialId), the counts
/// from the JSON. Throws std::invalid_argument naming `source` and the missing or mistyped field.
TrialResult ResultFromSummary(const std::string& id, const std::string& summary_json,
                              const std::string& source);

/// A failed trial's row.
TrialResult FailedResult(const std::string& id, const std::string& reason);

/// results.csv: a header line and one line per result, in the given order (RFC 4180 quoting).
std::string WriteResultsCsv(const std::vector<TrialResult>& results);

/// One CSV field: as it is, or in double quotes (quotes doubled) when it holds a comma, a quote
/// or a line break (RFC 4180).
std::string CsvField(const std::string& s);
/// Parses results.csv text; throws std::invalid_argument naming `source`, the line and the column
/// for a missing header column, a wrong number of fields or a malformed number.
std::vector<TrialResult> ReadResultsCsv(const std::string& text, const std::string& source);

/// `r` with its measured times (wall clock, planning and its split) zeroed: they differ from run
/// to run of the same trial; every other field is a function of the trial's seed and flags.
TrialResult WithoutMeasuredTimes(TrialResult r);

/// Results in report order: experiment and variant as in the plan, then seed, then id.
void SortResults(std::vector<TrialResult>* results);

}  // namespace pushgrasp::eval
