#include "pushgrasp/eval/plan.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <string_view>

namespace pushgrasp::eval {
namespace {

// "all" is the paper's experiments, the first four.
constexpr std::array<std::string_view, 6> kExperiments = {"e1",        "e2",     "e3",
                                                          "ablations", "faults", "field"};
constexpr std::size_t kPaperExperiments = 4;

struct VariantSpec {
  std::string_view experiment;
  std::string_view variant;
  std::string_view scenario;
  bool no_push;
  std::string_view config_yaml;
  std::string_view faults;  ///< `run --faults` preset, or empty
};

// Every variant, in report order.
constexpr VariantSpec kVariants[] = {
    {"e1", "push", "pile", false, "", ""},
    {"e1", "no_push", "pile", true, "", ""},
    {"e2", "near", "boulder_near", false, "", ""},
    {"e2", "far", "boulder_far", false, "", ""},
    {"e2", "line", "boulder_line", false, "", ""},
    {"ablations", "no_trim", "pile", false, "grasp:\n  trim_fraction: 0\n", ""},
    // One frame: theta' is the newest frame's hypotheses; l_min 1 so a hypothesis alone survives.
    {"ablations", "no_filter", "pile", false, "filter:\n  kappa: 1\n  l_min: 1\n", ""},
    {"ablations", "no_failure_memory", "pile", false, "pipeline:\n  failure_memory: false\n", ""},
    {"ablations", "no_border_push", "pile", false, "pipeline:\n  border_push: false\n", ""},
    {"ablations", "no_look", "pile", false, "pipeline:\n  look:\n    enabled: false\n", ""},
    {"ablations", "no_turn", "pile", false,
     "pipeline:\n  selection:\n    close_toward_centre: false\n", ""},
    // Each fault class (sim/faults.h presets) against the same seeds without faults.
    {"faults", "none", "pile", false, "", ""},
    {"faults", "depth_dropout", "pile", false, "", "depth_dropout"},
    {"faults", "ft", "pile", false, "", "ft"},
    {"faults", "odometry", "pile", false, "", "odometry"},
    {"faults", "slip", "pile", false, "", "slip"},
    {"faults", "servo_timeout", "pile", false, "", "servo_timeout"},
    {"faults", "base_short", "pile", false, "", "base_short"},
    {"faults", "all", "pile", false, "", "all"},
    // A site larger than one view (issue 19): computed scan views, relocation.
    {"field", "push", "field", false, "", ""},
};

bool Needs(const char c) {
  return !(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
           c == '/' || c == ':' || c == '=' || c == ',' || c == '+');
}

}  // namespace

SeedSet ResolveSeedSet(const std::string& spec) {
  if (spec == "tuning") return {"tuning", kTuningFirstSeed, kSeedSetSize};
  if (spec == "validation") return {"validation", kValidationFirstSeed, kSeedSetSize};
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--seeds: '" + spec + "' " + why +
                                 " (known: tuning = 1-20, validation = 1001-1020, or A-B)");
  };
  const std::size_t dash = spec.find('-');
  if (dash == std::string::npos) throw bad("is not a seed set");
  const auto number = [&](std::string_view text) {
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
      throw bad("is not a seed set");
    }
    return v;
  };
  const std::uint64_t a = number(std::string_view(spec).substr(0, dash));
  const std::uint64_t b = number(std::string_view(spec).substr(dash + 1));
  if (b < a) throw bad("ends before it starts");
  if (b - a >= static_cast<std::uint64_t>(kMaxSeedRange)) {
    throw bad("holds more than " + std::to_string(kMaxSeedRange) + " seeds");
  }
  return {spec, a, static_cast<int>(b - a + 1)};
}

std::string SeedSetOf(std::uint64_t seed) {
  const auto in = [&](std::uint64_t first) { return seed >= first && seed - first < kSeedSetSize; };
  if (in(kTuningFirstSeed)) return "tuning";
  if (in(kValidationFirstSeed)) return "validation";
  return "other";
}

void PlanParams::Validate() const {
  ResolveExperiments(experiments);
  if (trials < 1) {
    throw std::invalid_argument("--trials must be >= 1, got " + std::to_string(trials));
  }
  if (max_actions < 0) {
    throw std::invalid_argument("--max-actions must be >= 1, got " + std::to_string(max_actions));
  }
  static const std::set<std::string> kCameras = {"A", "S_H", "S_M", "S_L"};
  if (!kCameras.count(camera)) {
    throw std::invalid_argument("--camera must be one of A, S_H, S_M, S_L, got '" + camera + "'");
  }
  if (backend != "organized" && backend != "pcl") {
    throw std::invalid_argument("--backend must be organized or pcl, got '" + backend + "'");
  }
}

std::vector<std::string> ResolveExperiments(const std::vector<std::string>& names) {
  if (names.empty()) throw std::invalid_argument("--experiment: none given");
  std::set<std::string_view> wanted;
  for (const std::string& n : names) {
    if (n == "all") {
      wanted.insert(kExperiments.begin(), kExperiments.begin() + kPaperExperiments);
    } else if (std::find(kExperiments.begin(), kExperiments.end(), n) != kExperiments.end()) {
      wanted.insert(n);
    } else {
      throw std::invalid_argument("--experiment: unknown experiment '" + n +
                                  "' (known: e1, e2, e3, ablations, faults, field, all)");
    }
  }
  std::vector<std::string> out;
  for (std::string_view e : kExperiments) {
    if (wanted.count(e)) out.emplace_back(e);
  }
  return out;
}

std::string TrialId(const std::string& experiment, const std::string& variant, std::uint64_t seed) {
  char s[32];
  std::snprintf(s, sizeof s, "s%03llu", static_cast<unsigned long long>(seed));
  return experiment + "-" + variant + "-" + s;
}

ParsedTrialId ParseTrialId(const std::string& id) {
  const std::size_t a = id.find('-'), b = id.rfind('-');
  const auto bad = [&] {
    return std::invalid_argument("trial id '" + id +
                                 "' is not <experiment>-<variant>-s<seed> (e1-push-s001)");
  };
  if (a == std::string::npos || a == 0 || b == a || b + 2 >= id.size() || id[b + 1] != 's') {
    throw bad();
  }
  ParsedTrialId p;
  p.experiment = id.substr(0, a);
  p.variant = id.substr(a + 1, b - a - 1);
  const std::string digits = id.substr(b + 2);
  if (digits.empty() || digits.size() > 19 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw bad();
  }
  p.seed = std::stoull(digits);
  return p;
}

int VariantRank(const std::string& experiment, const std::string& variant) {
  int rank = 0;
  for (const VariantSpec& v : kVariants) {
    if (v.experiment == experiment && v.variant == variant) return rank;
    ++rank;
  }
  return rank;
}

Plan MakePlan(const PlanParams& params) {
  params.Validate();
  const std::vector<std::string> experiments = ResolveExperiments(params.experiments);
  const auto has = [&](std::string_view e) {
    return std::find(experiments.begin(), experiments.end(), e) != experiments.end();
  };
  Plan plan;
  plan.bench = has("e3");
  for (const VariantSpec& v : kVariants) {
    // The ablations' full system is E1's `push` variant.
    const bool wanted =
        has(v.experiment) || (v.experiment == "e1" && v.variant == "push" && has("ablations"));
    if (!wanted) continue;
    for (int i = 0; i < params.trials; ++i) {
      Trial t;
      t.experiment = v.experiment;
      t.variant = v.variant;
      t.scenario = v.scenario;
      t.seed = params.first_seed + static_cast<std::uint64_t>(i);
      t.id = TrialId(t.experiment, t.variant, t.seed);
      t.run_args = {"--scenario", t.scenario,    "--seed",    std::to_string(t.seed),
                    "--camera",   params.camera, "--backend", params.backend};
      if (v.no_push) t.run_args.push_back("--no-push");
      if (!v.faults.empty()) {
        t.run_args.push_back("--faults");
        t.run_args.push_back(std::string(v.faults));
      }
      if (params.max_actions > 0) {
        t.run_args.push_back("--max-actions");
        t.run_args.push_back(std::to_string(params.max_actions));
      }
      t.config_yaml = v.config_yaml;
      plan.trials.push_back(std::move(t));
    }
  }
  return plan;
}

std::vector<std::string> TrialArgv(const Trial& trial, const std::string& config_path,
                                   const std::string& trial_dir) {
  std::vector<std::string> argv = {"run"};
  argv.insert(argv.end(), trial.run_args.begin(), trial.run_args.end());
  if (!trial.config_yaml.empty()) {
    argv.push_back("--config");
    argv.push_back(config_path);
  }
  argv.push_back("--quiet");
  argv.push_back("--out");
  argv.push_back(trial_dir);
  return argv;
}

std::string ShellQuote(const std::string& word) {
  if (!word.empty() && std::none_of(word.begin(), word.end(), Needs)) return word;
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string JoinCommand(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += ShellQuote(w);
  }
  return out;
}

}  // namespace pushgrasp::eval
