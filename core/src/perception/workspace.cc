#include "pushgrasp/core/perception/workspace.h"

#include <cmath>
#include <limits>

#include "../check.h"

namespace pushgrasp {

void WorkspaceRegion::Validate() const {
  detail::Check(
      min_W.allFinite() && max_W.allFinite() && max_W.x() > min_W.x() && max_W.y() > min_W.y(),
      "workspace", "needs finite corners with max_W > min_W", 0);
  detail::Check(detail::Finite(max_height_m) && max_height_m > 0, "workspace.max_height_m",
                "must be finite and > 0", max_height_m);
  detail::Check(detail::Finite(floor_z_W), "workspace.floor_z_W", "must be finite", floor_z_W);
}

int CropToWorkspace(const Eigen::Isometry3d& X_WC, const WorkspaceRegion& region,
                    PointCloud* cloud_C) {
  region.Validate();
  const Eigen::Isometry3f X = X_WC.cast<float>();
  const Eigen::Vector2f lo = region.min_W.cast<float>(), hi = region.max_W.cast<float>();
  const float top = static_cast<float>(region.floor_z_W + region.max_height_m);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int removed = 0;
  for (Eigen::Vector3f& p : cloud_C->points) {
    if (!std::isfinite(p.z())) continue;
    const Eigen::Vector3f q = X * p;
    if (q.x() < lo.x() || q.x() > hi.x() || q.y() < lo.y() || q.y() > hi.y() || q.z() > top) {
      p.setConstant(nan);
      ++removed;
    }
  }
  return removed;
}

}  // namespace pushgrasp
