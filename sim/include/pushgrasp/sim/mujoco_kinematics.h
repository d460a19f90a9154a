#pragma once
// robot::Kinematics on the simulator's own mjModel (the same model physics runs), with a private
// mjData. The base frame B is the robot_base body with its x/y/yaw joints at zero.
//
// IK: damped least squares on the tool site's 6D Jacobian, step
// dq = J^T (J J^T + lambda^2 I)^-1 e, clamped to 0.25 rad per joint and to the joint limits after
// every step. Converged when the position error is below position_tol_m and the orientation error
// below orientation_tol_rad; a start that stalls or runs out of iterations is restarted from a
// seeded random configuration (up to `restarts` times). A target farther from the first joint's
// anchor than the chain's total length is unreachable without iterating. Only a converged solution
// within the limits is "reachable"; anything else is reported unreachable with the best attempt.
//
// The solver's forward kinematics and Jacobian are mj_kinematics + mj_comPos + mj_jacSite
// restricted to what the arm's pose needs: the poses of the bodies the arm moves (the arm and what
// it carries), the robot's centre of mass and the 7 hinge columns, with the same mju_ operations in
// the same order, so the same bits (a test checks it), 2.4x faster than the three on the
// ten-stone scene (benchmarks/selection_benchmark). ToolPose and CameraPose use mj_kinematics.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "pushgrasp/robot/kinematics.h"

struct mjModel_;
struct mjData_;

namespace pushgrasp::sim {

struct IkParams {
  double position_tol_m = 5e-4;       ///< > 0
  double orientation_tol_rad = 5e-3;  ///< > 0
  int max_iterations = 60;            ///< per start, >= 1
  int restarts = 5;                   ///< extra random starts, >= 0
  double damping = 0.05;              ///< lambda, > 0
  std::uint64_t seed = 7;             ///< restarts are drawn from this (deterministic)
  void Validate() const;
};

class MujocoKinematics final : public robot::Kinematics {
 public:
  /// `model` must contain the robot of robot_model.h and outlive this object. Throws
  /// std::invalid_argument when it does not, or for invalid params.
  explicit MujocoKinematics(const mjModel_* model, const IkParams& params = {});
  ~MujocoKinematics() override;

  int num_joints(robot::ArmSide) const override { return 7; }
  robot::JointLimits Limits(robot::ArmSide side) const override;
  Eigen::Isometry3d ToolPose(robot::ArmSide side, const Eigen::VectorXd& q) const override;
  robot::IkResult SolveIk(robot::ArmSide side, const Eigen::Isometry3d& X_BT,
                          const Eigen::VectorXd& q_seed) const override;
  /// The solver's tool pose X_BT and 6D Jacobian (rows: translation, rotation; columns: the arm's
  /// joints) at q; bit for bit what mj_kinematics, mj_comPos and mj_jacSite give.
  void ToolPoseAndJacobian(robot::ArmSide side, const Eigen::VectorXd& q, Eigen::Isometry3d* X_BT,
                           Eigen::Matrix<double, 6, 7>* J) const;
  /// The head camera's pose in B at pan/tilt angles.
  Eigen::Isometry3d CameraPose(double pan_rad, double tilt_rad) const;

  const IkParams& params() const { return params_; }

 private:
  struct ArmIndex;
  void BuildArm(ArmIndex* arm);
  void SetArm(const ArmIndex& a, const Eigen::VectorXd& q) const;
  void ArmPoseAndJacobian(const ArmIndex& a, const Eigen::VectorXd& q, Eigen::Isometry3d* X_BT,
                          Eigen::Matrix<double, 6, 7>* J) const;
  Eigen::Isometry3d SitePose(int site) const;
  const mjModel_* m_;
  mjData_* d_;
  IkParams params_;
  std::unique_ptr<ArmIndex> arms_[2];
  int camera_site_ = -1;
  int root_ = 0;                          // the robot's root body
  std::vector<int> robot_bodies_;         // the robot's bodies, last index first
  mutable std::vector<double> com_mass_;  // subtree masses while accumulating the centre of mass
  int head_qpos_[2] = {-1, -1};
};

}  // namespace pushgrasp::sim
