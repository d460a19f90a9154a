#pragma once
// The robot interfaces of robot/interfaces.h on a running Simulation whose world holds the robot
// of robot_model.h (AddRobot). Commands step physics while they run; every step applies gravity
// compensation through qfrc_applied (the robot's own bias forces, so loads it carries still show
// on the wrist sensors). Sensors: joint angles exact; wrist F/T with a constant bias and white
// noise per read; odometry that drifts with the distance the base travels. All noise is drawn
// from SimRobotParams::seed. SimRobotParams::faults injects faults (faults.h); each one is
// reported to the fault callback as it happens.
//
// Ground truth (true base pose, stones in the container, penetration of the robot into the static
// world) is offered for tests and reports only; the skills never see it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pushgrasp/robot/interfaces.h"
#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/camera_model.h"
#include "pushgrasp/sim/faults.h"
#include "pushgrasp/sim/mujoco_kinematics.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/sim_camera.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {

struct SimRobotParams {
  RobotModelParams model;  ///< must be the params the world's robot was made with
  IkParams ik;
  double ft_bias_N = 0.5;             ///< std of the per-sensor constant force bias, N, >= 0
  double ft_bias_Nm = 0.05;           ///< torque bias std, N·m, >= 0
  double ft_noise_N = 0.05;           ///< per-read force noise std, N, >= 0
  double ft_noise_Nm = 0.005;         ///< per-read torque noise std, N·m, >= 0
  double odometry_drift = 0.01;       ///< position error std per metre travelled, >= 0
  double odometry_yaw_drift = 0.005;  ///< heading error std (rad) per metre travelled, >= 0
  double base_speed_mps = 0.25;       ///< base motion speed, > 0
  /// Base turning speed, rad/s, > 0. Its cosine profile peaks at pi/2 of it, which must stay
  /// under what the yaw servo follows (force limit over damping: 0.4 rad/s), or a long turn lags
  /// and the move ends short of its heading.
  double base_yaw_speed_radps = 0.2;
  double base_tolerance_m = 0.01;  ///< MoveTo succeeds within this of the target, > 0
  std::string camera = "S_M";      ///< camera preset of the head (camera_model.h)
  int noslip_iterations = 5;       ///< see SimRobot::UseNoslip, >= 0
  std::uint64_t seed = 1;
  FaultParams faults;  ///< none by default
  void Validate() const;
};

/// One injected fault, as the simulator made it happen (never seen by the skills).
struct FaultEvent {
  double sim_time_s = 0.0;
  /// depth_dropout, ft_spike, ft_bias_walk (once, at the first drifting read), odometry_drift,
  /// slip, servo_timeout or base_short.
  std::string fault;
  std::string detail;  ///< what exactly, in words with numbers
};

class SimRobot {
 public:
  /// Puts the arms in SafePose, the head on the bed centre and the hand open. Throws
  /// std::invalid_argument if the world has no robot or params are invalid.
  SimRobot(Simulation& sim, const SimRobotParams& params = {});
  ~SimRobot();

  /// The interfaces for the skills (pointers into this object).
  const robot::Robot& robot() const { return robot_; }
  const MujocoKinematics& kinematics() const { return *kinematics_; }
  Simulation& simulation() { return sim_; }

  /// Sets MuJoCo's noslip iterations (0 = off). The notes on 2.2.2 measured 5 to stop a held stone
  /// slipping (0.5 mm instead of 2-4 mm); SimRobotParams::noslip_iterations is applied at start.
  void UseNoslip(int iterations);
  /// Steps physics n times with gravity compensation and the step callback.
  void Step(int n = 1);
  /// Called after every physics step (tests use it to disturb the world).
  void set_step_callback(std::function<void(Simulation&)> cb) { callback_ = std::move(cb); }
  /// Called for every injected fault (logs).
  void set_fault_callback(std::function<void(const FaultEvent&)> cb) {
    fault_callback_ = std::move(cb);
  }

  /// Arm configurations: out of the camera's view, and in front above the bed's walls.
  Eigen::VectorXd SafePose(robot::ArmSide side) const;
  Eigen::VectorXd ReadyPose(robot::ArmSide side) const;
  robot::SafePoseParams SafeMotion(robot::ArmSide side) const;
  /// Tool pose (W, odometry) to release a held stone above the back container.
  Eigen::Isometry3d ContainerDropPose() const;
  /// The carry path for robot::Transport: beside the right shoulder (the line over the shoulder
  /// itself is out of reach with the hand pointing down), behind it, then the drop pose.
  std::vector<Eigen::Isometry3d> ContainerPath() const;

  // Ground truth, for tests and reports.
  robot::Pose2d TrueBasePose() const;
  /// Indices of the stones whose centre is inside the back container.
  std::vector<int> StonesInContainer() const;
  /// Largest penetration (m) of a robot geom into the bed, table, walls or static container since
  /// the last reset, and the world geom's name. Explicit contact pairs are left out: the fingers
  /// sink into the gravel by design (RobotModelParams::finger_gravel_sink_m).
  double max_world_penetration_m() const { return max_penetration_m_; }
  const std::string& max_penetration_geom() const { return max_penetration_geom_; }
  void ResetPenetration() { max_penetration_m_ = 0, max_penetration_geom_.clear(); }
  /// Frames the head camera rendered (one per Capture; nothing renders between captures) and the
  /// process CPU time they took (the renderer's threads included): profiling.
  struct CaptureStats {
    long frames = 0;
    double cpu_s = 0.0;
  };
  const CaptureStats& capture_stats() const { return capture_stats_; }
  /// The last frame the head camera captured (with labels).
  const std::optional<SimFrame>& last_frame() const { return last_frame_; }
  /// Joint positions and contact-free teleport (tests set up poses with it).
  void SetArmPose(robot::ArmSide side, const Eigen::VectorXd& q);

 private:
  class ArmImpl;
  class HandImpl;
  class FtImpl;
  class BaseImpl;
  class HeadImpl;
  class CameraImpl;
  class ClockImpl;
  friend class ArmImpl;
  friend class HandImpl;
  friend class FtImpl;
  friend class BaseImpl;
  friend class HeadImpl;
  friend class CameraImpl;
  friend class ClockImpl;
  class SlipInjector;

  void ReportFault(const std::string& fault, const std::string& detail);

  Simulation& sim_;
  SimRobotParams params_;
  std::unique_ptr<MujocoKinematics> kinematics_;
  std::unique_ptr<ArmImpl> arms_[2];
  std::unique_ptr<HandImpl> hand_;
  std::unique_ptr<FtImpl> ft_[2];
  std::unique_ptr<BaseImpl> base_;
  std::unique_ptr<HeadImpl> head_;
  std::unique_ptr<CameraImpl> camera_;
  std::unique_ptr<ClockImpl> clock_;
  robot::Robot robot_;
  std::function<void(Simulation&)> callback_;
  std::function<void(const FaultEvent&)> fault_callback_;
  std::unique_ptr<SlipInjector> slip_;
  std::vector<int> robot_dofs_;
  std::vector<char> is_world_static_geom_, is_robot_geom_;
  std::vector<std::pair<int, int>> pair_geoms_;  ///< explicit contact pairs, (lower, higher) id
  double max_penetration_m_ = 0.0;
  std::string max_penetration_geom_;
  std::optional<SimFrame> last_frame_;
  CaptureStats capture_stats_;
  int container_body_ = -1;
};

}  // namespace pushgrasp::sim
