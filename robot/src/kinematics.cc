#include "pushgrasp/robot/kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushgrasp::robot {

bool JointLimits::Contains(const Eigen::VectorXd& q) const {
  if (q.size() != lower.size()) return false;
  return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
}

double LimitDistance(const JointLimits& limits, const Eigen::VectorXd& q) {
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double range = limits.upper[i] - limits.lower[i];
    d = std::min(d, std::min(q[i] - limits.lower[i], limits.upper[i] - q[i]) / range);
  }
  return d;
}

double MinLimitDistance(const JointLimits& limits, const std::vector<Eigen::VectorXd>& path) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& q : path) d = std::min(d, LimitDistance(limits, q));
  return d;
}

double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

double OrientationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace pushgrasp::robot
