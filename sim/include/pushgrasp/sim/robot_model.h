#pragma once
// The simulated robot as MJCF fragments for WorldSpec::extra_* (written for this project, modelled
// on the paper's ARMAR-6 setup):
//
//   base      holonomic: slide x, slide y, hinge yaw at the floor origin, position servos with
//             force limits; the sample container rides on its back (right rear)
//   torso     fixed column; head with pan (z) and tilt (y) joints whose axes cross at the camera
//             site "head_camera" (optical frame: z forward, y down), by default at (0.1, 0, 1.6)
//   arms      two 7-joint chains (roll, pitch, roll, pitch, roll, pitch, roll; zero pose pointing
//             forward along +x) with shoulders at (0.15, -+0.22, 1.25), 0.55 m upper arm and
//             forearm, real joint limits, position servos with kp and force limits
//   wrists    a site "<r|l>_ft" with <force> and <torque> sensors between arm and tool
//   right     underactuated 3-finger hand: 2 hinges per finger, one fixed tendon over the 6 finger
//             joints, one force-limited servo on it, return springs; stiff finger contacts,
//             except on the gravel, which gives under the fingers (finger_gravel_sink_m)
//   left      a pushing rod (capsule) with a tip site
//
// Tool sites "r_tool" / "l_tool" are the frames T of robot/interfaces.h. The robot does not
// collide with itself; its arm, hand, rod and container geoms collide with the world and stones.
// Gravity is compensated by SimRobot through qfrc_applied (MuJoCo 2.2.2 has no gravcomp).

#include <string>
#include <vector>

#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {

/// Radius of the pushing rod's capsule, metres.
inline constexpr double kRodRadiusM = 0.012;

struct RobotModelParams {
  double arm_kp = 2000.0;           ///< arm servo stiffness, N·m/rad, > 0
  double arm_damping = 10.0;        ///< joint damping, N·m·s/rad, >= 0
  double arm_force_limit = 150.0;   ///< arm servo torque limit, N·m, > 0
  double base_kp = 20000.0;         ///< base servo stiffness, N/m (and N·m/rad for yaw), > 0
  double base_force_limit = 800.0;  ///< N, > 0
  double grip_force_limit = 0.6;    ///< tendon force limit (torque per finger joint), N·m, > 0
  double finger_friction = 1.0;     ///< sliding friction of fingers, > 0
  /// How far the fingers sink into the gravel under load, metres, in [0, 0.1); 0: the gravel is
  /// as rigid for them as for everything else. Real gravel gives under a fingertip, the rigid
  /// heightfield does not: on it the sweeping grasp's fingertips ride on the bumps' tops and meet
  /// a stone lying in a dip above its widest section. The finger-gravel contacts are explicit
  /// pairs whose impedance (MuJoCo solimp) rises from 0.01 to 0.95 over this depth, with the
  /// fingers' friction (digging in, they do not slide on the pebbles' tops as a stone does; pile
  /// seeds 1-8 collected 39 of 40 stones with it, 37 with the gravel's 0.5). Stones, rod, arm and
  /// palm still meet rigid gravel.
  double finger_gravel_sink_m = 0.04;
  /// Sliding friction of the rod, > 0; its contacts take this value (contact priority 2).
  double rod_friction = 0.5;
  /// The back container: floor centre in the base frame and inner size, metres.
  double container_x_m = -0.2;
  double container_y_m = -0.3;
  double container_floor_z_m = 0.80;
  double container_inner_m = 0.2;
  double container_depth_m = 0.12;
  void Validate() const;
};

/// Names of the model's elements, shared by the MJCF writer and its users.
struct RobotNames {
  static std::vector<std::string> ArmJoints(char side);  ///< "r_j1".."r_j7" or "l_j1".."l_j7"
  static std::vector<std::string> FingerJoints();        ///< proximal/distal of 3 fingers
  static std::vector<std::string> FingerGeoms();         ///< their links' geoms, same order
  static constexpr const char* kBaseJoints[3] = {"base_x", "base_y", "base_yaw"};
  static constexpr const char* kHeadJoints[2] = {"head_pan", "head_tilt"};
  static constexpr const char* kCameraSite = "head_camera";
  static constexpr const char* kRootBody = "robot_base";
  static constexpr const char* kContainerBody = "robot_container";
};

struct RobotMjcf {
  std::string assets;
  std::string worldbody;
  std::string sections;  ///< <tendon>, <actuator>, <sensor>
};

/// The fragments. Throws std::invalid_argument for invalid params.
RobotMjcf MakeRobotMjcf(const RobotModelParams& params = {});
/// Appends the robot to a world spec's splice points.
void AddRobot(WorldSpec* spec, const RobotModelParams& params = {});

}  // namespace pushgrasp::sim
