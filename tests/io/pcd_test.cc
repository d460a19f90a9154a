#include "pushgrasp/io/pcd.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kData = PUSHGRASP_REAL_DATA_DIR;

int CountValid(const PointCloud& cloud) {
  int n = 0;
  for (const auto& p : cloud.points) n += p.allFinite();
  return n;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

class PcdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pushgrasp_pcd_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Reading `path` must throw IoError naming it, and print nothing.
  static void ExpectIoError(const fs::path& path, const std::string& detail = "") {
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    std::string message;
    try {
      ReadPcd(path);
    } catch (const IoError& e) {
      message = e.what();
    }
    const std::string out = ::testing::internal::GetCapturedStdout();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_THAT(message, HasSubstr(path.string())) << "no IoError naming the file";
    EXPECT_THAT(message, HasSubstr(detail));
    EXPECT_EQ(out + err, "") << "PCL printed while reading " << path;
  }

  fs::path dir_;
};

struct RealCloud {
  const char* file;
  int width;
  int height;
  double min_valid;  // fraction of points with finite x, y, z
  double max_valid;
};

TEST_F(PcdTest, RealCloudsHaveTheirDocumentedShapeAndValidFraction) {
  const RealCloud clouds[] = {
      {"pcl/table_scene_mug_stereo_textured.pcd", 640, 480, 0.675, 0.69},
      {"pcl/milk_cartoon_all_small_clorox.pcd", 640, 480, 0.785, 0.80},
      {"pcl/grabber_sequences/pcd/frame_20121214T142255.814212.pcd", 640, 480, 0.875, 0.89},
      {"pcl/grabber_sequences/pcd/frame_20121214T142256.068683.pcd", 640, 480, 0.875, 0.89},
      {"pcl/grabber_sequences/pcd/frame_20121214T142256.332395.pcd", 640, 480, 0.875, 0.89},
      {"pcl/milk.pcd", 13704, 1, 1.0, 1.0},
      {"pcl/sac_plane_test.pcd", 3283, 1, 1.0, 1.0},
      {"gpd/krylon.pcd", 4467, 1, 1.0, 1.0},
  };
  for (const RealCloud& c : clouds) {
    SCOPED_TRACE(c.file);
    const PointCloud cloud = ReadPcd(kData / c.file);
    EXPECT_EQ(cloud.width, c.width);
    EXPECT_EQ(cloud.height, c.height);
    ASSERT_EQ(cloud.points.size(), std::size_t(c.width) * c.height);
    const double valid = double(CountValid(cloud)) / cloud.points.size();
    EXPECT_GE(valid, c.min_valid);
    EXPECT_LE(valid, c.max_valid);
  }
}

TEST_F(PcdTest, EveryPcdUnderTheRealDataDirLoads) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kData)) {
    if (entry.path().extension() != ".pcd") continue;
    SCOPED_TRACE(entry.path().string());
    const PointCloud cloud = ReadPcd(entry.path());
    EXPECT_GT(CountValid(cloud), 0);
    EXPECT_EQ(cloud.points.size(), std::size_t(cloud.width) * cloud.height);
    ++files;
  }
  EXPECT_EQ(files, 8);
}

TEST_F(PcdTest, KrylonOldHeaderGivesItsAsciiValues) {
  const PointCloud cloud = ReadPcd(kData / "gpd/krylon.pcd");
  ASSERT_EQ(cloud.size(), 4467u);
  EXPECT_FLOAT_EQ(cloud.points[0].x(), -0.002724f);
  EXPECT_FLOAT_EQ(cloud.points[0].y(), -0.019454f);
  EXPECT_FLOAT_EQ(cloud.points[0].z(), -0.054271f);
}

TEST_F(PcdTest, ViewpointIsNotApplied) {
  // The mug cloud's VIEWPOINT is a half turn about x; applied, it would put the scene at z < 0.
  const PointCloud cloud = ReadPcd(kData / "pcl/table_scene_mug_stereo_textured.pcd");
  int in_front = 0;
  for (const auto& p : cloud.points) in_front += p.allFinite() && p.z() > 0.0f;
  EXPECT_EQ(in_front, CountValid(cloud));
  // Organized layout kept: the point at pixel (u, v) projects back to about (u, v).
  const double fx = 964.36, cx = 319.81, cy = 223.36;
  int checked = 0;
  for (int v = 0; v < cloud.height; v += 37) {
    for (int u = 0; u < cloud.width; u += 41) {
      const Eigen::Vector3f& p = cloud.points[v * cloud.width + u];
      if (!p.allFinite()) continue;
      EXPECT_NEAR(fx * p.x() / p.z() + cx, u, 3.0);
      EXPECT_NEAR(fx * p.y() / p.z() + cy, v, 3.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST_F(PcdTest, OrganizedRoundTripKeepsLayoutAndNaN) {
  PointCloud cloud;
  cloud.width = 4;
  cloud.height = 3;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 12; ++i) {
    cloud.points.emplace_back(i % 5 == 0 ? Eigen::Vector3f(nan, nan, nan)
                                         : Eigen::Vector3f(0.1f * i, -0.2f * i, 1.0f + i));
  }
  const fs::path path = dir_ / "organized.pcd";
  WritePcd(path, cloud);
  const PointCloud back = ReadPcd(path);
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  ASSERT_EQ(back.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    if (i % 5 == 0) {
      EXPECT_TRUE(back.points[i].array().isNaN().all()) << i;
    } else {
      EXPECT_EQ(back.points[i], cloud.points[i]) << i;
    }
  }
  EXPECT_THAT(ReadBytes(path), HasSubstr("DATA binary\n"));
}

TEST_F(PcdTest, RealCloudRoundTripIsExact) {
  const PointCloud cloud = ReadPcd(kData / "pcl/milk.pcd");
  const fs::path path = dir_ / "milk.pcd";
  WritePcd(path, cloud);
  const PointCloud back = ReadPcd(path);
  EXPECT_EQ(back.width, cloud.width);
  EXPECT_EQ(back.height, 1);
  EXPECT_EQ(back.points, cloud.points);
}

TEST_F(PcdTest, EmptyCloudRoundTrips) {
  const fs::path path = dir_ / "empty.pcd";
  WritePcd(path, PointCloud{});
  const PointCloud back = ReadPcd(path);
  EXPECT_EQ(back.size(), 0u);
}

TEST_F(PcdTest, TruncatedFilesAreIoErrors) {
  const fs::path sources[] = {
      kData / "pcl/table_scene_mug_stereo_textured.pcd",  // binary_compressed
      kData / "gpd/krylon.pcd",                           // ascii
      dir_ / "binary.pcd",                                // binary, written below
  };
  WritePcd(sources[2], ReadPcd(kData / "pcl/milk.pcd"));
  for (const fs::path& source : sources) {
    const std::string bytes = ReadBytes(source);
    const std::size_t header = bytes.find("DATA");
    ASSERT_NE(header, std::string::npos);
    const std::size_t data = bytes.find('\n', header) + 1;
    for (std::size_t length : {header, data, data + 5, data + (bytes.size() - data) / 2,
                               data + (bytes.size() - data) * 9 / 10}) {
      SCOPED_TRACE(source.string() + " cut at " + std::to_string(length));
      const fs::path cut = dir_ / ("cut_" + std::to_string(length) + ".pcd");
      WriteBytes(cut, bytes.substr(0, length));
      ExpectIoError(cut);
    }
  }
}

TEST_F(PcdTest, CorruptCompressedDataIsAnIoError) {
  std::string bytes = ReadBytes(kData / "pcl/milk_cartoon_all_small_clorox.pcd");
  const std::size_t data = bytes.find('\n', bytes.find("DATA")) + 1;
  for (std::size_t i = data + 8; i < data + 4096; ++i) bytes[i] = '\xff';
  const fs::path path = dir_ / "corrupt.pcd";
  WriteBytes(path, bytes);
  ExpectIoError(path);
}

TEST_F(PcdTest, GarbageEmptyMissingAndDirectoryAreIoErrors) {
  std::string garbage(5000, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 7919) % 251);
  WriteBytes(dir_ / "garbage.pcd", garbage);
  ExpectIoError(dir_ / "garbage.pcd");
  WriteBytes(dir_ / "empty.pcd", "");
  ExpectIoError(dir_ / "empty.pcd");
  WriteBytes(dir_ / "text.pcd", "hello\nworld\n");
  ExpectIoError(dir_ / "text.pcd");
  ExpectIoError(dir_ / "missing.pcd", "no such file");
  ExpectIoError(dir_, "not a regular file");
}

TEST_F(PcdTest, CloudWithoutXyzIsAnIoError) {
  WriteBytes(dir_ / "normals.pcd",
             "VERSION 0.7\nFIELDS normal_x normal_y normal_z\nSIZE 4 4 4\nTYPE F F F\n"
             "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 1\n0 1 0\n");
  ExpectIoError(dir_ / "normals.pcd", "'x'");
  WriteBytes(dir_ / "xy.pcd",
             "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
             "POINTS 1\nDATA ascii\n1 2\n");
  ExpectIoError(dir_ / "xy.pcd", "'z'");
}

TEST_F(PcdTest, InconsistentHeadersAreIoErrors) {
  const std::string tail = "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n" + std::string(12, '\0');
  WriteBytes(dir_ / "types.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F\nCOUNT 1 1 1\n" + tail);
  ExpectIoError(dir_ / "types.pcd", "2 TYPEs");
  WriteBytes(dir_ / "half.pcd", "FIELDS x y z\nSIZE 2 4 4\nTYPE F F F\n" + tail);
  ExpectIoError(dir_ / "half.pcd", "float of 2 bytes");
  WriteBytes(dir_ / "points.pcd",
             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n");
  ExpectIoError(dir_ / "points.pcd", "POINTS 3");
  WriteBytes(dir_ / "data.pcd",
             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\n"
             "DATA binary_lzma\n");
  ExpectIoError(dir_ / "data.pcd", "binary_lzma");
  WriteBytes(dir_ / "rows.pcd",
             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\n"
             "DATA ascii\n1 2 3\n4 5\n");
  ExpectIoError(dir_ / "rows.pcd", "2 values, expected 3");
  // A header line of blanks only: PCL's parser segfaulted on it (found by fuzz_pcd,
  // fuzz/regressions/pcd/). Empty lines stay allowed.
  WriteBytes(dir_ / "blank.pcd", "# .PCD v0.7\n\t\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + tail);
  ExpectIoError(dir_ / "blank.pcd", "line 2 holds only blanks");
  WriteBytes(dir_ / "empty_line.pcd",
             "# .PCD v0.7\n\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + tail);
  EXPECT_EQ(ReadPcd(dir_ / "empty_line.pcd").points.size(), 1u);
  // PCL reads on after DATA while a line starts with a header word, and threw std::out_of_range
  // on binary data that began with "DATA" (found by fuzz_pcd in CI).
  const std::string header =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary\n";
  WriteBytes(dir_ / "data_word.pcd", header + "DATA" + std::string(8, '\x3f'));
  ExpectIoError(dir_ / "data_word.pcd", "begins with the header word 'DATA'");
  WriteBytes(dir_ / "width_word.pcd", header + "WIDTH" + std::string(7, '\x3f'));
  ExpectIoError(dir_ / "width_word.pcd", "'WIDTH'");
  WriteBytes(dir_ / "other_bytes.pcd", header + "DAT" + std::string(9, '\x3f'));
  EXPECT_EQ(ReadPcd(dir_ / "other_bytes.pcd").points.size(), 1u);
}

TEST_F(PcdTest, MutatedFilesLoadOrThrowIoErrorButNeverCrash) {
  // Deterministic byte mutations of the header and the start of the body of each encoding.
  const fs::path sources[] = {kData / "gpd/krylon.pcd", kData / "pcl/milk.pcd", dir_ / "bin.pcd"};
  WritePcd(sources[2], ReadPcd(kData / "gpd/krylon.pcd"));
  const char replacements[] = {'0', '9', ' ', '\n', '-', 'x', '\0', '\xff', '.', 'e'};
  std::uint32_t state = 12345;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int errors = 0;
  for (const fs::path& source : sources) {
    const std::string original = ReadBytes(source);
    const std::size_t span = original.find("DATA") + 64;
    for (int trial = 0; trial < 150; ++trial) {
      std::string bytes = original;
      for (int k = 0; k < 1 + trial % 3; ++k) {
        bytes[next() % span] = replacements[next() % sizeof(replacements)];
      }
      const fs::path path = dir_ / "mutated.pcd";
      WriteBytes(path, bytes);
      ::testing::internal::CaptureStderr();
      try {
        const PointCloud cloud = ReadPcd(path);
        EXPECT_EQ(cloud.points.size(), std::size_t(cloud.width) * cloud.height);
      } catch (const IoError& e) {
        EXPECT_THAT(e.what(), HasSubstr(path.string()));
        ++errors;
      }
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << bytes.substr(0, span);
    }
  }
  EXPECT_GT(errors, 100);
}

TEST_F(PcdTest, DoubleFieldsAreRead) {
  WriteBytes(dir_ / "double.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\n"
             "HEIGHT 1\nPOINTS 2\nDATA ascii\n1.5 2.5 3.5\nnan nan nan\n");
  const PointCloud cloud = ReadPcd(dir_ / "double.pcd");
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3f(1.5f, 2.5f, 3.5f));
  EXPECT_FALSE(cloud.points[1].allFinite());
}

TEST_F(PcdTest, HugeCoordinatesAndPointsBehindTheCameraAreInvalid) {
  // Finite but absurd values (a mutated float) and, in an organized cloud, points at or behind
  // the camera are read as NaN, like holes.
  PointCloud cloud;
  cloud.width = 6;
  cloud.height = 1;
  cloud.points = {{3e38f, 0, 1}, {0, -2e4f, 1}, {0, 0, 1e4f}, {1, 2, -3}, {0, 0, 0}, {1, 1, 1}};
  WritePcd(dir_ / "huge.pcd", cloud);
  PointCloud back = ReadPcd(dir_ / "huge.pcd");
  ASSERT_EQ(back.size(), 6u);
  EXPECT_FALSE(back.points[0].allFinite());
  EXPECT_FALSE(back.points[1].allFinite());
  for (int i = 2; i < 6; ++i) EXPECT_EQ(back.points[i], cloud.points[i]) << i;  // unorganized
  cloud.width = 3;
  cloud.height = 2;
  WritePcd(dir_ / "organized.pcd", cloud);
  back = ReadPcd(dir_ / "organized.pcd");
  EXPECT_EQ(CountValid(back), 2);  // z = 1e4 and (1, 1, 1); not z = -3 or (0, 0, 0)
  EXPECT_EQ(back.points[2], cloud.points[2]);
  EXPECT_EQ(back.points[5], cloud.points[5]);
}

TEST_F(PcdTest, AsciiValuesThatAreNotNumbersAreIoErrors) {
  // `abc` used to load as valid points at 0.
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "POINTS 2\nDATA ascii\n";
  WriteBytes(dir_ / "abc.pcd", header + "1 2 3\nabc def ghi\n");
  ExpectIoError(dir_ / "abc.pcd", "point 2: 'abc' is not a number");
  WriteBytes(dir_ / "tail.pcd", header + "1 2 3x\n4 5 6\n");
  ExpectIoError(dir_ / "tail.pcd", "'3x' is not a number");
  WriteBytes(dir_ / "ok.pcd", header + "1 -2.5e-1 nan\n4 5 inf\n");
  EXPECT_EQ(ReadPcd(dir_ / "ok.pcd").size(), 2u);
}

TEST_F(PcdTest, WriteFailuresLeaveNothingBehind) {
  PointCloud bad;
  bad.width = 3;
  bad.height = 2;
  bad.points.resize(5);
  const fs::path path = dir_ / "bad.pcd";
  EXPECT_THROW(WritePcd(path, bad), IoError);
  EXPECT_THROW(WritePcd(dir_ / "no_such_dir" / "x.pcd", ReadPcd(kData / "gpd/krylon.pcd")),
               IoError);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(PcdTest, FailedWriteKeepsThePreviousFile) {
  const fs::path path = dir_ / "keep.pcd";
  WritePcd(path, ReadPcd(kData / "gpd/krylon.pcd"));
  const std::string before = ReadBytes(path);
  PointCloud bad;
  bad.width = 2;
  bad.points.resize(1);
  EXPECT_THROW(WritePcd(path, bad), IoError);
  EXPECT_EQ(ReadBytes(path), before);
}

}  // namespace
}  // namespace pushgrasp

namespace pushgrasp {
namespace {

class PlyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pushgrasp_ply_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PlyTest, RealMeshesAndCloudsLoadTheirVertices) {
  const PointCloud stone = ReadPly(kData / "augmented_stacking/stone_0.ply");  // ascii mesh
  EXPECT_EQ(stone.size(), 162u);
  EXPECT_EQ(stone.height, 1);
  Eigen::Vector3f lo = stone.points[0], hi = stone.points[0];
  for (const auto& p : stone.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(hi.x() - lo.x(), 0.149, 0.002);  // SOURCES.md: 0.149 x 0.214 x 0.147 m
  EXPECT_NEAR(hi.y() - lo.y(), 0.214, 0.002);
  EXPECT_NEAR(hi.z() - lo.z(), 0.147, 0.002);
  const PointCloud grid = ReadPointCloud(kData / "augmented_stacking/tempcloud.ply");  // binary
  EXPECT_EQ(grid.size(), 120000u);
  EXPECT_EQ(CountValid(grid), 120000);
}

TEST_F(PlyTest, TruncatedAndForeignFilesAreIoErrors) {
  const std::string bytes = ReadBytes(kData / "augmented_stacking/tempcloud.ply");
  WriteBytes(dir_ / "cut.ply", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadPly(dir_ / "cut.ply"), IoError);
  WriteBytes(dir_ / "header.ply", bytes.substr(0, 60));
  EXPECT_THROW(ReadPly(dir_ / "header.ply"), IoError);
  WriteBytes(dir_ / "garbage.ply", "hello\n");
  EXPECT_THROW(ReadPly(dir_ / "garbage.ply"), IoError);
  EXPECT_THROW(ReadPly(dir_ / "missing.ply"), IoError);
  EXPECT_THROW(ReadPointCloud(kData / "vpg/blocks/0.obj"), IoError);
}

TEST_F(PlyTest, HeaderCountsBeyondTheFileAreIoErrors) {
  // A header announcing 4e9 vertices made PCL allocate what it announced.
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const fs::path path = dir_ / (std::string(format) + ".ply");
    WriteBytes(path, std::string("ply\nformat ") + format +
                         " 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                         "property float z\nend_header\n1 2 3\n");
    try {
      ReadPly(path);
      ADD_FAILURE() << format;
    } catch (const IoError& e) {
      EXPECT_THAT(e.what(), HasSubstr("truncated")) << format;
    }
  }
}

TEST_F(PlyTest, AListPropertyOfTheVerticesIsAnIoError) {
  // PCL sizes a vertex list by the first vertex and aborted (an assert) on a longer list after it;
  // found by fuzz_ply (fuzz/regressions/ply/).
  for (const char* format : {"ascii", "binary_big_endian"}) {
    const fs::path path = dir_ / (std::string(format) + "_list.ply");
    std::string body = std::string(format) == "ascii" ? "0 0 0 1 5\n1 0 0 3 5 6 7\n" : "";
    if (body.empty()) {
      const unsigned char v0[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 5};
      const unsigned char v1[] = {0x3f, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0,
                                  0,    5,    0, 0, 0, 6, 0, 0, 0, 7, 0, 0, 0, 0};
      body.assign(reinterpret_cast<const char*>(v0), sizeof(v0));
      body.append(reinterpret_cast<const char*>(v1), sizeof(v1) - 1);
    }
    WriteBytes(path, std::string("ply\nformat ") + format +
                         " 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                         "property float z\nproperty list uchar int ids\nend_header\n" +
                         body);
    try {
      ReadPly(path);
      ADD_FAILURE() << format;
    } catch (const IoError& e) {
      EXPECT_THAT(e.what(), HasSubstr("list property")) << format;
      EXPECT_THAT(e.what(), HasSubstr(path.string())) << format;
    }
  }
}

}  // namespace
}  // namespace pushgrasp
