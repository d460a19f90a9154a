// The PCD functions load PCL (the pushgrasp_io_pcl module) on their first call, not at start.
// Each test runs in its own process (gtest_discover_tests), so "not loaded yet" is well defined.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/pcd.h"
#include "testing/measure.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;

using testing::Mapped;

TEST(PcdLoaderTest, PclIsMappedOnlyAfterTheFirstRead) {
  EXPECT_FALSE(Mapped("libpcl_")) << "the program itself must not link PCL";
  EXPECT_FALSE(Mapped("libpushgrasp_io_pcl"));
  // The extension check needs no module.
  EXPECT_THROW(ReadPointCloud("cloud.xyz"), IoError);
  EXPECT_FALSE(Mapped("libpushgrasp_io_pcl"));

  const PointCloud cloud = ReadPointCloud(fs::path(PUSHGRASP_REAL_DATA_DIR) / "pcl" /
                                          "table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(cloud.width, 640);
  EXPECT_TRUE(Mapped("libpushgrasp_io_pcl"));
  EXPECT_TRUE(Mapped("libpcl_io"));
}

TEST(PcdLoaderTest, ModuleErrorsReachTheCallerAsIoError) {
  // Thrown inside the module, caught here by type.
  EXPECT_THROW(ReadPcd("/nonexistent/cloud.pcd"), IoError);
  EXPECT_THROW(WritePcd("/nonexistent/dir/cloud.pcd", PointCloud{}), IoError);
}

}  // namespace
}  // namespace pushgrasp
