#include "pushgrasp/robot/interfaces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushgrasp::robot {

Eigen::Isometry3d Pose2d::ToIsometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

void Arm::FollowJointTrajectory(const JointTrajectory& trajectory, double tick_s) {
  if (trajectory.t_s.size() != trajectory.q.size())
    throw std::invalid_argument("JointTrajectory: t_s and q differ in size");
  if (!(tick_s > 0)) throw std::invalid_argument("FollowJointTrajectory: tick_s must be > 0");
  Eigen::VectorXd prev = JointPositions();
  double t_prev = 0.0;
  for (std::size_t i = 0; i < trajectory.q.size(); ++i) {
    const double t_i = trajectory.t_s[i];
    if (!(t_i >= t_prev) || (i > 0 && t_i == t_prev))
      throw std::invalid_argument("JointTrajectory: t_s must be increasing from >= 0");
    if (trajectory.q[i].size() != num_joints())
      throw std::invalid_argument("JointTrajectory: q has the wrong size");
    const int n = std::max(1, static_cast<int>(std::ceil((t_i - t_prev) / tick_s - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      Servo(prev + s * (trajectory.q[i] - prev), (t_i - t_prev) / n);
    }
    prev = trajectory.q[i];
    t_prev = t_i;
  }
}

void Hand::FollowClosureTrajectory(const std::vector<double>& t_s,
                                   const std::vector<double>& closure, double tick_s) {
  if (t_s.size() != closure.size() || t_s.empty())
    throw std::invalid_argument("FollowClosureTrajectory: t_s and closure differ or are empty");
  if (!(tick_s > 0)) throw std::invalid_argument("FollowClosureTrajectory: tick_s must be > 0");
  for (double t = 0.0; t <= t_s.back() + 1e-9; t += tick_s) {
    const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
    double c = closure.back();
    if (it == t_s.begin()) {
      c = closure.front();
    } else if (it != t_s.end()) {
      const std::size_t i = static_cast<std::size_t>(it - t_s.begin());
      const double s = (t - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
      c = closure[i - 1] + s * (closure[i] - closure[i - 1]);
    }
    CommandClosure(c);
    Wait(tick_s);
  }
}

}  // namespace pushgrasp::robot
