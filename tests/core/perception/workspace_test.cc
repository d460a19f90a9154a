#include "pushgrasp/core/perception/workspace.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushgrasp {
namespace {

TEST(WorkspaceTest, CropsPointsOutsideTheRegionInWorldCoordinates) {
  // Camera 1 m above the origin of W looking straight down (optical z = -z_W, x = x_W).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X_WC.translation() = Eigen::Vector3d(0, 0, 1.0);
  WorkspaceRegion region;
  region.min_W = {-0.1, -0.1};
  region.max_W = {0.1, 0.2};
  region.floor_z_W = 0.0;
  region.max_height_m = 0.3;
  PointCloud cloud{4, 1, {}};
  cloud.points = {{0.0f, 0.0f, 1.0f},    // W (0, 0, 0): inside
                  {0.15f, 0.0f, 1.0f},   // W x = 0.15: outside
                  {0.0f, -0.15f, 1.0f},  // W y = 0.15: inside (y flips)
                  {0.0f, 0.0f, 0.5f}};   // W z = 0.5: above the region
  EXPECT_EQ(CropToWorkspace(X_WC, region, &cloud), 2);
  EXPECT_TRUE(std::isfinite(cloud.points[0].z()));
  EXPECT_TRUE(std::isnan(cloud.points[1].z()));
  EXPECT_TRUE(std::isfinite(cloud.points[2].z()));
  EXPECT_TRUE(std::isnan(cloud.points[3].z()));
  EXPECT_TRUE(region.Contains({0.05, 0.15, 0.1}));
}

// The default bed's walls (tops at 0.81, 2 cm thick) as points on a 5 mm grid, the gravel at 0.75
// and a 6 cm stone near the far wall, seen by a camera whose odometry is off by `error_W`: the
// fit finds the error on both axes from the wall tops and ignores the gravel and the stone.
PointCloud BedSeenWith(const Eigen::Isometry3d& X_WC, const Eigen::Vector2d& error_W,
                       bool with_far_wall) {
  const BedWalls walls;
  PointCloud cloud;
  const auto add = [&](double x, double y, double z) {
    // A point truly at (x, y, z) appears shifted by -error in the frame odometry believes in.
    const Eigen::Vector3d p_W(x + error_W.x(), y + error_W.y(), z);
    cloud.points.push_back((X_WC.inverse() * p_W).cast<float>());
  };
  const Eigen::Vector2d lo = walls.inner_W.min(), hi = walls.inner_W.max();
  for (double x = lo.x() - 0.02; x <= hi.x() + 0.02 + 1e-9; x += 0.005) {
    for (double y = lo.y() - 0.02; y <= hi.y() + 0.02 + 1e-9; y += 0.005) {
      const bool inside = x > lo.x() && x < hi.x() && y > lo.y() && y < hi.y();
      if (!with_far_wall && x > hi.x()) continue;
      const bool stone = std::hypot(x - 1.0, y) < 0.03;
      add(x, y, inside ? (stone ? 0.81 : 0.75 + 0.01 * std::sin(40 * x) * std::cos(40 * y)) : 0.81);
    }
  }
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

TEST(WorkspaceTest, TheWallTopsTellTheOdometrysErrorOnEachAxis) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // looking along +x_W
  X_WC.translation() = Eigen::Vector3d(0.1, 0.0, 1.6);
  const BedWalls walls;
  const WallFit none = FitBedWalls(BedSeenWith(X_WC, {0, 0}, true), X_WC, walls);
  EXPECT_EQ(none.walls_x, 2);
  EXPECT_EQ(none.walls_y, 2);
  EXPECT_NEAR(none.offset_W.x(), 0.0, 0.003);
  EXPECT_NEAR(none.offset_W.y(), 0.0, 0.003);
  const WallFit drifted = FitBedWalls(BedSeenWith(X_WC, {-0.04, 0.03}, true), X_WC, walls);
  EXPECT_NEAR(drifted.offset_W.x(), -0.04, 0.003);
  EXPECT_NEAR(drifted.offset_W.y(), 0.03, 0.003);
  // Without the far wall x comes from the near wall alone: the stone at the walls' height near
  // where the far wall would be is too short to pass for it.
  const WallFit near = FitBedWalls(BedSeenWith(X_WC, {0.05, 0.0}, false), X_WC, walls);
  EXPECT_EQ(near.walls_x, 1);
  EXPECT_NEAR(near.offset_W.x(), 0.05, 0.003);
  // Nothing at the walls' height: no wall, no offset.
  PointCloud gravel;
  gravel.points = {Eigen::Vector3f(0.0f, 0.8f, 0.7f)};
  const WallFit blind = FitBedWalls(gravel, X_WC, walls);
  EXPECT_EQ(blind.walls_x + blind.walls_y, 0);
  EXPECT_TRUE(blind.offset_W.isZero());
  BedWalls bad = walls;
  bad.thickness_m = 0.0;
  EXPECT_THROW(FitBedWalls(gravel, X_WC, bad), std::invalid_argument);
  WallFitParams bad_params;
  bad_params.min_points = 0;
  EXPECT_THROW(FitBedWalls(gravel, X_WC, walls, bad_params), std::invalid_argument);
  bad_params = WallFitParams{};
  bad_params.min_length_fraction = 0.0;
  EXPECT_THROW(FitBedWalls(gravel, X_WC, walls, bad_params), std::invalid_argument);
}

TEST(WorkspaceTest, RejectsAnEmptyRegion) {
  WorkspaceRegion region;
  region.max_W = region.min_W;
  PointCloud cloud;
  EXPECT_THROW(CropToWorkspace(Eigen::Isometry3d::Identity(), region, &cloud),
               std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
