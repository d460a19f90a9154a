#pragma once
// A robot as data (issue 19): what the collection loop needs to know about a robot beyond its
// interfaces (robot/interfaces.h), read from a YAML file (config/robots/armar6_sim.yaml is the
// simulated ARMAR-6 and the built-in default). Poses are in the base frame B (x forward, z up,
// on the floor); tool poses point the tool down (z_T = -z_B) with x_T along `x_axis`.
//
//   name: armar6_sim
//   arms: {hand: right, rod: left}
//   safe_pose:                         # robot::SafePoseParams of each arm
//     q_safe: [0, -1.7, 0, -2.4, 0, 0, 0]
//     duration_s: 1.0
//     ik_seed: [0, -0.5, 0, 2.0, 0, 0.5, 0]
//     ready_hand: {position_m: [0.55, -0.25, 1.05], x_axis: [0, 1, 0]}
//     ready_rod: {position_m: [0.55, 0.25, 1.05], x_axis: [1, 0, 0]}
//   carry_path: [{position_m: [0.45, -0.55, 1.0], x_axis: [1, 0, 0]}, ...]
//   camera: {pan_tilt_m: [0.1, 0, 1.6], pan_rad: [-1.5, 1.5], tilt_rad: [-0.5, 1.4]}
//   reach_m: 1.0
//   reach_width_m: 0.8
//   base: {standoff_m: 0.45, advance_m: 0.05, strip_depth_m: 0.45, side_margin_m: 0.05,
//          step_m: 0.05, min_limit_distance: 0.02, speed_mps: 0.25}
//
// Unknown keys, wrong types and out-of-range values are RobotProfileError naming the file and key.

#include <Eigen/Geometry>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/core/perception/workspace.h"
#include "pushgrasp/core/scan/scan_views.h"
#include "pushgrasp/core/types.h"
#include "pushgrasp/robot/interfaces.h"
#include "pushgrasp/robot/kinematics.h"
#include "pushgrasp/robot/skills.h"

namespace pushgrasp::sim {

class RobotProfileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A tool pose in B pointing down: position and the direction of x_T (its horizontal part).
struct DownToolPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();  ///< horizontal part nonzero
  bool operator==(const DownToolPose&) const = default;
  /// X_BT (robot::RodPose).
  Eigen::Isometry3d Pose() const;
};

struct SafePoseProfile {
  std::vector<double> q_safe = {0.0, -1.7, 0.0, -2.4, 0.0, 0.0, 0.0};  ///< both arms, rad
  double duration_s = 1.0;  ///< per leg (ready, safe), > 0
  std::vector<double> ik_seed = {0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0};  ///< for the ready poses
  /// In front, above the bed's walls: the arms pass through these on the way to q_safe.
  DownToolPose ready_hand{{0.55, -0.25, 1.05}, Eigen::Vector3d::UnitY()};
  DownToolPose ready_rod{{0.55, 0.25, 1.05}, Eigen::Vector3d::UnitX()};
  bool operator==(const SafePoseProfile&) const = default;
};

/// The head: pan about z_B, then tilt about the panned y axis, both axes through `pan_tilt_m`
/// (where the camera's optical centre sits).
struct CameraMountProfile {
  Eigen::Vector3d pan_tilt_m{0.1, 0.0, 1.6};
  std::vector<double> pan_rad = {-1.5, 1.5};   ///< [min, max], min < max, within [-pi, pi]
  std::vector<double> tilt_rad = {-0.5, 1.4};  ///< [min, max] (positive: looking down)
  bool operator==(const CameraMountProfile&) const = default;
};

/// Where the base stands beside a bed it faces (+x of W): it scans from standoff_m before the bed's
/// near inner edge and may stand anywhere on a strip from advance_m closer than that to
/// strip_depth_m back, the bed's length plus a margin at each end (clear of the table).
struct BaseProfile {
  double standoff_m = 0.45;     ///< base origin to the bed's near inner edge when scanning, > 0
  double advance_m = 0.05;      ///< how much closer it may come, [0, standoff_m)
  double strip_depth_m = 0.45;  ///< the strip's depth from its front, >= 0
  double side_margin_m = 0.05;  ///< beyond each end of the bed, >= 0
  double step_m = 0.05;         ///< placement grid step, > 0
  double min_limit_distance = 0.02;  ///< joint-limit margin at a placement, [0, 0.5)
  double speed_mps = 0.25;           ///< driving speed (the simulated base's), > 0
  /// The base may drive round the bed (nothing stands beside or behind it): a bed the arm
  /// reaches whole from either side also gets its views from the other side, on demand.
  bool drive_around = true;
  /// The robot's footprint radius about the base origin (the base, the arms at their safe
  /// poses, the container on its back) and a margin, metres, > 0: the lane round the bed.
  double clearance_m = 0.5;
  bool operator==(const BaseProfile&) const = default;
};

struct RobotProfile {
  std::string name = "armar6_sim";
  robot::ArmSide hand_arm = robot::ArmSide::kRight;  ///< the arm with the hand
  robot::ArmSide rod_arm = robot::ArmSide::kLeft;    ///< the arm with the pushing rod
  SafePoseProfile safe_pose;
  /// robot::CollectionParams::carry_path_B: the hand's way to the container, the last pose where
  /// it releases the stone; >= 1 pose.
  std::vector<DownToolPose> carry_path = {{{0.45, -0.55, 1.0}, Eigen::Vector3d::UnitX()},
                                          {{-0.2, -0.5, 1.0}, Eigen::Vector3d::UnitX()},
                                          {{-0.2, -0.3, 1.0}, Eigen::Vector3d::UnitX()}};
  CameraMountProfile camera;
  /// How far ahead of the base origin (x_B) the hand reaches down to the gravel, metres, > 0: the
  /// far limit of the workspace from the strip the base drives on.
  double reach_m = 1.0;
  /// The width of the band the arm works on from one base pose, centred on it, metres, > 0: the
  /// width of a scan view at most.
  double reach_width_m = 0.8;
  BaseProfile base;

  /// Throws RobotProfileError naming the field.
  void Validate() const;
  bool operator==(const RobotProfile&) const = default;
};

/// The simulated ARMAR-6 (sim/robot_model.h, SimRobot), the values of
/// config/robots/armar6_sim.yaml.
RobotProfile DefaultRobotProfile();
RobotProfile ParseRobotProfile(const std::string& yaml_text, const std::string& source_name);
/// Reads a profile file of at most kMaxTextFileBytes; RobotProfileError otherwise.
RobotProfile LoadRobotProfile(const std::filesystem::path& path);
/// Every value as YAML that ParseRobotProfile reads back to the same profile.
std::string RobotProfileToYaml(const RobotProfile& profile);
/// Empty: DefaultRobotProfile(); otherwise a YAML file.
RobotProfile ResolveRobotProfile(const std::string& file);

std::string ToString(robot::ArmSide side);

/// The arm `side`'s safe motion: q_safe, and the ready tool pose solved by `kinematics` from the
/// profile's seed (q_ready left empty when it is unreachable: the arm then goes straight to
/// q_safe). Throws RobotProfileError when q_safe has not the arm's joint count.
robot::SafePoseParams SafeMotion(const RobotProfile& profile, robot::ArmSide side,
                                 const robot::Kinematics& kinematics);
/// The carry path in B.
std::vector<Eigen::Isometry3d> CarryPath_B(const RobotProfile& profile);
/// The strip the base may stand on beside a bed whose inner floor plan is `bed_W` (axis-aligned
/// in W, the robot facing +x).
robot::BasePlacementParams BasePlacement(const RobotProfile& profile,
                                         const Eigen::AlignedBox2d& bed_W);
/// The part of `region` the hand reaches from that strip: x up to the strip's front plus reach_m.
WorkspaceRegion ReachableWorkspace(const RobotProfile& profile, const Eigen::AlignedBox2d& bed_W,
                                   WorkspaceRegion region);
/// The scanning strategy's parameters for `region` (inside the bed, from ReachableWorkspace) seen
/// with `intrinsics`, the robot starting at start_W: views from standoff_m before the bed's near
/// edge, each over the whole reachable depth and at most reach_width_m wide.
ScanViewParams ScanViews(const RobotProfile& profile, const CameraIntrinsics& intrinsics,
                         const Eigen::AlignedBox2d& bed_W, const WorkspaceRegion& region,
                         const Eigen::Vector2d& start_W);
/// Throws RobotProfileError naming the field when the profile is not the simulated robot's
/// hardware (sim/robot_model.h): its arm roles and its head (mount and range) are fixed.
void RequireSimulatedHardware(const RobotProfile& profile);

}  // namespace pushgrasp::sim
