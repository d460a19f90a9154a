#include "pushgrasp/robot/teach_in.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"

namespace pushgrasp::robot {

void SweepTrajectory::Validate() const {
  const std::size_t n = t_s.size();
  if (n < 2) throw std::invalid_argument("SweepTrajectory.t_s: needs at least 2 samples");
  if (wrist_rotation_rad.size() != n || hand_distance_m.size() != n || closure.size() != n)
    throw std::invalid_argument("SweepTrajectory: every column needs as many samples as t_s");
  if (t_s[0] != 0.0) throw std::invalid_argument("SweepTrajectory.t_s: must start at 0");
  for (std::size_t i = 1; i < n; ++i)
    if (!(t_s[i] > t_s[i - 1]))
      throw std::invalid_argument("SweepTrajectory.t_s: must increase strictly");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(closure[i] >= 0.0 && closure[i] <= 1.0))
      throw std::invalid_argument("SweepTrajectory.closure: must be in [0, 1]");
    if (!(std::abs(wrist_rotation_rad[i]) <= 1.0))
      throw std::invalid_argument("SweepTrajectory.wrist_rotation_rad: must be in [-1, 1]");
    if (!(std::abs(hand_distance_m[i]) <= 0.1))
      throw std::invalid_argument("SweepTrajectory.hand_distance_m: must be in [-0.1, 0.1]");
  }
}

void SweepTrajectory::Sample(double t, double* rotation_rad, double* distance_m,
                             double* closure_out) const {
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  std::size_t i = 0, j = 0;
  double s = 0.0;
  if (it == t_s.end()) {
    i = j = t_s.size() - 1;
  } else if (it != t_s.begin()) {
    j = static_cast<std::size_t>(it - t_s.begin());
    i = j - 1;
    s = (t - t_s[i]) / (t_s[j] - t_s[i]);
  }
  *rotation_rad = wrist_rotation_rad[i] + s * (wrist_rotation_rad[j] - wrist_rotation_rad[i]);
  *distance_m = hand_distance_m[i] + s * (hand_distance_m[j] - hand_distance_m[i]);
  *closure_out = closure[i] + s * (closure[j] - closure[i]);
}

SweepTrajectory DefaultSweepTrajectory() {
  // Recorded by hand-guiding the simulated hand over stones of 3-8 cm: the fingertips first
  // scrape along the gravel under the stone while the hand presses them into it (up to 3.75 cm
  // past the contact: the gravel gives under the fingers), then the hand backs off as the fingers
  // wrap around it.
  SweepTrajectory s;
  s.t_s = {0.0, 0.3, 0.6, 0.8, 1.0};
  s.wrist_rotation_rad = {0.0, 0.0, 0.0, 0.0, 0.0};
  s.hand_distance_m = {0.0, -0.0125, -0.0375, -0.0375, -0.025};
  s.closure = {0.0, 0.3, 0.6, 0.85, 1.0};
  return s;
}

SweepTrajectory ParseSweepTrajectory(const std::string& yaml_text, const std::string& source_name) {
  SweepTrajectory s;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    const YAML::Node samples = root["samples"];
    if (!samples || !samples.IsSequence())
      throw std::invalid_argument(source_name + ": expected a 'samples' list");
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const YAML::Node row = samples[i];
      if (!row.IsSequence() || row.size() != 4)
        throw std::invalid_argument(source_name + ": samples[" + std::to_string(i) +
                                    "] must be [t_s, wrist_rotation_rad, hand_distance_m, "
                                    "closure]");
      s.t_s.push_back(row[0].as<double>());
      s.wrist_rotation_rad.push_back(row[1].as<double>());
      s.hand_distance_m.push_back(row[2].as<double>());
      s.closure.push_back(row[3].as<double>());
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source_name + ": " + e.what());
  }
  try {
    s.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": " + e.what());
  }
  return s;
}

SweepTrajectory LoadSweepTrajectory(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const IoError& e) {
    throw std::invalid_argument(e.what());
  }
  return ParseSweepTrajectory(text, path.string());
}

}  // namespace pushgrasp::robot
