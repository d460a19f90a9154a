#include "pushgrasp/core/scan/scan_views.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "../check.h"

namespace pushgrasp {

using detail::Check;
using detail::Finite;

void ScanViewParams::Validate() const {
  detail::WithPrefix("intrinsics.", [&] { intrinsics.Validate(); });
  Check(camera_B.allFinite(), "camera_B", "must be finite", 0);
  Check(Finite(min_pitch_rad) && min_pitch_rad >= 0, "min_pitch_rad", "must be >= 0",
        min_pitch_rad);
  Check(Finite(max_pitch_rad) && max_pitch_rad > min_pitch_rad &&
            max_pitch_rad <= std::numbers::pi / 2,
        "max_pitch_rad", "must be in (min_pitch_rad, pi/2]", max_pitch_rad);
  Check(Finite(standoff_m) && standoff_m > 0, "standoff_m", "must be > 0", standoff_m);
  Check(Finite(reach_depth_m) && reach_depth_m > 0, "reach_depth_m", "must be > 0", reach_depth_m);
  Check(Finite(reach_width_m) && reach_width_m > 0, "reach_width_m", "must be > 0", reach_width_m);
  Check(Finite(overlap) && overlap >= 0 && overlap <= 0.9, "overlap", "must be in [0, 0.9]",
        overlap);
  Check(!start_W || start_W->allFinite(), "start_W", "must be finite", 0);
}

ViewFootprint ComputeViewFootprint(const ScanViewParams& p, const double h) {
  p.Validate();
  Check(Finite(h) && h > 0, "camera_height_m", "must be > 0 (the camera above the floor)", h);
  const CameraIntrinsics& k = p.intrinsics;
  // Half-angles of the image about the optical axis: below it (image bottom, y down), above it,
  // and to the narrower side.
  const double down = std::atan((k.height - k.cy) / k.fy);
  const double up = std::atan(k.cy / k.fy);
  const double side = std::atan(std::min(k.cx, k.width - k.cx) / k.fx);
  const double cam_x = p.camera_B.x();
  const double centre = p.standoff_m + 0.5 * p.reach_depth_m - cam_x;
  ViewFootprint f;
  f.pitch_rad = std::clamp(std::atan2(h, centre), p.min_pitch_rad, p.max_pitch_rad);
  // Ground distance ahead of the camera of a ray at angle a below the horizontal (behind it
  // when a > pi/2; infinite when the ray does not come down).
  const auto ground = [&](double a) {
    return a <= 0 ? std::numeric_limits<double>::infinity() : h * std::cos(a) / std::sin(a);
  };
  const double near_cam = ground(f.pitch_rad + down);
  const double far_cam = ground(f.pitch_rad - up);
  f.near_m = std::max(p.standoff_m, cam_x + near_cam);
  f.far_m = std::min(p.standoff_m + p.reach_depth_m, cam_x + far_cam);
  // The trapezoid widens with the distance: half width tan(side) * (depth along the optical
  // axis), narrowest at the near edge.
  const double x = f.near_m - cam_x;
  const double axial = x * std::cos(f.pitch_rad) + h * std::sin(f.pitch_rad);
  f.half_width_m =
      std::min(0.5 * p.reach_width_m, std::tan(side) * axial - std::abs(p.camera_B.y()));
  return f;
}

namespace {

// Number of windows of length `cell` covering `length` with neighbours sharing >= overlap of a
// window, and the step between their starts.
void Tile(double length, double cell, double overlap, int* n, double* step) {
  if (length <= cell) {
    *n = 1;
    *step = 0.0;
    return;
  }
  const double max_step = cell * (1.0 - overlap);
  *n = static_cast<int>(std::ceil((length - cell) / max_step - 1e-9)) + 1;
  // A length longer than the cell by a rounding error is one cell (the step would be 0 / 0).
  *step = *n > 1 ? (length - cell) / (*n - 1) : 0.0;
}

}  // namespace

std::vector<PlannedView> PlanScanViews(const WorkspaceRegion& region, const ScanViewParams& p) {
  detail::WithPrefix("region.", [&] { region.Validate(); });
  p.Validate();
  const double h = p.camera_B.z() - region.floor_z_W;
  if (!(h > 0)) {
    throw std::invalid_argument("camera_B.z must be above region.floor_z_W, got " +
                                std::to_string(p.camera_B.z()) +
                                " <= " + std::to_string(region.floor_z_W));
  }
  const ViewFootprint f = ComputeViewFootprint(p, h);
  if (!(f.far_m > f.near_m) || !(f.half_width_m > 0)) {
    throw std::invalid_argument(
        "ScanViewParams: the camera does not see the arm's band (standoff_m, reach_depth_m, "
        "reach_width_m) within its pitch range (min_pitch_rad, max_pitch_rad)");
  }
  const double cell_depth = f.far_m - f.near_m;
  const double cell_width = 2.0 * f.half_width_m;

  // Local frame: u along the long side from the end the scan starts at, v across from the side
  // it starts from.
  const Eigen::Vector2d size = region.max_W - region.min_W;
  const bool long_x = size.x() > size.y();
  const int iu = long_x ? 0 : 1, iv = long_x ? 1 : 0;
  const Eigen::Vector2d centre = 0.5 * (region.min_W + region.max_W);
  bool v_from_max = false, u_from_max = false;
  if (p.start_W) {
    v_from_max = (*p.start_W)[iv] > centre[iv];
    u_from_max = (*p.start_W)[iu] > centre[iu];
  }
  const double L = size[iu], D = size[iv];
  Eigen::Vector2d origin, e_u = Eigen::Vector2d::Zero(), e_v = Eigen::Vector2d::Zero();
  origin[iu] = u_from_max ? region.max_W[iu] : region.min_W[iu];
  origin[iv] = v_from_max ? region.max_W[iv] : region.min_W[iv];
  e_u[iu] = u_from_max ? -1.0 : 1.0;
  e_v[iv] = v_from_max ? -1.0 : 1.0;
  const auto to_W = [&](double u, double v) -> Eigen::Vector2d {
    return origin + u * e_u + v * e_v;
  };

  int rows = 0, cols = 0;
  double row_step = 0, col_step = 0;
  Tile(D, cell_depth, p.overlap, &rows, &row_step);
  Tile(L, cell_width, p.overlap, &cols, &col_step);
  const int near_rows = (rows + 1) / 2;
  const double row_depth = std::min(cell_depth, D), col_width = std::min(cell_width, L);
  const double yaw_in = std::atan2(e_v.y(), e_v.x());

  std::vector<PlannedView> views;
  for (int r = 0; r < rows; ++r) {
    const double v0 = r * row_step, v1 = v0 + row_depth;
    const bool from_near = r < near_rows;
    for (int k = 0; k < cols; ++k) {
      const int c = r % 2 == 0 ? k : cols - 1 - k;
      const double u0 = c * col_step, u1 = u0 + col_width;
      PlannedView view;
      view.row = r;
      view.column = k;
      const double u_mid = 0.5 * (u0 + u1);
      if (from_near) {
        view.base_W = to_W(u_mid, v0 - f.near_m);
        view.base_yaw_rad = yaw_in;
      } else {
        view.base_W = to_W(u_mid, v1 + f.near_m);
        view.base_yaw_rad = std::remainder(yaw_in + std::numbers::pi, 2 * std::numbers::pi);
      }
      const Eigen::Vector2d a = to_W(u0, v0), b = to_W(u1, v1);
      view.coverage_W = Eigen::AlignedBox2d(a.cwiseMin(b), a.cwiseMax(b));
      const Eigen::Vector2d mid = view.coverage_W.center();
      view.look_at_W = {mid.x(), mid.y(), region.floor_z_W};
      views.push_back(view);
    }
  }
  return views;
}

std::vector<PlannedView> OtherSideViews(const std::vector<PlannedView>& views,
                                        const WorkspaceRegion& region) {
  detail::WithPrefix("region.", [&] { region.Validate(); });
  const double mirror_x = region.min_W.x() + region.max_W.x();
  std::vector<PlannedView> out = views;
  for (PlannedView& v : out) {
    v.base_W.x() = mirror_x - v.base_W.x();
    v.base_yaw_rad = std::remainder(v.base_yaw_rad + M_PI, 2 * M_PI);
    ++v.row;
  }
  return out;
}

double ScanPathLength(const std::vector<PlannedView>& views,
                      const std::optional<Eigen::Vector2d>& start_W) {
  double length = 0.0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (i > 0) {
      length += (views[i].base_W - views[i - 1].base_W).norm();
    } else if (start_W) {
      length += (views[0].base_W - *start_W).norm();
    }
  }
  return length;
}

}  // namespace pushgrasp
