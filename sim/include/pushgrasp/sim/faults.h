#pragma once
// Faults injected into the simulated robot (SimRobot applies them; `pushgrasp run --faults`):
// frames without depth, F/T bias drift and spikes, extra odometry drift, a held stone slipping
// out during the carry, a joint-space move that stops short (servo timeout), a base move that
// stops short. Data, not code: a YAML file (config/faults/*.yaml) or a preset of the same name.
// Every value defaults to "no fault"; the draws come from their own streams of FaultParams::seed
// mixed with the robot's seed, one stream per fault class (a class switched on does not change
// another's draws, nor the sensor noise).
//
//   seed: 1
//   depth_dropout: {probability: 0.05, max_burst_frames: 8}
//   ft: {bias_walk_N_per_sqrt_s: 0.1, spike_probability: 0.01, spike_N: 30}
//   odometry: {drift_per_m: 0.05, yaw_drift_rad_per_m: 0.025}
//   slip: {probability: 0.5, min_delay_s: 0.5, max_delay_s: 3.0, open_s: 0.3}
//   servo_timeout: {probability: 0.1, min_fraction: 0.3, max_fraction: 0.9}
//   base_short: {probability: 0.5, min_fraction: 0.2, max_fraction: 0.8}
//
// Unknown keys, wrong types and out-of-range values are FaultsError naming the file and key.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushgrasp::sim {

/// A faults file or value is malformed; the message names the file and the key.
class FaultsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Frames whose depth image holds no valid pixel (every value 0), alone or in bursts.
struct DepthDropoutFaults {
  /// Per captured frame outside a burst, the chance that a burst starts, in [0, 1].
  double probability = 0.0;
  /// A burst lasts a number of frames drawn uniformly in [1, max_burst_frames], >= 1.
  int max_burst_frames = 1;
  bool operator==(const DepthDropoutFaults&) const = default;
};

/// Both wrist force sensors (forces only; torques keep their default model).
struct FtFaults {
  /// The force bias walks randomly: per read, each axis changes by this times sqrt(seconds since
  /// the previous read) times a standard normal draw, N/sqrt(s), >= 0.
  double bias_walk_N_per_sqrt_s = 0.0;
  /// Per read, the chance that this one read carries a spike, in [0, 1] ...
  double spike_probability = 0.0;
  /// ... of this magnitude in a random direction, N, >= 0.
  double spike_N = 30.0;
  bool operator==(const FtFaults&) const = default;
};

/// Odometry error beyond SimRobotParams::odometry_drift (added to its standard deviations).
struct OdometryFaults {
  double drift_per_m = 0.0;          ///< extra position error std per metre travelled, >= 0
  double yaw_drift_rad_per_m = 0.0;  ///< extra heading error std per metre travelled, >= 0
  bool operator==(const OdometryFaults&) const = default;
};

/// The grip loosens while a stone is carried: the hand opens for open_s and closes again, so the
/// stone falls out and the fingers close on nothing.
struct SlipFaults {
  /// Per lift (a stone raised 15 cm above the gravel with the hand closed), the chance it slips,
  /// in [0, 1].
  double probability = 0.0;
  /// The slip comes after a delay drawn uniformly in [min_delay_s, max_delay_s] from the lift
  /// (if the hand is still closed then), 0 <= min_delay_s <= max_delay_s.
  double min_delay_s = 0.5;
  double max_delay_s = 3.0;
  double open_s = 0.3;  ///< how long the hand stays open, > 0
  bool operator==(const SlipFaults&) const = default;
};

/// A joint-space move (Arm::FollowJointTrajectory) whose setpoint stops advancing partway (the
/// controller times out): the arm ends short of the target. Streamed Cartesian motions (Servo
/// ticks) are not affected.
struct ServoTimeoutFaults {
  double probability = 0.0;  ///< per joint-space move, in [0, 1]
  /// The setpoint freezes after this fraction of the move's duration, drawn uniformly in
  /// [min_fraction, max_fraction], 0 <= min_fraction <= max_fraction <= 1.
  double min_fraction = 0.3;
  double max_fraction = 0.9;
  bool operator==(const ServoTimeoutFaults&) const = default;
};

/// A base move (MobileBase::MoveTo) that stops short: the base drives this fraction of the way
/// and MoveTo returns false (odometry still follows where it went).
struct BaseShortFaults {
  double probability = 0.0;  ///< per MoveTo, in [0, 1]
  /// Fraction of the way driven, drawn uniformly in [min_fraction, max_fraction],
  /// 0 <= min_fraction <= max_fraction < 1.
  double min_fraction = 0.2;
  double max_fraction = 0.8;
  bool operator==(const BaseShortFaults&) const = default;
};

struct FaultParams {
  /// Mixed with the robot's seed (SimRobotParams::seed): a faults file and a trial seed give the
  /// same faults at the same moments.
  std::uint64_t seed = 1;
  DepthDropoutFaults depth_dropout;
  FtFaults ft;
  OdometryFaults odometry;
  SlipFaults slip;
  ServoTimeoutFaults servo_timeout;
  BaseShortFaults base_short;
  /// Throws FaultsError naming the field.
  void Validate() const;
  /// True when some fault can happen.
  bool Any() const;
  bool operator==(const FaultParams&) const = default;
};

/// The fault classes with a preset each (none, depth_dropout, ft, odometry, slip, servo_timeout,
/// base_short) and "all" (every class at once).
std::vector<std::string> FaultPresetNames();
/// A preset's params; throws FaultsError for an unknown name.
FaultParams FaultPreset(const std::string& name);
/// Parses a faults YAML text; `source_name` prefixes every error. An empty text is no fault.
FaultParams ParseFaults(const std::string& yaml_text, const std::string& source_name);
/// Reads a faults file of at most kMaxTextFileBytes; FaultsError when it cannot be read.
FaultParams LoadFaultsFile(const std::filesystem::path& path);
/// A preset name, else a file.
FaultParams ResolveFaults(const std::string& preset_or_file);
/// Every value as YAML that ParseFaults reads back to the same params.
std::string FaultsToYaml(const FaultParams& params);

}  // namespace pushgrasp::sim
