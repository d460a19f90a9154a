#pragma once
// The scanning strategy of a workspace larger than one view (paper III-C: "the robot moves its
// platform to scan other parts in the scene according to a given scanning strategy"), computed
// from the workspace rectangle, the head camera and the arm's reach instead of listed by hand.
//
// The model: the base stands beside a long side of the rectangle, facing across it; from there
// the arm works on a band `standoff_m` to `standoff_m + reach_depth_m` ahead of the base origin and
// `reach_width_m` wide, and the head camera (at `camera_B`, pitched down to look at the band's
// centre) sees a trapezoid of the floor. A view covers the band cut to the rectangle inscribed in
// that trapezoid (its near edge is its narrowest). Views tile the workspace in rows parallel to the
// long side and columns along it, neighbours sharing at least `overlap` of a view's extent. Rows
// beyond what the near side's band reaches are worked from the opposite long side (the base facing
// back), so a bed with walls up to two bands deep is covered from outside; deeper workspaces put
// the inner rows' bases on the workspace (a field robot driving over the site). The order is a
// boustrophedon: the first row from the end nearest the start, the next row back.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "pushgrasp/core/perception/workspace.h"
#include "pushgrasp/core/types.h"

namespace pushgrasp {

struct ScanViewParams {
  /// The head camera's intrinsics (its field of view is what matters); S_M by default.
  CameraIntrinsics intrinsics = {320, 240, 271.5, 271.5, 159.5, 119.5};
  /// The camera's optical centre in the base frame B (x forward, z up from the floor the base
  /// stands on), metres; the simulated robot's head.
  Eigen::Vector3d camera_B = {0.1, 0.0, 1.6};
  /// Head pitch below the horizontal it can take, rad, 0 <= min < max <= pi/2.
  double min_pitch_rad = 0.0;
  double max_pitch_rad = 1.4;
  /// The area the arm works on from one base pose: from `standoff_m` ahead of the base origin
  /// (> 0; the base keeps this far from the workspace's edge) for `reach_depth_m` (> 0), across
  /// `reach_width_m` (> 0) centred on the base. Defaults: today's bed in front of the robot.
  double standoff_m = 0.45;
  double reach_depth_m = 0.6;
  double reach_width_m = 0.8;
  /// Least fraction of a view's extent (along and across the long side) shared with the
  /// neighbouring view, in [0, 0.9]: a stone on a view's border is seen whole from one of them.
  double overlap = 0.2;
  /// Where the robot starts (floor plan of W): the scan begins at the corner nearest to it, from
  /// the long side nearest to it. Unset: from the lower-x / lower-y corner.
  std::optional<Eigen::Vector2d> start_W;
  void Validate() const;
};

/// One computed view: where the base stands, where the head looks, what the view covers.
struct PlannedView {
  Eigen::Vector2d base_W = Eigen::Vector2d::Zero();  ///< base position in W, metres
  double base_yaw_rad = 0.0;                         ///< base heading (faces across the workspace)
  Eigen::Vector3d look_at_W = Eigen::Vector3d::Zero();  ///< the head's target (centre of coverage)
  /// The part of the workspace this view covers (floor plan of W, inside the workspace).
  Eigen::AlignedBox2d coverage_W;
  int row = 0;     ///< 0 = along the side the scan starts from
  int column = 0;  ///< along the long side, in driving order within the row
};

/// What one view of the camera sees of the floor, cut to the arm's band, in B: x from `near_m` to
/// `far_m` ahead of the base origin, y within +-half_width_m. Empty (near_m >= far_m) when the
/// camera does not see the band at all.
struct ViewFootprint {
  double near_m = 0.0;
  double far_m = 0.0;
  double half_width_m = 0.0;
  double pitch_rad = 0.0;  ///< the head pitch that looks at the band's centre (clamped to range)
};
/// The footprint for a floor `camera_height_m` below the camera (> 0).
ViewFootprint ComputeViewFootprint(const ScanViewParams& params, double camera_height_m);

/// The views covering `region` (its floor plan at region.floor_z_W), in driving order, >= 1.
/// Throws std::invalid_argument for bad params or region, or when the camera does not see the
/// arm's band (the camera sits below the floor, or its pitch range misses the band).
std::vector<PlannedView> PlanScanViews(const WorkspaceRegion& region, const ScanViewParams& params);

/// The same views from the workspace's other long side: each base mirrored across the
/// workspace's centre line (x = the middle of region's x extent), its heading turned by pi, the
/// look-at point and the coverage kept, the row one further. For a workspace the arm reaches
/// whole from either side: what a boulder hides from one side lies in front of it from the other.
std::vector<PlannedView> OtherSideViews(const std::vector<PlannedView>& views,
                                        const WorkspaceRegion& region);

/// Metres the base drives visiting the views in order (straight lines between base positions),
/// from `start_W` when given.
double ScanPathLength(const std::vector<PlannedView>& views,
                      const std::optional<Eigen::Vector2d>& start_W = std::nullopt);

}  // namespace pushgrasp
