#pragma once
// report.md of an eval: the measured tables next to the paper's figures (section IV), E3's Table I
// from `pushgrasp bench --json`, the plots, every trial. Pure: the caller reads the files and the
// machine, this only formats.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pushgrasp/eval/aggregate.h"
#include "pushgrasp/eval/results.h"

namespace pushgrasp::eval {

/// One row of Table I: one camera, one backend; medians over the bench's frames, milliseconds.
struct TimingRow {
  std::string camera;
  std::string backend;  ///< organized or pcl
  int width = 0, height = 0, frames = 0;
  int hypotheses = 0;              ///< grasp hypotheses of a frame (the last one benchmarked)
  double outlier_ms = 0.0;         ///< per frame, outlier removal
  double total_ms = 0.0;           ///< per frame, S1 + S2 (thread CPU time)
  double per_hypothesis_ms = 0.0;  ///< median over frames of (S1 + S2) / hypotheses
  double generate_filter_ms() const { return total_ms - outlier_ms; }  ///< per frame
  /// Per hypothesis, split in the proportion of the per-frame stage times.
  double per_hypothesis_outlier_ms() const {
    return total_ms > 0 ? per_hypothesis_ms * outlier_ms / total_ms : 0.0;
  }
  double per_hypothesis_generate_filter_ms() const {
    return per_hypothesis_ms - per_hypothesis_outlier_ms();
  }
};

/// The rows of `pushgrasp bench --json` output (every camera, both backends). Throws
/// std::invalid_argument naming `source` and the missing field.
std::vector<TimingRow> TimingRowsFromBench(const nlohmann::json& bench, const std::string& source);

struct ReportInput {
  std::vector<TrialResult> results;   ///< every trial, in report order
  std::vector<TimingRow> timing;      ///< E3, empty when not run
  int bench_frames = 0;               ///< frames per camera of the bench
  std::string machine;                ///< CPU model and cores
  std::string version;                ///< the code's version (git commit), or empty
  std::vector<std::string> commands;  ///< the commands that produced the results
  std::vector<std::string> plots;     ///< PNG paths relative to the report
  std::string failure_tables;         ///< RenderFailureTables (failures.h), or empty
};

/// The seeds of the trials of `experiment` (all trials when empty) by named seed set (plan.h),
/// as ranges: "tuning seeds 1–5", "validation seeds 1001–1020", "tuning seeds 1–3 and seeds 25,
/// 27 (neither set)"; "–" without trials.
std::string DescribeSeeds(const std::vector<TrialResult>& results, const std::string& experiment);

/// The report's Markdown text. Deterministic in its input.
std::string RenderReport(const ReportInput& input);

/// A number with `digits` decimals, "–" for NaN.
std::string Fixed(double value, int digits);
/// "mean [low, high]" with `digits` decimals.
std::string MeanCi(const Stat& s, int digits);
/// A rate in [0, 1] as a percentage without decimals, "–" for NaN.
std::string Percent(double rate);

}  // namespace pushgrasp::eval
