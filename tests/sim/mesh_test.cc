#include "pushgrasp/sim/mesh.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace pushgrasp::sim {
namespace {

const std::filesystem::path kReal(PUSHGRASP_REAL_DATA_DIR);

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("pushgrasp_mesh_" + name);
}

TEST(MeshTest, ReadsTheScannedStone) {
  const Vertices v = ReadPlyVertices(kReal / "augmented_stacking" / "stone_0.ply");
  ASSERT_EQ(v.size(), 162u);
  EXPECT_NEAR(v[0].x(), 0.0678309, 1e-7);
  EXPECT_NEAR(v[0].z(), -0.0345693, 1e-7);
  const Vertices n = Normalized(v, 0.05);
  EXPECT_NEAR(MaxExtent(n), 0.05, 1e-12);
}

TEST(MeshTest, ReadsBinaryPlyWithExtraProperties) {
  const auto path = Temp("binary.ply");
  {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
           "property uchar red\nproperty double y\nproperty float z\nelement face 0\n"
           "property list uchar int vertex_indices\nend_header\n";
    auto put = [&](auto value) { out.write(reinterpret_cast<const char*>(&value), sizeof value); };
    put(1.5f), put(std::uint8_t{7}), put(2.25), put(-3.0f);
    put(0.5f), put(std::uint8_t{9}), put(-1.0), put(4.0f);
  }
  const Vertices v = ReadPlyVertices(path);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], Eigen::Vector3d(1.5, 2.25, -3.0));
  EXPECT_EQ(v[1], Eigen::Vector3d(0.5, -1.0, 4.0));
}

TEST(MeshTest, MalformedFilesNameTheFile) {
  const auto bad = Temp("bad.ply");
  std::ofstream(bad) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n1 2 3\n4 5\n";
  try {
    ReadPlyVertices(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos);
  }
  const auto not_ply = Temp("not.ply");
  std::ofstream(not_ply) << "hello\n";
  EXPECT_THROW(ReadPlyVertices(not_ply), std::runtime_error);
  EXPECT_THROW(ReadPlyVertices("/nonexistent.ply"), std::runtime_error);
  const auto bad_obj = Temp("bad.obj");
  std::ofstream(bad_obj) << "v 1 2 3\nv 1 x 3\n";
  EXPECT_THROW(ReadObjVertices(bad_obj), std::runtime_error);
}

TEST(MeshTest, ReadsVpgBlocks) {
  const Vertices v = ReadObjVertices(kReal / "vpg" / "blocks" / "0.obj");
  EXPECT_EQ(v.size(), 26u);
  EXPECT_NEAR(v[0].x(), 0.024002, 1e-9);
}

TEST(MeshTest, RandomStonesHaveTheirSizeAndAreSeeded) {
  Rng a(3), b(3);
  Eigen::Vector3d mean_ext = Eigen::Vector3d::Zero();
  for (int i = 0; i < 20; ++i) {
    const Vertices s = RandomStone(a, 0.03 + 0.0025 * i);
    EXPECT_EQ(s, RandomStone(b, 0.03 + 0.0025 * i));
    EXPECT_EQ(s.size(), 24u);
    EXPECT_NEAR(MaxExtent(s), 0.03 + 0.0025 * i, 1e-12);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1), hi = -lo;
    for (const auto& p : s) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Eigen::Vector3d ext = hi - lo;
    EXPECT_GT(ext.minCoeff(), 0.3 * ext.maxCoeff());
    mean_ext += ext / ext.maxCoeff() / 20;
  }
  // Long along x, flattest along z on average (radial jitter blurs single stones): they rest flat.
  EXPECT_GT(mean_ext.x(), mean_ext.y());
  EXPECT_GT(mean_ext.y(), mean_ext.z());
  RandomStoneParams p;
  p.num_points = 3;
  EXPECT_THROW(RandomStone(a, 0.05, p), std::invalid_argument);
  EXPECT_THROW(Normalized({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, 1.0),
               std::invalid_argument);
}

TEST(MeshTest, HeaderCountsAreCheckedAgainstTheFileBeforeAllocating) {
  // A header announcing 4e9 vertices used to reserve 96 GB.
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const auto path = Temp(std::string("huge_") + format + ".ply");
    std::ofstream(path) << "ply\nformat " << format << " 1.0\nelement vertex 4000000000\n"
                        << "property float x\nproperty float y\nproperty float z\nend_header\n"
                        << "1 2 3\n";
    try {
      ReadPlyVertices(path);
      FAIL() << format;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("more data than the file holds"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(ReadObjVertices("/dev/zero"), std::runtime_error);
}

TEST(MeshTest, ListLengthsAreCheckedBeforeTheirItemsAreRead) {
  // A face before the vertices whose list announces 3.6e9 items (fuzz_mesh_ply found it: the
  // count overflowed an int), a negative one and a fractional one in ascii.
  const std::string header =
      "element face 1\nproperty list uint int vertex_indices\nelement vertex 1\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  const auto binary = Temp("list_binary.ply");
  std::ofstream(binary, std::ios::binary)
      << "ply\nformat binary_big_endian 1.0\n"
      << header << std::string("\xd7\x0a\x00\x00", 4) << std::string(16, '\0');
  for (const std::string ascii_list : {"-1", "2.5", "3600000000"}) {
    const auto path = Temp("list_ascii.ply");
    std::ofstream(path) << "ply\nformat ascii 1.0\n" << header << ascii_list << " 0 0\n1 2 3\n";
    try {
      ReadPlyVertices(path);
      FAIL() << ascii_list;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("bad PLY list length"), std::string::npos) << e.what();
    }
  }
  try {
    ReadPlyVertices(binary);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad PLY list length"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushgrasp::sim
