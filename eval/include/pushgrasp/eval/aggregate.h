#pragma once
// Statistics over the trials of each (experiment, variant): the paper's figures (mean, min, max,
// coefficient of variation of grasps and pushes) and ours (95 % confidence intervals with
// Student's t, rates). Pure.

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "pushgrasp/eval/results.h"

namespace pushgrasp::eval {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Descriptive statistics of a sample. Undefined values are NaN: sd, CI with fewer than 2
/// values; cv when the mean is 0; everything when the sample is empty.
struct Stat {
  int n = 0;
  double mean = kNaN;
  double sd = kNaN;  ///< sample standard deviation (n - 1)
  double min = kNaN;
  double max = kNaN;
  double ci_low = kNaN;  ///< 95 % confidence interval of the mean: mean -+ t(0.975, n-1) sd/sqrt(n)
  double ci_high = kNaN;
  double cv = kNaN;  ///< coefficient of variation sd / mean (the paper's "coefficient of variance")
};

Stat Describe(std::span<const double> values);

/// The 0.975 quantile of Student's t distribution with `df` >= 1 degrees of freedom (exact table
/// to 30, a Cornish-Fisher expansion beyond, error < 1e-4). Throws std::invalid_argument for df
/// < 1.
double StudentT975(int df);

struct GroupSummary {
  std::string experiment;
  std::string variant;
  int trials = 0;  ///< all rows, failed ones included
  int failed = 0;  ///< crashed, timed out or without a complete summary
  /// Trials that collected every stone, over all trials (a failed trial did not complete).
  double completion_rate = kNaN;
  // Over the trials that ran (ok):
  Stat stones_collected;
  Stat stones_total;
  Stat grasps;
  Stat pushes;
  Stat border_pushes;
  Stat too_heavy;
  Stat actions;
  Stat planning_ms_per_action;
  Stat action_selection_ms;  ///< the split of the decision time, see TrialResult
  Stat grasp_selection_ms;
  Stat push_generation_ms;
  Stat sim_time_s;
  Stat wall_time_s;
  /// Successful grasps over grasp attempts, pooled over the trials.
  double grasp_success_rate = kNaN;
  /// Stones collected over actions, pooled over the trials (VPG's action efficiency).
  double action_efficiency = kNaN;
  double border_push_rate = kNaN;  ///< fraction of trials with at least one border push
  double too_heavy_rate = kNaN;    ///< fraction of trials where a segment was marked too heavy
};

/// One summary per (experiment, variant), in report order (SortResults).
std::vector<GroupSummary> Aggregate(const std::vector<TrialResult>& results);

/// The group of (experiment, variant), or nullptr.
const GroupSummary* FindGroup(const std::vector<GroupSummary>& groups,
                              const std::string& experiment, const std::string& variant);

}  // namespace pushgrasp::eval
