#pragma once
// The region of interest of a collection task (the paper's "area of interest"): an axis-aligned
// rectangle of the floor plan of W (z up). Points outside it are removed before S1, so the walls
// of the bed's box, the table and the robot never become segments, and a stone against a wall does
// not merge with it.

#include <Eigen/Geometry>

#include "pushgrasp/core/types.h"

namespace pushgrasp {

struct WorkspaceRegion {
  Eigen::Vector2d min_W = {0.45, -0.4};  ///< lower x, y corner in W, metres
  Eigen::Vector2d max_W = {1.05, 0.4};   ///< upper corner, > min_W
  /// Points higher than this above `floor_z_W` are removed too (the arms passing over), metres.
  double max_height_m = 0.4;
  double floor_z_W = 0.75;  ///< height of the support surface in W, metres
  void Validate() const;
  bool Contains(const Eigen::Vector3d& p_W) const {
    return p_W.x() >= min_W.x() && p_W.x() <= max_W.x() && p_W.y() >= min_W.y() &&
           p_W.y() <= max_W.y() && p_W.z() <= floor_z_W + max_height_m;
  }
};

/// Sets the points of cloud_C outside `region` to NaN (camera pose X_WC); returns how many.
int CropToWorkspace(const Eigen::Isometry3d& X_WC, const WorkspaceRegion& region,
                    PointCloud* cloud_C);

}  // namespace pushgrasp
