#pragma once
// The sweeping grasp's recorded teach-in trajectory (paper III-D): from the contact pose, the hand
// retracts/advances along its approach axis, rotates its wrist about the grasp frame's y axis and
// closes its fingers, coordinated in time. The default is compiled in (DefaultSweepTrajectory);
// data/teach_in/sweep_grasp.yaml holds the same samples and can be edited and loaded instead
// (`--teach-in FILE` of `pushgrasp run`, `sim skill` and `sim grasp-survey`):
//
//   # t_s  wrist_rotation_rad  hand_distance_m  closure
//   samples:
//     - [0.0, 0.0, 0.0, 0.0]
//     - [0.6, 0.05, -0.004, 0.6]
//
// hand_distance_m is the tool origin's offset from the contact pose along -z_G (positive: back,
// away from the gravel); closure is the hand command in [0, 1].

#include <filesystem>
#include <string>
#include <vector>

namespace pushgrasp::robot {

struct SweepTrajectory {
  std::vector<double> t_s;  ///< strictly increasing, first 0
  std::vector<double> wrist_rotation_rad;
  std::vector<double> hand_distance_m;
  std::vector<double> closure;  ///< in [0, 1]

  /// Throws std::invalid_argument naming the field (sizes, ordering, ranges).
  void Validate() const;
  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back(); }
  /// Linear interpolation at time t (clamped to the ends): {rotation, distance, closure}.
  void Sample(double t, double* rotation_rad, double* distance_m, double* closure_out) const;
};

SweepTrajectory DefaultSweepTrajectory();
/// Parses the YAML form above. Throws std::invalid_argument naming the source and the sample.
SweepTrajectory ParseSweepTrajectory(const std::string& yaml_text, const std::string& source_name);
SweepTrajectory LoadSweepTrajectory(const std::filesystem::path& path);

}  // namespace pushgrasp::robot
