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

/// The walls round the workspace as the site map has them: the bed's inner floor plan in W, the
/// walls' thickness and the height of their tops in W.
struct BedWalls {
  Eigen::AlignedBox2d inner_W = {Eigen::Vector2d(0.45, -0.4), Eigen::Vector2d(1.05, 0.4)};
  double thickness_m = 0.02;  ///< > 0
  double top_z_W = 0.81;
  void Validate() const;
};

struct WallFitParams {
  /// A wall's top is looked for this far either side of where the map has it, metres, > 0:
  /// more than the odometry drifts between two fits.
  double search_m = 0.1;
  /// Points within this of the tops' height belong to them, metres, > 0 (the gravel lies a
  /// wall's height lower, a stone's top seldom this close to it).
  double band_m = 0.01;
  /// A wall counts as seen with at least this many top points, >= 1 ...
  int min_points = 40;
  /// ... spread along at least this fraction of its searched length (its 5th to 95th
  /// percentile), in (0, 1]: a stone or a boulder's flank at the walls' height is short.
  double min_length_fraction = 0.5;
  void Validate() const;
};

struct WallFit {
  /// Where the wall tops are seen minus where the map has them, in W as odometry places the
  /// camera, metres: per axis the mean over the walls seen across it (the near and far walls for
  /// x, the two sides for y); 0 on an axis with none. Crop with the region moved by this.
  Eigen::Vector2d offset_W = Eigen::Vector2d::Zero();
  int walls_x = 0;  ///< walls seen across x, 0..2
  int walls_y = 0;  ///< walls seen across y, 0..2
};

/// Finds the walls' tops in cloud_C (camera pose X_WC, from odometry): each wall's offset is the
/// median of its top points' coordinate across it against the map's centre line of its top. A
/// base that drifted sees the walls shifted by its error, and a crop that does not follow them
/// lets the walls in as segments.
WallFit FitBedWalls(const PointCloud& cloud_C, const Eigen::Isometry3d& X_WC, const BedWalls& walls,
                    const WallFitParams& params = {});

}  // namespace pushgrasp
