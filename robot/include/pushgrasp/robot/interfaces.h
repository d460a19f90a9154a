#pragma once
// The robot a real or simulated system provides to the skills: a depth camera on a pan/tilt head,
// two arms (right: hand, left: pushing rod), a 6D force/torque sensor at each wrist, an
// underactuated hand, a holonomic mobile base, and its kinematics (kinematics.h).
//
// Frames (Drake-style names, SI units): W is the odometry frame (the world as the robot believes
// it), B the mobile base on the floor (x forward, z up), T an arm's tool frame: for the right arm
// the grasp frame G of core/grasp/hypotheses.h (z approach, x closing direction, origin at the
// point the fingers close on), for the left arm the rod tip (z along the rod, pointing away from
// the wrist). Commands block until done and let the robot run meanwhile (on a simulator, physics
// steps; on a real robot, the call waits for the controller).
//
// A real robot plugs in by implementing these classes (see robot/README.md) and filling Robot.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::robot {

enum class ArmSide { kLeft, kRight };

/// A base pose in the plane of W: position (m) and heading (rad).
struct Pose2d {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  /// The 3D pose X_WB of this planar pose (z = 0, rotation about z).
  Eigen::Isometry3d ToIsometry() const;
};

/// A force/torque reading in the sensor frame S (axes of the arm's tool frame T, origin at the
/// wrist), N and N·m. It includes the weight of what hangs below the sensor, a bias and noise.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();
};

struct CameraFrame {
  CameraIntrinsics intrinsics;
  DepthImage depth;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< optical frame in W (from odometry)
  double time_s = 0.0;
};

/// A joint trajectory: waypoints q[i] reached at times t_s[i] (strictly increasing, first >= 0),
/// linearly interpolated between waypoints from the arm's current position at time 0.
struct JointTrajectory {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;
};

class DepthCamera {
 public:
  virtual ~DepthCamera() = default;
  virtual CameraFrame Capture() = 0;
};

class Head {
 public:
  virtual ~Head() = default;
  /// Turns the pan/tilt head so the camera's optical axis passes through p_W. Returns false when
  /// the point is outside the head's range (the head then points as close as it can).
  virtual bool LookAt(const Eigen::Vector3d& p_W) = 0;
};

class Arm {
 public:
  virtual ~Arm() = default;
  virtual int num_joints() const = 0;
  /// Measured joint positions, rad.
  virtual Eigen::VectorXd JointPositions() const = 0;
  /// One control tick: commands the position setpoint q and runs for dt_s (> 0). Streaming these
  /// is how skills move the arm along Cartesian lines while they watch the sensors.
  virtual void Servo(const Eigen::VectorXd& q, double dt_s) = 0;
  /// Follows a trajectory; the default streams Servo at tick_s.
  virtual void FollowJointTrajectory(const JointTrajectory& trajectory, double tick_s = 0.01);
};

class ForceTorqueSensor {
 public:
  virtual ~ForceTorqueSensor() = default;
  virtual Wrench Read() const = 0;
};

/// The underactuated hand: one actuator closes all fingers through a tendon; the fingers stop
/// where they touch and adapt to the shape.
class Hand {
 public:
  virtual ~Hand() = default;
  /// Sets the closure command, 0 = fully open, 1 = fully closed (force-limited), without waiting.
  virtual void CommandClosure(double closure) = 0;
  /// Measured finger joint angles, rad (0 = straight; larger = more closed).
  virtual Eigen::VectorXd FingerAngles() const = 0;
  /// Lets the robot run for duration_s holding every other command.
  virtual void Wait(double duration_s) = 0;
  /// The sum of the finger angles when the hand closes on nothing, rad (its calibration).
  virtual double EmptyClosedAngleSum() const = 0;
  void Open(double duration_s = 0.4) { CommandClosure(0.0), Wait(duration_s); }
  void Close(double duration_s = 0.6) { CommandClosure(1.0), Wait(duration_s); }
  /// Follows closure(t) given at times t_s (linear in between), ticking at tick_s.
  void FollowClosureTrajectory(const std::vector<double>& t_s, const std::vector<double>& closure,
                               double tick_s = 0.01);
};

class MobileBase {
 public:
  virtual ~MobileBase() = default;
  /// Drives to the planar pose (odometry frame). Returns false if it did not get there.
  virtual bool MoveTo(const Pose2d& X_WB) = 0;
  /// The odometry estimate of the base pose (it drifts as the base moves).
  virtual Pose2d Odometry() const = 0;
};

/// The robot's time: a real robot's clock, a simulator's simulated time. The loop paces its frames
/// with it and counts the time it spends (driving, for one).
class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since an arbitrary start; never decreases.
  virtual double Now() const = 0;
  /// Lets the robot run for duration_s holding every command.
  virtual void Wait(double duration_s) = 0;
};

class Kinematics;

/// Everything a skill may use. Pointers are non-owning and must outlive the skills' calls.
struct Robot {
  DepthCamera* camera = nullptr;
  Head* head = nullptr;
  Arm* left_arm = nullptr;   ///< with the pushing rod
  Arm* right_arm = nullptr;  ///< with the hand
  ForceTorqueSensor* left_ft = nullptr;
  ForceTorqueSensor* right_ft = nullptr;
  Hand* hand = nullptr;
  MobileBase* base = nullptr;
  const Kinematics* kinematics = nullptr;
  Clock* clock = nullptr;

  Arm& arm(ArmSide s) const { return *(s == ArmSide::kLeft ? left_arm : right_arm); }
  ForceTorqueSensor& ft(ArmSide s) const { return *(s == ArmSide::kLeft ? left_ft : right_ft); }
};

}  // namespace pushgrasp::robot
