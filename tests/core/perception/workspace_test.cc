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

TEST(WorkspaceTest, RejectsAnEmptyRegion) {
  WorkspaceRegion region;
  region.max_W = region.min_W;
  PointCloud cloud;
  EXPECT_THROW(CropToWorkspace(Eigen::Isometry3d::Identity(), region, &cloud),
               std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
