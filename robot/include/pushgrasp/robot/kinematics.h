#pragma once
// Kinematics of the two arms in the base frame B: forward kinematics of the tool frame T, inverse
// kinematics with a reachable/unreachable verdict, joint limits, and the distance to the limits
// along a trajectory (S4's selection criterion). Implementations: sim::MujocoKinematics (on the
// simulator's own model), or a real robot's model.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pushgrasp/robot/interfaces.h"

namespace pushgrasp::robot {

struct JointLimits {
  Eigen::VectorXd lower;  ///< rad
  Eigen::VectorXd upper;  ///< rad, > lower
  bool Contains(const Eigen::VectorXd& q) const;
};

struct IkResult {
  /// True only when the returned q reaches the target within the solver's documented tolerance
  /// and lies within the joint limits; false means "unreachable" (q is then the best attempt).
  bool reachable = false;
  Eigen::VectorXd q;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;  ///< summed over restarts
};

class Kinematics {
 public:
  virtual ~Kinematics() = default;
  virtual int num_joints(ArmSide side) const = 0;
  virtual JointLimits Limits(ArmSide side) const = 0;
  /// X_BT: the tool frame in the base frame at joint positions q.
  virtual Eigen::Isometry3d ToolPose(ArmSide side, const Eigen::VectorXd& q) const = 0;
  /// Joint positions that put the tool at X_BT, starting from q_seed.
  virtual IkResult SolveIk(ArmSide side, const Eigen::Isometry3d& X_BT,
                           const Eigen::VectorXd& q_seed) const = 0;
};

/// Smallest distance of any joint to its nearer limit, as a fraction of that joint's range
/// (0 at a limit, 0.5 at the middle; negative outside).
double LimitDistance(const JointLimits& limits, const Eigen::VectorXd& q);
/// The minimum of LimitDistance over the waypoints of a trajectory (+inf when empty).
double MinLimitDistance(const JointLimits& limits, const std::vector<Eigen::VectorXd>& path);

/// Position (m) and rotation-angle (rad) difference between two poses.
double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double OrientationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace pushgrasp::robot
