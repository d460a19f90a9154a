#include "pushgrasp/eval/aggregate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::eval {

double StudentT975(int df) {
  if (df < 1)
    throw std::invalid_argument("StudentT975: df must be >= 1, got " + std::to_string(df));
  // t(0.975, df) for df = 1..30.
  static constexpr double kTable[] = {
      12.7062047, 4.3026527, 3.1824463, 2.7764451, 2.5705818, 2.4469119, 2.3646243, 2.3060041,
      2.2621572,  2.2281389, 2.2009852, 2.1788128, 2.1603687, 2.1447867, 2.1314495, 2.1199053,
      2.1098156,  2.1009220, 2.0930241, 2.0859634, 2.0796138, 2.0738731, 2.0686576, 2.0638986,
      2.0595386,  2.0555294, 2.0518305, 2.0484071, 2.0452296, 2.0422725};
  if (df <= 30) return kTable[df - 1];
  // Cornish-Fisher expansion of t in terms of the normal quantile z (Abramowitz & Stegun 26.7.5).
  const double z = 1.959963984540054, n = df;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

Stat Describe(std::span<const double> values) {
  Stat s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / s.n;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  if (s.n < 2) return s;
  double ss = 0.0;
  for (const double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  const double half = StudentT975(s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n));
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  if (s.mean != 0.0) s.cv = s.sd / s.mean;
  return s;
}

namespace {

template <typename F>
Stat Of(const std::vector<const TrialResult*>& rows, F f) {
  std::vector<double> v;
  for (const TrialResult* r : rows) v.push_back(static_cast<double>(f(*r)));
  return Describe(v);
}

double Ratio(double num, double den) { return den > 0 ? num / den : kNaN; }

}  // namespace

std::vector<GroupSummary> Aggregate(const std::vector<TrialResult>& results) {
  std::vector<TrialResult> sorted = results;
  SortResults(&sorted);
  std::vector<GroupSummary> groups;
  for (std::size_t begin = 0; begin < sorted.size();) {
    std::size_t end = begin;
    while (end < sorted.size() && sorted[end].experiment == sorted[begin].experiment &&
           sorted[end].variant == sorted[begin].variant) {
      ++end;
    }
    GroupSummary g;
    g.experiment = sorted[begin].experiment;
    g.variant = sorted[begin].variant;
    g.trials = static_cast<int>(end - begin);
    std::vector<const TrialResult*> ok;
    int completed = 0;
    double grasps = 0, grasp_failures = 0, stones = 0, actions = 0;
    int with_border = 0, with_heavy = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const TrialResult& r = sorted[i];
      if (!r.ok) {
        ++g.failed;
        continue;
      }
      ok.push_back(&r);
      completed += r.stones_total > 0 && r.stones_collected >= r.stones_total;
      grasps += r.grasps;
      grasp_failures += r.grasp_failures;
      stones += r.stones_collected;
      actions += r.actions;
      with_border += r.border_pushes > 0;
      with_heavy += r.too_heavy > 0;
    }
    g.completion_rate = static_cast<double>(completed) / g.trials;
    g.stones_collected = Of(ok, [](const TrialResult& r) { return r.stones_collected; });
    g.stones_total = Of(ok, [](const TrialResult& r) { return r.stones_total; });
    g.grasps = Of(ok, [](const TrialResult& r) { return r.grasps; });
    g.pushes = Of(ok, [](const TrialResult& r) { return r.pushes; });
    g.border_pushes = Of(ok, [](const TrialResult& r) { return r.border_pushes; });
    g.too_heavy = Of(ok, [](const TrialResult& r) { return r.too_heavy; });
    g.actions = Of(ok, [](const TrialResult& r) { return r.actions; });
    g.planning_ms_per_action =
        Of(ok, [](const TrialResult& r) { return r.planning_ms_per_action; });
    g.action_selection_ms = Of(ok, [](const TrialResult& r) { return r.action_selection_ms; });
    g.grasp_selection_ms = Of(ok, [](const TrialResult& r) { return r.grasp_selection_ms; });
    g.push_generation_ms = Of(ok, [](const TrialResult& r) { return r.push_generation_ms; });
    g.sim_time_s = Of(ok, [](const TrialResult& r) { return r.sim_time_s; });
    g.wall_time_s = Of(ok, [](const TrialResult& r) { return r.wall_time_s; });
    g.grasp_success_rate = Ratio(grasps - grasp_failures, grasps);
    g.action_efficiency = Ratio(stones, actions);
    if (!ok.empty()) {
      g.border_push_rate = static_cast<double>(with_border) / ok.size();
      g.too_heavy_rate = static_cast<double>(with_heavy) / ok.size();
    }
    groups.push_back(std::move(g));
    begin = end;
  }
  return groups;
}

const GroupSummary* FindGroup(const std::vector<GroupSummary>& groups,
                              const std::string& experiment, const std::string& variant) {
  for (const GroupSummary& g : groups) {
    if (g.experiment == experiment && g.variant == variant) return &g;
  }
  return nullptr;
}

}  // namespace pushgrasp::eval
