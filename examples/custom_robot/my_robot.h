#pragma once
// A robot behind pushgrasp's robot interfaces (robot/include/pushgrasp/robot/interfaces.h and
// kinematics.h), built over a trivial kinematic stand-in instead of drivers. To start a real
// integration, copy this example and replace each class's body with calls into the robot's
// drivers; robot/README.md says what every call must do, in which frame and for how long.
//
// The stand-in:
// - its head camera plays a folder of recorded depth frames (16-bit PNG in millimetres, each with
//   a camera file giving intrinsics and X_WC) in a loop;
// - its two arms are "Cartesian": joints 0-2 are the tool position in the base frame B (m),
//   joints 3-5 roll, pitch and yaw of the tool about B's axes away from pointing straight down
//   (rad); a controller that reaches every setpoint at once;
// - it feels the scene the frames show (Scene, a height map of the bed in W): the wrist sensors
//   read contact forces where a tool goes below the surface, the hand closes on a stone where one
//   stands out of the gravel, and a stone carried off the bed is erased from the frames played
//   afterwards. Pushes do not move anything (the frames cannot show it).

#include <filesystem>
#include <vector>

#include "pushgrasp/core/perception/workspace.h"
#include "pushgrasp/robot/collection.h"
#include "pushgrasp/robot/interfaces.h"
#include "pushgrasp/robot/kinematics.h"

namespace my_robot {

using pushgrasp::robot::ArmSide;

/// The recorded frames of a folder: every NNN.depth.png with its NNN.camera.yaml (the names
/// `pushgrasp run` gives its steps/), in name order. Throws pushgrasp::IoError when the folder
/// holds none or a file is unreadable, and std::invalid_argument when a camera file lacks X_WC.
std::vector<pushgrasp::robot::CameraFrame> ReadFrames(const std::filesystem::path& folder);

/// What the stand-in's sensors feel: the bed the frames show, as the median height of the points
/// in every 5 mm cell of W, less the stones carried off it. Also the stand-in's clock.
class Scene {
 public:
  Scene(const std::vector<pushgrasp::robot::CameraFrame>& frames,
        const pushgrasp::WorkspaceRegion& bed);
  /// The highest cell within radius_m of p_W (in the plane), z in W; the gravel top where there is
  /// none.
  double SurfaceZ(const Eigen::Vector3d& p_W, double radius_m) const;
  double gravel_z() const { return gravel_z_; }  ///< median height of the bed's points
  /// The stone at p_W left the bed: its points (within kStoneRadius, above the gravel) are gone.
  void CarryAway(const Eigen::Vector3d& p_W);
  bool CarriedAway(const Eigen::Vector3d& p_W) const;
  int carried_away() const { return static_cast<int>(carried_W_.size()); }
  double time_s = 0.0;  ///< advanced by every command

  static constexpr double kStoneRadius = 0.05;   ///< m, the largest stones are 8 cm
  static constexpr double kAboveGravel = 0.008;  ///< m, points higher than this are a stone's

 private:
  static constexpr double kCell = 0.005;
  int Index(double x, double y) const;
  Eigen::Vector2d min_W_;
  int cols_ = 0, rows_ = 0;
  std::vector<double> height_z_;  ///< per cell, NaN where no point fell
  double gravel_z_ = 0.0;
  std::vector<Eigen::Vector3d> carried_W_;
};

class PlaybackCamera final : public pushgrasp::robot::DepthCamera {
 public:
  PlaybackCamera(std::vector<pushgrasp::robot::CameraFrame> frames, const Scene* scene);
  /// The next recorded frame (its own X_WC), with what was carried away replaced by gravel.
  pushgrasp::robot::CameraFrame Capture() override;

 private:
  std::vector<pushgrasp::robot::CameraFrame> frames_;
  const Scene* scene_;
  std::size_t next_ = 0;
};

/// Accepts every target (the recorded frames were taken looking at the bed).
class StandInHead final : public pushgrasp::robot::Head {
 public:
  explicit StandInHead(Scene* scene) : scene_(scene) {}
  bool LookAt(const Eigen::Vector3d& p_W) override;
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();

 private:
  Scene* scene_;
};

/// q = (x, y, z) of the tool in B, then roll, pitch, yaw (rad) of X_BT = Rz Ry Rx * down, where
/// down turns z to point at the floor. IK is exact; reachable means within the joint limits.
class CartesianKinematics final : public pushgrasp::robot::Kinematics {
 public:
  int num_joints(ArmSide) const override { return 6; }
  pushgrasp::robot::JointLimits Limits(ArmSide side) const override;
  Eigen::Isometry3d ToolPose(ArmSide side, const Eigen::VectorXd& q) const override;
  pushgrasp::robot::IkResult SolveIk(ArmSide side, const Eigen::Isometry3d& X_BT,
                                     const Eigen::VectorXd& q_seed) const override;
};

/// Ideal position control: Servo reaches q (clamped to the limits) in dt_s.
class CartesianArm final : public pushgrasp::robot::Arm {
 public:
  CartesianArm(ArmSide side, const CartesianKinematics* kinematics, Scene* scene,
               const Eigen::VectorXd& q0);
  int num_joints() const override { return 6; }
  Eigen::VectorXd JointPositions() const override { return q_; }
  void Servo(const Eigen::VectorXd& q, double dt_s) override;
  /// The tool's displacement in B during the last Servo (the F/T's friction opposes it).
  const Eigen::Vector3d& last_step_B() const { return last_step_B_; }

 private:
  ArmSide side_;
  const CartesianKinematics* kinematics_;
  Scene* scene_;
  Eigen::VectorXd q_;
  Eigen::Vector3d last_step_B_ = Eigen::Vector3d::Zero();
};

/// A holonomic base that gets wherever it is sent; its odometry is exact.
class OdometryBase final : public pushgrasp::robot::MobileBase {
 public:
  explicit OdometryBase(Scene* scene) : scene_(scene) {}
  bool MoveTo(const pushgrasp::robot::Pose2d& X_WB) override;
  pushgrasp::robot::Pose2d Odometry() const override { return pose_; }

 private:
  Scene* scene_;
  pushgrasp::robot::Pose2d pose_;
};

/// Three fingers of two joints (0 straight, 1.6 rad closed). Closing at the tool's point over a
/// stone standing out of the gravel blocks them half way: the hand holds the stone until it opens.
class StandInHand final : public pushgrasp::robot::Hand {
 public:
  StandInHand(Scene* scene, const pushgrasp::robot::Robot* robot);
  void CommandClosure(double closure) override;
  Eigen::VectorXd FingerAngles() const override;
  void Wait(double duration_s) override { scene_->time_s += duration_s; }
  double EmptyClosedAngleSum() const override { return 6 * kClosedRad; }
  bool holding() const { return holding_; }

  static constexpr double kClosedRad = 1.6;
  static constexpr double kStoneWeightN = 0.4;  ///< what the wrist feels of a held stone

 private:
  Scene* scene_;
  const pushgrasp::robot::Robot* robot_;
  double closure_ = 0.0;
  bool holding_ = false;
  Eigen::Vector3d picked_W_ = Eigen::Vector3d::Zero();
};

/// The scene's time: it passes when the robot waits (the stand-in's commands are instantaneous).
class SceneClock final : public pushgrasp::robot::Clock {
 public:
  explicit SceneClock(Scene* scene) : scene_(scene) {}
  double Now() const override { return scene_->time_s; }
  void Wait(double duration_s) override { scene_->time_s += duration_s; }

 private:
  Scene* scene_;
};

/// Force in the tool frame's axes: the weight below the wrist (hand or rod, and a held stone),
/// and a contact force where the tool tip is below the scene's surface: up against the hand,
/// against the motion for the rod (a stone sliding, at most kSlideN). No torque.
class WristFt final : public pushgrasp::robot::ForceTorqueSensor {
 public:
  WristFt(ArmSide side, const Scene* scene, const CartesianArm* arm,
          const pushgrasp::robot::Robot* robot, const StandInHand* hand);
  pushgrasp::robot::Wrench Read() const override;

  static constexpr double kStiffnessNpm = 2e4;
  static constexpr double kSlideN = 6.0;

 private:
  ArmSide side_;
  const Scene* scene_;
  const CartesianArm* arm_;
  const pushgrasp::robot::Robot* robot_;
  const StandInHand* hand_;
};

/// Everything wired: robot() is what the skills and RunCollection take.
class MyRobot {
 public:
  /// Reads the frames of `frames_folder` (see ReadFrames); `bed` is the region of W they show.
  MyRobot(const std::filesystem::path& frames_folder, const pushgrasp::WorkspaceRegion& bed);
  MyRobot(const MyRobot&) = delete;
  MyRobot& operator=(const MyRobot&) = delete;

  const pushgrasp::robot::Robot& robot() const { return robot_; }
  const Scene& scene() const { return scene_; }
  const CartesianKinematics& kinematics() const { return kinematics_; }

 private:
  MyRobot(std::vector<pushgrasp::robot::CameraFrame> frames, const pushgrasp::WorkspaceRegion& bed);
  Scene scene_;
  CartesianKinematics kinematics_;
  PlaybackCamera camera_;
  StandInHead head_;
  CartesianArm left_arm_, right_arm_;
  OdometryBase base_;
  StandInHand hand_;
  WristFt left_ft_, right_ft_;
  SceneClock clock_;
  pushgrasp::robot::Robot robot_;
};

/// The bed of the recorded frames (the simulator's: 0.6 m x 0.8 m around (0.75, 0), the gravel
/// top at z = 0.75 m in W) less 2 cm along its walls.
pushgrasp::WorkspaceRegion RecordedBed();

/// The robot-specific CollectionParams of this robot: safe poses, the carry path to the container
/// on its base, the one view, the workspace and the push area. Paper defaults otherwise.
pushgrasp::robot::CollectionParams MyCollectionParams(const MyRobot& robot,
                                                      const pushgrasp::WorkspaceRegion& bed);

}  // namespace my_robot
