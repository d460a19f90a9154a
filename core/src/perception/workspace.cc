#include "pushgrasp/core/perception/workspace.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

void BedWalls::Validate() const {
  detail::Check(inner_W.min().allFinite() && inner_W.max().allFinite() && !inner_W.isEmpty(),
                "walls.inner_W", "must be a finite, non-empty box", 0);
  detail::Check(detail::Finite(thickness_m) && thickness_m > 0, "walls.thickness_m",
                "must be finite and > 0", thickness_m);
  detail::Check(detail::Finite(top_z_W), "walls.top_z_W", "must be finite", top_z_W);
}

void WallFitParams::Validate() const {
  detail::Check(detail::Finite(search_m) && search_m > 0, "wall_fit.search_m",
                "must be finite and > 0", search_m);
  detail::Check(detail::Finite(band_m) && band_m > 0, "wall_fit.band_m", "must be finite and > 0",
                band_m);
  detail::Check(min_points >= 1, "wall_fit.min_points", "must be >= 1", min_points);
  detail::Check(min_length_fraction > 0 && min_length_fraction <= 1, "wall_fit.min_length_fraction",
                "must be in (0, 1]", min_length_fraction);
}

WallFit FitBedWalls(const PointCloud& cloud_C, const Eigen::Isometry3d& X_WC, const BedWalls& walls,
                    const WallFitParams& params) {
  walls.Validate();
  params.Validate();
  const Eigen::Isometry3f X = X_WC.cast<float>();
  const double half_t = 0.5 * walls.thickness_m;
  const Eigen::Vector2d lo = walls.inner_W.min(), hi = walls.inner_W.max();
  // Centre lines of the tops: near and far walls (across x), then the sides (across y).
  const double centre[4] = {lo.x() - half_t, hi.x() + half_t, lo.y() - half_t, hi.y() + half_t};
  std::vector<double> seen[4], along[4];
  const double s = params.search_m;
  for (const Eigen::Vector3f& p : cloud_C.points) {
    if (!std::isfinite(p.z())) continue;
    const Eigen::Vector3d q = (X * p).cast<double>();
    if (std::abs(q.z() - walls.top_z_W) > params.band_m) continue;
    // Along a wall, away from the corners where the other walls' tops lie.
    const bool along_x = q.y() > lo.y() + s && q.y() < hi.y() - s;
    const bool along_y = q.x() > lo.x() + s && q.x() < hi.x() - s;
    for (int w = 0; w < 4; ++w) {
      const double across = w < 2 ? q.x() : q.y();
      if ((w < 2 ? along_x : along_y) && std::abs(across - centre[w]) < s) {
        seen[w].push_back(across);
        along[w].push_back(w < 2 ? q.y() : q.x());
      }
    }
  }
  WallFit fit;
  double sum[2] = {0.0, 0.0};
  for (int w = 0; w < 4; ++w) {
    std::vector<double>& v = seen[w];
    if (static_cast<int>(v.size()) < params.min_points) continue;
    std::vector<double>& a = along[w];
    const auto at = [&](double f) {
      const auto it =
          a.begin() + static_cast<std::ptrdiff_t>(f * static_cast<double>(a.size() - 1));
      std::nth_element(a.begin(), it, a.end());
      return *it;
    };
    const double length = w < 2 ? hi.y() - lo.y() - 2 * s : hi.x() - lo.x() - 2 * s;
    if (at(0.95) - at(0.05) < params.min_length_fraction * length) continue;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    sum[w / 2] += *mid - centre[w];
    ++(w < 2 ? fit.walls_x : fit.walls_y);
  }
  if (fit.walls_x > 0) fit.offset_W.x() = sum[0] / fit.walls_x;
  if (fit.walls_y > 0) fit.offset_W.y() = sum[1] / fit.walls_y;
  return fit;
}

}  // namespace pushgrasp
