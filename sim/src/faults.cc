#include "pushgrasp/sim/faults.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"
#include "yaml_reader.h"

namespace pushgrasp::sim {
namespace {

using Reader = YamlReader<FaultsError>;

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw FaultsError(std::string(field) + ": " + what);
}

// A probability, NaN refused.
void RequireProbability(double p, const char* field) {
  Require(p >= 0.0 && p <= 1.0, field, "must be in [0, 1]");
}

}  // namespace

void FaultParams::Validate() const {
  RequireProbability(depth_dropout.probability, "depth_dropout.probability");
  Require(depth_dropout.max_burst_frames >= 1, "depth_dropout.max_burst_frames", "must be >= 1");
  Require(ft.bias_walk_N_per_sqrt_s >= 0 && std::isfinite(ft.bias_walk_N_per_sqrt_s),
          "ft.bias_walk_N_per_sqrt_s", "must be finite and >= 0");
  RequireProbability(ft.spike_probability, "ft.spike_probability");
  Require(ft.spike_N >= 0 && std::isfinite(ft.spike_N), "ft.spike_N", "must be finite and >= 0");
  Require(odometry.drift_per_m >= 0 && odometry.drift_per_m <= 1, "odometry.drift_per_m",
          "must be in [0, 1]");
  Require(odometry.yaw_drift_rad_per_m >= 0 && odometry.yaw_drift_rad_per_m <= 1,
          "odometry.yaw_drift_rad_per_m", "must be in [0, 1]");
  RequireProbability(slip.probability, "slip.probability");
  Require(slip.min_delay_s >= 0 && slip.min_delay_s <= 60, "slip.min_delay_s",
          "must be in [0, 60]");
  Require(slip.max_delay_s >= slip.min_delay_s && slip.max_delay_s <= 60, "slip.max_delay_s",
          "must be in [min_delay_s, 60]");
  Require(slip.open_s > 0 && slip.open_s <= 10, "slip.open_s", "must be in (0, 10]");
  RequireProbability(servo_timeout.probability, "servo_timeout.probability");
  Require(servo_timeout.min_fraction >= 0 && servo_timeout.min_fraction <= 1,
          "servo_timeout.min_fraction", "must be in [0, 1]");
  Require(
      servo_timeout.max_fraction >= servo_timeout.min_fraction && servo_timeout.max_fraction <= 1,
      "servo_timeout.max_fraction", "must be in [min_fraction, 1]");
  RequireProbability(base_short.probability, "base_short.probability");
  Require(base_short.min_fraction >= 0 && base_short.min_fraction < 1, "base_short.min_fraction",
          "must be in [0, 1)");
  Require(base_short.max_fraction >= base_short.min_fraction && base_short.max_fraction < 1,
          "base_short.max_fraction", "must be in [min_fraction, 1)");
}

bool FaultParams::Any() const {
  return depth_dropout.probability > 0 || ft.bias_walk_N_per_sqrt_s > 0 ||
         (ft.spike_probability > 0 && ft.spike_N > 0) || odometry.drift_per_m > 0 ||
         odometry.yaw_drift_rad_per_m > 0 || slip.probability > 0 ||
         servo_timeout.probability > 0 || base_short.probability > 0;
}

std::vector<std::string> FaultPresetNames() {
  return {"none", "depth_dropout", "ft", "odometry", "slip", "servo_timeout", "base_short", "all"};
}

FaultParams FaultPreset(const std::string& name) {
  FaultParams p;
  const bool all = name == "all";
  bool known = all || name == "none";
  if (all || name == "depth_dropout") {
    p.depth_dropout.probability = 0.05;  // a burst every 20 frames, 1-8 frames long
    p.depth_dropout.max_burst_frames = 8;
    known = true;
  }
  if (all || name == "ft") {
    p.ft.bias_walk_N_per_sqrt_s = 0.1;  // ~1 N after 100 s
    p.ft.spike_probability = 0.01;
    p.ft.spike_N = 30.0;  // above the push's 25 N limit, 15 times the contact threshold
    known = true;
  }
  if (all || name == "odometry") {
    p.odometry.drift_per_m = 0.05;  // five times the default
    p.odometry.yaw_drift_rad_per_m = 0.025;
    known = true;
  }
  if (all || name == "slip") {
    p.slip.probability = 0.5;
    known = true;
  }
  if (all || name == "servo_timeout") {
    p.servo_timeout.probability = 0.1;
    known = true;
  }
  if (all || name == "base_short") {
    p.base_short.probability = 0.5;
    known = true;
  }
  if (!known) {
    std::string list;
    for (const std::string& n : FaultPresetNames()) list += (list.empty() ? "" : ", ") + n;
    throw FaultsError("unknown faults preset '" + name + "' (presets: " + list +
                      "; or a .yaml file)");
  }
  return p;
}

FaultParams ParseFaults(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw FaultsError(source_name + ": YAML syntax error at line " +
                      std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  FaultParams p;
  if (!root || root.IsNull()) return p;
  const Reader r(root, "", source_name);
  r.Keys({"seed", "depth_dropout", "ft", "odometry", "slip", "servo_timeout", "base_short"});
  r.Get("seed", &p.seed);
  if (r.Has("depth_dropout")) {
    const Reader s = r.Child("depth_dropout");
    s.Keys({"probability", "max_burst_frames"});
    s.Get("probability", &p.depth_dropout.probability);
    s.Get("max_burst_frames", &p.depth_dropout.max_burst_frames);
  }
  if (r.Has("ft")) {
    const Reader s = r.Child("ft");
    s.Keys({"bias_walk_N_per_sqrt_s", "spike_probability", "spike_N"});
    s.Get("bias_walk_N_per_sqrt_s", &p.ft.bias_walk_N_per_sqrt_s);
    s.Get("spike_probability", &p.ft.spike_probability);
    s.Get("spike_N", &p.ft.spike_N);
  }
  if (r.Has("odometry")) {
    const Reader s = r.Child("odometry");
    s.Keys({"drift_per_m", "yaw_drift_rad_per_m"});
    s.Get("drift_per_m", &p.odometry.drift_per_m);
    s.Get("yaw_drift_rad_per_m", &p.odometry.yaw_drift_rad_per_m);
  }
  if (r.Has("slip")) {
    const Reader s = r.Child("slip");
    s.Keys({"probability", "min_delay_s", "max_delay_s", "open_s"});
    s.Get("probability", &p.slip.probability);
    s.Get("min_delay_s", &p.slip.min_delay_s);
    s.Get("max_delay_s", &p.slip.max_delay_s);
    s.Get("open_s", &p.slip.open_s);
  }
  if (r.Has("servo_timeout")) {
    const Reader s = r.Child("servo_timeout");
    s.Keys({"probability", "min_fraction", "max_fraction"});
    s.Get("probability", &p.servo_timeout.probability);
    s.Get("min_fraction", &p.servo_timeout.min_fraction);
    s.Get("max_fraction", &p.servo_timeout.max_fraction);
  }
  if (r.Has("base_short")) {
    const Reader s = r.Child("base_short");
    s.Keys({"probability", "min_fraction", "max_fraction"});
    s.Get("probability", &p.base_short.probability);
    s.Get("min_fraction", &p.base_short.min_fraction);
    s.Get("max_fraction", &p.base_short.max_fraction);
  }
  try {
    p.Validate();
  } catch (const FaultsError& e) {
    throw FaultsError(source_name + ": " + e.what());
  }
  return p;
}

FaultParams LoadFaultsFile(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const IoError& e) {
    throw FaultsError(std::string("cannot open the faults file: ") + e.what());
  }
  return ParseFaults(text, path.string());
}

FaultParams ResolveFaults(const std::string& s) {
  for (const std::string& n : FaultPresetNames()) {
    if (n == s) return FaultPreset(s);
  }
  return LoadFaultsFile(s);
}

std::string FaultsToYaml(const FaultParams& p) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  const auto key = [&](const char* k) -> YAML::Emitter& {
    return y << YAML::Key << k << YAML::Value;
  };
  y << YAML::BeginMap;
  key("seed") << p.seed;
  key("depth_dropout") << YAML::BeginMap;
  key("probability") << p.depth_dropout.probability;
  key("max_burst_frames") << p.depth_dropout.max_burst_frames;
  y << YAML::EndMap;
  key("ft") << YAML::BeginMap;
  key("bias_walk_N_per_sqrt_s") << p.ft.bias_walk_N_per_sqrt_s;
  key("spike_probability") << p.ft.spike_probability;
  key("spike_N") << p.ft.spike_N;
  y << YAML::EndMap;
  key("odometry") << YAML::BeginMap;
  key("drift_per_m") << p.odometry.drift_per_m;
  key("yaw_drift_rad_per_m") << p.odometry.yaw_drift_rad_per_m;
  y << YAML::EndMap;
  key("slip") << YAML::BeginMap;
  key("probability") << p.slip.probability;
  key("min_delay_s") << p.slip.min_delay_s;
  key("max_delay_s") << p.slip.max_delay_s;
  key("open_s") << p.slip.open_s;
  y << YAML::EndMap;
  key("servo_timeout") << YAML::BeginMap;
  key("probability") << p.servo_timeout.probability;
  key("min_fraction") << p.servo_timeout.min_fraction;
  key("max_fraction") << p.servo_timeout.max_fraction;
  y << YAML::EndMap;
  key("base_short") << YAML::BeginMap;
  key("probability") << p.base_short.probability;
  key("min_fraction") << p.base_short.min_fraction;
  key("max_fraction") << p.base_short.max_fraction;
  y << YAML::EndMap << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

}  // namespace pushgrasp::sim
