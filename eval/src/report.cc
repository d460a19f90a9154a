#include "pushgrasp/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pushgrasp/eval/plan.h"

namespace pushgrasp::eval {
namespace {

using nlohmann::json;

const json& Field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(where + ": missing field '" + key + "'");
  }
  return j[key];
}

double Number(const json& j, const char* key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_number()) throw std::invalid_argument(where + ": field '" + key + "' is not a number");
  return v.get<double>();
}

std::string Row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const std::string& c : cells) out += " " + c + " |";
  return out + "\n";
}

std::string Header(const std::vector<std::string>& cells) {
  std::string out = Row(cells) + "|";
  for (std::size_t i = 0; i < cells.size(); ++i) out += i == 0 ? "---|" : "---:|";
  return out + "\n";
}

std::string MeanCvMinMax(const Stat& s) {
  if (s.n == 0) return "–";
  return Fixed(s.mean, 1) + " (CV " + Percent(s.cv) + ", " + Fixed(s.min, 0) + "–" +
         Fixed(s.max, 0) + ")";
}

std::string StonesCell(const Stat& s) {
  if (s.n == 0) return "–";
  return MeanCi(s, 2) + " (" + Fixed(s.min, 0) + "–" + Fixed(s.max, 0) + ")";
}

std::string Count(const GroupSummary& g) {
  return std::to_string(g.trials) + (g.failed ? " (" + std::to_string(g.failed) + " failed)" : "");
}

std::string Completed(const GroupSummary& g) {
  const int n = static_cast<int>(std::lround(g.completion_rate * g.trials));
  return std::to_string(n) + "/" + std::to_string(g.trials) + " (" + Percent(g.completion_rate) +
         ")";
}

// Trials of the group whose robot's own count (stones_sensed) equals the container's, over the
// trials that ran, and how far off the others were in all.
std::string CountAgrees(const std::vector<TrialResult>& results, const GroupSummary& g) {
  int ok = 0, agree = 0, under = 0, over = 0;
  for (const TrialResult& r : results) {
    if (r.experiment != g.experiment || r.variant != g.variant || !r.ok) continue;
    ++ok;
    agree += r.stones_sensed == r.stones_collected;
    under += std::max(0, r.stones_collected - r.stones_sensed);
    over += std::max(0, r.stones_sensed - r.stones_collected);
  }
  if (ok == 0) return "–";
  std::string out = std::to_string(agree) + "/" + std::to_string(ok);
  if (under || over) {
    out += " (" + std::to_string(under) + " stones uncounted, " + std::to_string(over) +
           " counted not held)";
  }
  return out;
}

// The scenarios the trials of `experiment` ran, comma-separated.
std::string Scenarios(const std::vector<TrialResult>& results, const std::string& experiment) {
  std::string out;
  for (const TrialResult& r : results) {
    if (r.experiment != experiment || r.scenario.empty()) continue;
    if (("," + out + ",").find("," + r.scenario + ",") == std::string::npos) {
      out += (out.empty() ? "" : ",") + r.scenario;
    }
  }
  return out.empty() ? "–" : out;
}

// The sentence under an experiment's heading that names its seeds and what they may be used for.
std::string SeedsSentence(const std::vector<TrialResult>& results, const std::string& experiment) {
  std::string out = "Seeds: " + DescribeSeeds(results, experiment) + ".";
  bool tuning = false, validation = false;
  for (const TrialResult& r : results) {
    if (r.experiment != experiment) continue;
    tuning |= SeedSetOf(r.seed) == "tuning";
    validation |= SeedSetOf(r.seed) == "validation";
  }
  if (tuning) out += " The parameters were tuned on the tuning seeds: their figures are no claim.";
  if (!validation) out += " Claims come from the validation seeds (1001–1020), not run here.";
  return out + "\n\n";
}

void E1(const std::vector<GroupSummary>& groups, const std::vector<TrialResult>& results,
        std::ostringstream& out) {
  const GroupSummary* push = FindGroup(groups, "e1", "push");
  const GroupSummary* no_push = FindGroup(groups, "e1", "no_push");
  if (!push && !no_push) return;
  out << "## E1 collection (paper IV-B, Fig. 5)\n\n"
      << "Five stones poured into a pile (scenario of these trials: " << Scenarios(results, "e1")
      << "); the robot collects until the workspace is empty, the action budget is spent or "
         "nothing more can be done. Stones collected: mean [95 % CI, Student t] (min–max). Grasps "
         "and pushes per trial: mean (coefficient of variation, min–max).\n\n"
      << SeedsSentence(results, "e1");
  const auto cell = [](const GroupSummary* g, auto f) { return g ? f(*g) : std::string("–"); };
  out << Header({"metric", "paper, push", "measured, push", "paper, no push", "measured, no push"});
  out << Row({"trials", "5", cell(push, Count), "–", cell(no_push, Count)});
  out << Row({"all stones collected", "5/5 (100 %)", cell(push, Completed), "–",
              cell(no_push, Completed)});
  out << Row({"stones collected", "5 (5–5)",
              cell(push, [](auto& g) { return StonesCell(g.stones_collected); }), "1.4",
              cell(no_push, [](auto& g) { return StonesCell(g.stones_collected); })});
  out << Row({"grasps per trial", "11 (CV 42 %, 6–18)",
              cell(push, [](auto& g) { return MeanCvMinMax(g.grasps); }), "–",
              cell(no_push, [](auto& g) { return MeanCvMinMax(g.grasps); })});
  out << Row({"pushes per trial", "1.6 (CV 122 %, 1–4)",
              cell(push, [](auto& g) { return MeanCvMinMax(g.pushes); }), "0",
              cell(no_push, [](auto& g) { return MeanCvMinMax(g.pushes); })});
  const auto rates = [&](const char* name, auto f) {
    out << Row({name, "–", cell(push, f), "–", cell(no_push, f)});
  };
  out << Row({"robot's count = container's (trials)", "–",
              cell(push, [&](auto& g) { return CountAgrees(results, g); }), "–",
              cell(no_push, [&](auto& g) { return CountAgrees(results, g); })});
  rates("grasp success rate", [](auto& g) { return Percent(g.grasp_success_rate); });
  rates("action efficiency (stones / actions)",
        [](auto& g) { return Fixed(g.action_efficiency, 2); });
  out << Row({"planning time per action, ms", "4200 (Atom E3845)",
              cell(push, [](auto& g) { return MeanCi(g.planning_ms_per_action, 1); }), "–",
              cell(no_push, [](auto& g) { return MeanCi(g.planning_ms_per_action, 1); })});
  rates("simulated time per trial, s", [](auto& g) { return MeanCi(g.sim_time_s, 1); });
  rates("wall time per trial, s", [](auto& g) { return MeanCi(g.wall_time_s, 1); });
  out << "\n";
}

void E2(const std::vector<GroupSummary>& groups, const std::vector<TrialResult>& results,
        std::ostringstream& out) {
  static const std::map<std::string, std::string> kPaper = {
      {"near", "succeeds reliably"},
      {"far", "fails (the boulder occludes the stone)"},
      {"line", "fails (every push intersects the boulder)"}};
  bool any = false;
  for (const auto& [v, _] : kPaper) any |= FindGroup(groups, "e2", v) != nullptr;
  if (!any) return;
  out << "## E2 boulder (paper IV-B, Fig. 6)\n\n"
      << "A stone beside a boulder too heavy to push. Success: the stone is in the container. "
         "Border push used / marked too heavy: share of trials (mean count per trial).\n\n"
      << SeedsSentence(results, "e2");
  out << Header({"side", "paper", "trials", "success", "pushes per trial", "border push used",
                 "marked too heavy", "grasps per trial"});
  for (const char* v : {"near", "far", "line"}) {
    const GroupSummary* g = FindGroup(groups, "e2", v);
    if (!g) continue;
    out << Row({v, kPaper.at(v), Count(*g), Completed(*g), MeanCvMinMax(g->pushes),
                Percent(g->border_push_rate) + " (" + Fixed(g->border_pushes.mean, 1) + ")",
                Percent(g->too_heavy_rate) + " (" + Fixed(g->too_heavy.mean, 1) + ")",
                MeanCvMinMax(g->grasps)});
  }
  out << "\n";
}

void Ablations(const std::vector<GroupSummary>& groups, const std::vector<TrialResult>& results,
               std::ostringstream& out) {
  static const std::map<std::string, std::string> kWhat = {
      {"no_trim", "no point-cloud trimming (grasp.trim_fraction: 0)"},
      {"no_filter", "no temporal filter (filter.kappa: 1, filter.l_min: 1)"},
      {"no_failure_memory", "no failure memory (pipeline.failure_memory: false)"},
      {"no_border_push", "no border push (pipeline.border_push: false)"},
      {"no_look", "no closer look (pipeline.look.enabled: false)"},
      {"no_turn",
       "the hand as hypothesised, not turned toward the centre "
       "(pipeline.selection.close_toward_centre: false)"}};
  bool any = false;
  for (const auto& [v, _] : kWhat) any |= FindGroup(groups, "ablations", v) != nullptr;
  if (!any) return;
  const GroupSummary* full = FindGroup(groups, "e1", "push");
  out << "## Ablations on E1\n\n"
      << "Each against the full system (E1 with pushing, the same seeds). Stones collected: "
         "mean [95 % CI]; Δ: difference of the means to the full system.\n\n"
      << SeedsSentence(results, "ablations");
  out << Header({"variant", "trials", "all collected", "stones collected", "Δ stones",
                 "grasps per trial", "pushes per trial", "grasp success", "action efficiency"});
  const auto row = [&](const std::string& name, const GroupSummary& g) {
    const double delta = full ? g.stones_collected.mean - full->stones_collected.mean : kNaN;
    out << Row({name, Count(g), Completed(g), StonesCell(g.stones_collected),
                &g == full ? std::string("–") : Fixed(delta, 2), MeanCvMinMax(g.grasps),
                MeanCvMinMax(g.pushes), Percent(g.grasp_success_rate),
                Fixed(g.action_efficiency, 2)});
  };
  if (full) row("full system", *full);
  for (const char* v :
       {"no_trim", "no_filter", "no_failure_memory", "no_border_push", "no_look", "no_turn"}) {
    if (const GroupSummary* g = FindGroup(groups, "ablations", v)) row(kWhat.at(v), *g);
  }
  out << "\n";
}

// The faults experiment: per fault class, against the same seeds without faults (`none`).
void Faults(const std::vector<GroupSummary>& groups, const std::vector<TrialResult>& results,
            std::ostringstream& out) {
  static const char* const kClasses[] = {"none", "depth_dropout", "ft",         "odometry",
                                         "slip", "servo_timeout", "base_short", "all"};
  bool any = false;
  for (const char* v : kClasses) any |= FindGroup(groups, "faults", v) != nullptr;
  if (!any) return;
  const GroupSummary* none = FindGroup(groups, "faults", "none");
  out << "## Faults injected into the simulated robot\n\n"
      << "Scenario " << Scenarios(results, "faults")
      << "; each fault class (`pushgrasp run --faults <class>`, config/faults/<class>.yaml) "
         "against the same seeds without faults (none). Completed: trials that ran to a stop "
         "reason and wrote their summary. Stones collected (simulation truth): mean [95 % CI]; "
         "Δ: difference of the means to none. Counted > held: trials whose robot counted more "
         "stones than the container holds. Lost from the container: stones that left it.\n\n"
      << SeedsSentence(results, "faults");
  out << Header({"faults", "trials", "completed", "all collected", "stones collected", "Δ stones",
                 "counted > held", "lost from the container", "lost elsewhere",
                 "faults injected per trial", "stop reasons"});
  for (const char* v : kClasses) {
    const GroupSummary* g = FindGroup(groups, "faults", v);
    if (!g) continue;
    int over = 0, lost_container = 0, lost_other = 0, injected = 0, ok = 0;
    std::map<std::string, int> stops;
    for (const TrialResult& r : results) {
      if (r.experiment != "faults" || r.variant != v || !r.ok) continue;
      ++ok;
      over += r.stones_sensed > r.stones_collected;
      lost_container += r.stones_lost_container;
      lost_other += r.stones_lost - r.stones_lost_container;
      injected += r.faults_injected;
      ++stops[r.stop_reason];
    }
    std::string stop_list;
    for (const auto& [reason, n] : stops) {
      stop_list += (stop_list.empty() ? "" : ", ") + reason + " " + std::to_string(n);
    }
    const double delta = none ? g->stones_collected.mean - none->stones_collected.mean : kNaN;
    out << Row({v, Count(*g), std::to_string(ok) + "/" + std::to_string(g->trials), Completed(*g),
                StonesCell(g->stones_collected), g == none ? std::string("–") : Fixed(delta, 2),
                std::to_string(over), std::to_string(lost_container), std::to_string(lost_other),
                ok ? Fixed(static_cast<double>(injected) / ok, 1) : std::string("–"),
                stop_list.empty() ? std::string("–") : stop_list});
  }
  out << "\n";
}

// The field experiment (issue 19): a bed larger than one view. The target counts the stones not
// beside a boulder (the E2 cases are not the point here).
void Field(const std::vector<TrialResult>& results, std::ostringstream& out) {
  std::vector<const TrialResult*> trials;
  for (const TrialResult& r : results)
    if (r.experiment == "field") trials.push_back(&r);
  if (trials.empty()) return;
  out << "## Field: a site larger than one view\n\n"
      << "Scenario " << Scenarios(results, "field")
      << ": a 2.4 m x 1.2 m bed, the robot starting at one end; computed scan views, base "
         "relocation. Free stones: stones not beside a boulder at the start (simulation truth), "
         "collected of those; beside: the same for the stones beside a boulder. Per trial: mean "
         "[95 % CI] over the trials that ran.\n\n";
  std::vector<double> free_rate, relocations, metres, driving, views, scans, actions, sim, wall;
  int free_total = 0, free_collected = 0, beside_total = 0, beside_collected = 0, failed = 0;
  for (const TrialResult* r : trials) {
    if (!r->ok) {
      ++failed;
      continue;
    }
    const int free = r->stones_total - r->stones_beside_boulder;
    const int got = r->stones_collected - r->beside_boulder_collected;
    free_total += free;
    free_collected += got;
    beside_total += r->stones_beside_boulder;
    beside_collected += r->beside_boulder_collected;
    if (free > 0) free_rate.push_back(static_cast<double>(got) / free);
    relocations.push_back(r->relocations);
    metres.push_back(r->metres_driven);
    driving.push_back(r->driving_s);
    views.push_back(r->views);
    scans.push_back(r->scans);
    actions.push_back(r->actions);
    sim.push_back(r->sim_time_s);
    wall.push_back(r->wall_time_s);
  }
  const auto ci = [](const std::vector<double>& v, int digits) {
    return v.empty() ? std::string("–") : MeanCi(Describe(v), digits);
  };
  const std::string trial_count =
      std::to_string(trials.size()) + (failed ? " (" + std::to_string(failed) + " failed)" : "");
  const double rate = free_total ? static_cast<double>(free_collected) / free_total : kNaN;
  out << Header({"trials", "free stones collected", "per trial", "beside a boulder collected",
                 "actions", "relocations", "metres driven", "driving s", "views", "scans", "sim s",
                 "wall s"});
  out << Row({trial_count,
              std::to_string(free_collected) + "/" + std::to_string(free_total) + " (" +
                  Percent(rate) + ")",
              ci(free_rate, 3),
              std::to_string(beside_collected) + "/" + std::to_string(beside_total), ci(actions, 1),
              ci(relocations, 1), ci(metres, 2), ci(driving, 1), ci(views, 1), ci(scans, 1),
              ci(sim, 0), ci(wall, 0)});
  out << "\n";
  out << Header({"trial", "free stones", "beside", "actions", "relocations", "metres", "views",
                 "scans", "looks", "stop", "sim s", "wall s"});
  for (const TrialResult* r : trials) {
    if (!r->ok) {
      std::vector<std::string> cells(12, "–");
      cells[0] = r->id;
      cells[9] = "failed: " + r->reason;
      out << Row(cells);
      continue;
    }
    out << Row({r->id,
                std::to_string(r->stones_collected - r->beside_boulder_collected) + "/" +
                    std::to_string(r->stones_total - r->stones_beside_boulder),
                std::to_string(r->beside_boulder_collected) + "/" +
                    std::to_string(r->stones_beside_boulder),
                std::to_string(r->actions), std::to_string(r->relocations),
                Fixed(r->metres_driven, 2), std::to_string(r->views), std::to_string(r->scans),
                std::to_string(r->looks), r->stop_reason, Fixed(r->sim_time_s, 1),
                Fixed(r->wall_time_s, 1)});
  }
  out << "\n";
}

void E3(const ReportInput& in, const std::vector<GroupSummary>& groups, std::ostringstream& out) {
  if (in.timing.empty()) return;
  // Paper, Table I (PC: i7-7700; PITX: Atom E3845), ms per grasp hypothesis.
  struct Paper {
    const char* total;
    const char* outlier;
    const char* generate;
  };
  static const std::map<std::string, Paper> kPc = {{"A", {"3.00", "1.72", "1.28"}},
                                                   {"S_H", {"3.49", "2.05", "1.45"}},
                                                   {"S_M", {"2.25", "0.66", "1.59"}},
                                                   {"S_L", {"2.50", "0.60", "1.90"}}};
  out << "## E3 computation (paper IV-C, Table I)\n\n"
      << "One simulated scene of ten graspable stones, " << in.bench_frames
      << " noisy frames per camera (`pushgrasp bench`), S1 + S2 single-threaded. Per frame: median "
         "milliseconds; per hypothesis: median over the frames of (S1 + S2) / hypotheses, split "
         "into outlier removal and generate + filter (plane, clustering, boxes, hypotheses) in "
         "the proportion of the per-frame stage times. Machine: "
      << (in.machine.empty() ? "unknown" : in.machine) << ".\n\n";
  out << Header({"camera", "backend", "resolution", "hypotheses", "frame: outlier",
                 "frame: generate + filter", "frame: total", "per hyp.: outlier",
                 "per hyp.: generate + filter", "per hyp.: total",
                 "paper PC per hyp.: total "
                 "(outlier / gen. + filter)"});
  for (const TimingRow& t : in.timing) {
    const auto it = kPc.find(t.camera);
    std::string paper = "–";
    if (it != kPc.end()) {
      paper = std::string(it->second.total) + " (" + it->second.outlier + " / " +
              it->second.generate + ")";
      if (t.camera == "S_M") paper += "; PITX 8.81 (3.03 / 5.78)";
    }
    out << Row(
        {t.camera, t.backend, std::to_string(t.width) + "x" + std::to_string(t.height),
         std::to_string(t.hypotheses), Fixed(t.outlier_ms, 3), Fixed(t.generate_filter_ms(), 3),
         Fixed(t.total_ms, 3), Fixed(t.per_hypothesis_outlier_ms(), 4),
         Fixed(t.per_hypothesis_generate_filter_ms(), 4), Fixed(t.per_hypothesis_ms, 4), paper});
  }
  out << "\n";
  out << "Decision time per decision of the E1 trials, wall clock on this machine: action "
         "selection = theta' and theta_exec (failure memory, IK for every hypothesis, base "
         "placement), per action; grasp selection = the choice among theta_exec, per grasp (the "
         "joint-limit distances come with the action selection's IK); push generation = S5's "
         "planning, per push. Paper, on the Atom: 1.6 s, 3.5 s and 1.6 s, \"an average of 4.2 s\" "
         "for the next action.\n\n";
  out << Header({"trials", "part", "ms: mean [95 % CI] over trials", "min", "max", "paper, ms"});
  bool any = false;
  for (const char* v : {"push", "no_push"}) {
    const GroupSummary* g = FindGroup(groups, "e1", v);
    if (!g || g->planning_ms_per_action.n == 0) continue;
    any = true;
    const std::string trials =
        std::string("E1 ") + v + " (" + std::to_string(g->planning_ms_per_action.n) + ")";
    const std::pair<const char*, const Stat*> parts[] = {
        {"action selection", &g->action_selection_ms},
        {"grasp selection", &g->grasp_selection_ms},
        {"push generation", &g->push_generation_ms},
        {"whole decision (planning per action)", &g->planning_ms_per_action}};
    const char* paper[] = {"1600", "3500", "1600", "4200"};
    for (std::size_t k = 0; k < 4; ++k) {
      const Stat& st = *parts[k].second;
      out << Row(
          {trials, parts[k].first, MeanCi(st, 3), Fixed(st.min, 3), Fixed(st.max, 3), paper[k]});
    }
  }
  if (!any) out << Row({"(no E1 trials in this eval)", "–", "–", "–", "–", "4200"});
  out << "\n";
}

}  // namespace

std::string Fixed(double value, int digits) {
  if (std::isnan(value)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string MeanCi(const Stat& s, int digits) {
  if (s.n == 0) return "–";
  if (std::isnan(s.ci_low)) return Fixed(s.mean, digits);
  return Fixed(s.mean, digits) + " [" + Fixed(s.ci_low, digits) + ", " + Fixed(s.ci_high, digits) +
         "]";
}

std::string Percent(double rate) {
  if (std::isnan(rate)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100.0 * rate);
  return buf;
}

std::string DescribeSeeds(const std::vector<TrialResult>& results, const std::string& experiment) {
  std::map<std::string, std::set<std::uint64_t>> by_set;
  for (const TrialResult& r : results) {
    if (experiment.empty() || r.experiment == experiment) by_set[SeedSetOf(r.seed)].insert(r.seed);
  }
  std::string out;
  for (const char* name : {"tuning", "validation", "other"}) {
    const auto it = by_set.find(name);
    if (it == by_set.end()) continue;
    std::string ranges;
    for (auto s = it->second.begin(); s != it->second.end();) {
      auto e = s;
      while (std::next(e) != it->second.end() && *std::next(e) == *e + 1) ++e;
      ranges += (ranges.empty() ? "" : ", ") + std::to_string(*s) +
                (e == s ? "" : "–" + std::to_string(*e));
      s = std::next(e);
    }
    if (!out.empty()) out += " and ";
    out += std::string(it->first == "other" ? "seeds " : it->first + " seeds ") + ranges +
           (it->first == "other" ? " (neither set)" : "");
  }
  return out.empty() ? "–" : out;
}

std::vector<TimingRow> TimingRowsFromBench(const json& bench, const std::string& source) {
  const json& cameras = Field(bench, "cameras", source);
  if (!cameras.is_array()) throw std::invalid_argument(source + ": 'cameras' is not a list");
  std::vector<TimingRow> rows;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const json& c = cameras[i];
    const std::string where = source + ": cameras[" + std::to_string(i) + "]";
    const json& name = Field(c, "camera", where);
    if (!name.is_string()) throw std::invalid_argument(where + ": 'camera' is not a string");
    for (const char* backend : {"organized", "pcl"}) {
      const std::string w = where + "." + backend;
      const json& b = Field(c, backend, where);
      TimingRow t;
      t.camera = name.get<std::string>();
      t.backend = backend;
      t.width = static_cast<int>(Number(c, "width", where));
      t.height = static_cast<int>(Number(c, "height", where));
      t.frames = static_cast<int>(Number(c, "frames", where));
      t.hypotheses = static_cast<int>(Number(b, "hypotheses", w));
      t.outlier_ms = Number(b, "outlier_ms", w);
      t.total_ms = Number(b, "s1s2_cpu_ms", w);
      t.per_hypothesis_ms = Number(b, "per_hypothesis_ms", w);
      rows.push_back(t);
    }
  }
  return rows;
}

std::string RenderReport(const ReportInput& in) {
  const std::vector<GroupSummary> groups = Aggregate(in.results);
  std::ostringstream out;
  out << "# pushgrasp eval report\n\n";
  out << "- machine: " << (in.machine.empty() ? "unknown" : in.machine) << "\n";
  if (!in.version.empty()) out << "- code version: " << in.version << "\n";
  int failed = 0;
  for (const TrialResult& r : in.results) failed += !r.ok;
  out << "- trials: " << in.results.size() << " (" << failed << " failed)\n";
  out << "- seeds: " << DescribeSeeds(in.results, "")
      << " (seed sets: tuning 1–20, validation 1001–1020; docs/RESULTS.md)\n";
  if (!in.commands.empty()) {
    out << "\nCommands:\n\n```sh\n";
    for (const std::string& c : in.commands) out << c << "\n";
    out << "```\n";
  }
  out << "\n";
  E1(groups, in.results, out);
  E2(groups, in.results, out);
  Ablations(groups, in.results, out);
  Faults(groups, in.results, out);
  Field(in.results, out);
  E3(in, groups, out);
  out << in.failure_tables;
  if (!in.plots.empty()) {
    out << "## Plots\n\n";
    for (const std::string& p : in.plots) out << "![" << p << "](" << p << ")\n\n";
  }
  if (!in.results.empty()) {
    out << "## Every trial\n\n";
    const std::vector<std::string> header = {
        "trial",         "status",          "stones (robot's count)",
        "lost",          "grasps (failed)", "pushes (segments too heavy)",
        "border pushes", "actions",         "stop",
        "sim s",         "wall s",          "planning ms/action"};
    out << Header(header);
    for (const TrialResult& r : in.results) {
      if (!r.ok) {
        std::vector<std::string> cells(header.size(), "–");
        cells[0] = r.id;
        cells[1] = "failed: " + r.reason;
        out << Row(cells);
        continue;
      }
      out << Row({r.id, "ok",
                  std::to_string(r.stones_collected) + "/" + std::to_string(r.stones_total) + " (" +
                      std::to_string(r.stones_sensed) + ")",
                  std::to_string(r.stones_lost),
                  std::to_string(r.grasps) + " (" + std::to_string(r.grasp_failures) + ")",
                  std::to_string(r.pushes) + " (" + std::to_string(r.too_heavy) + ")",
                  std::to_string(r.border_pushes), std::to_string(r.actions), r.stop_reason,
                  Fixed(r.sim_time_s, 1), Fixed(r.wall_time_s, 1),
                  Fixed(r.planning_ms_per_action, 2)});
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace pushgrasp::eval
