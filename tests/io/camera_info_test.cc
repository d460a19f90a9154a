#include "pushgrasp/io/camera_info.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const fs::path kIntrinsics = fs::path(PUSHGRASP_REAL_DATA_DIR) / "pcl/grabber_sequences/intrinsics";

class CameraInfoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pushgrasp_camera_info_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  template <typename Error>
  std::string ErrorOf(const fs::path& path) {
    try {
      ReadCameraInfo(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "<no error>";
  }

  fs::path dir_;
};

constexpr const char* kIntrinsicsYaml =
    "width: 640\nheight: 480\nfx: 525.5\nfy: 524.25\ncx: 319.5\ncy: 239.75\n";

TEST_F(CameraInfoTest, GrabberXmlUsesTheDepthBlock) {
  for (const auto& entry : fs::directory_iterator(kIntrinsics)) {
    SCOPED_TRACE(entry.path().string());
    const CameraInfo info = ReadCameraInfo(entry.path());
    EXPECT_EQ(info.intrinsics.fx, 525.0);
    EXPECT_EQ(info.intrinsics.fy, 525.0);
    EXPECT_EQ(info.intrinsics.cx, 320.0);
    EXPECT_EQ(info.intrinsics.cy, 240.0);
    EXPECT_EQ(info.intrinsics.width, 0);
    EXPECT_EQ(info.intrinsics.height, 0);
    EXPECT_EQ(info.depth_scale, 0.001);
    EXPECT_FALSE(info.X_WC.has_value());
  }
}

TEST_F(CameraInfoTest, XmlDepthBlockWinsOverRgbBlock) {
  const fs::path path = Write(
      "cam.xml",
      "<rgb><focal_length_x>1</focal_length_x><focal_length_y>2</focal_length_y>"
      "<principal_point_x>3</principal_point_x><principal_point_y>4</principal_point_y></rgb>\n"
      "<depth>\n <focal_length_x> 570.5 </focal_length_x><focal_length_y>571</focal_length_y>\n"
      "<principal_point_x>314.25</principal_point_x><principal_point_y>235</principal_point_y>"
      "<z_multiplication_factor>0.0001</z_multiplication_factor></depth>");
  const CameraInfo info = ReadCameraInfo(path);
  EXPECT_EQ(info.intrinsics.fx, 570.5);
  EXPECT_EQ(info.intrinsics.fy, 571.0);
  EXPECT_EQ(info.intrinsics.cx, 314.25);
  EXPECT_EQ(info.intrinsics.cy, 235.0);
  EXPECT_EQ(info.depth_scale, 0.0001);
}

TEST_F(CameraInfoTest, XmlErrorsNameTheField) {
  const std::string good_x = "<focal_length_x>525</focal_length_x>";
  const std::string rest =
      "<principal_point_x>320</principal_point_x><principal_point_y>240</principal_point_y>";
  EXPECT_THAT(ErrorOf<ConfigError>(Write("a.xml", "<depth>" + good_x + rest + "</depth>")),
              HasSubstr("depth.focal_length_y"));
  EXPECT_THAT(
      ErrorOf<ConfigError>(Write(
          "b.xml", "<depth>" + good_x + "<focal_length_y>5x</focal_length_y>" + rest + "</depth>")),
      AllOf(HasSubstr("depth.focal_length_y"), HasSubstr("5x")));
  EXPECT_THAT(
      ErrorOf<ConfigError>(Write(
          "c.xml", "<depth>" + good_x + "<focal_length_y>-5</focal_length_y>" + rest + "</depth>")),
      HasSubstr("'fy'"));
  EXPECT_THAT(ErrorOf<ConfigError>(Write("d.xml", "<rgb>" + good_x + "</rgb>")),
              HasSubstr("depth"));
  EXPECT_THAT(ErrorOf<IoError>(Write("e.xml", "no markup here")), HasSubstr("e.xml"));
}

TEST_F(CameraInfoTest, YamlWithPoseRoundTrips) {
  CameraInfo info;
  info.intrinsics = CameraIntrinsics{320, 240, 262.1234567890123, 261.5, 159.75, 119.0 / 3.0};
  info.depth_scale = 0.000125;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, -0.25, 1.0 / 3.0);
  info.X_WC = X;
  const fs::path path = dir_ / "camera.yaml";
  WriteCameraInfoYaml(path, info);
  const CameraInfo back = ReadCameraInfo(path);
  EXPECT_EQ(back.intrinsics.width, 320);
  EXPECT_EQ(back.intrinsics.height, 240);
  EXPECT_EQ(back.intrinsics.fx, info.intrinsics.fx);
  EXPECT_EQ(back.intrinsics.fy, info.intrinsics.fy);
  EXPECT_EQ(back.intrinsics.cx, info.intrinsics.cx);
  EXPECT_EQ(back.intrinsics.cy, info.intrinsics.cy);
  EXPECT_EQ(back.depth_scale, info.depth_scale);
  ASSERT_TRUE(back.X_WC.has_value());
  EXPECT_EQ(back.X_WC->translation(), X.translation());
  EXPECT_TRUE(back.X_WC->linear().isApprox(X.linear(), 1e-14));
}

TEST_F(CameraInfoTest, XmlCameraRoundTripsThroughYamlWithoutSize) {
  const CameraInfo xml = ReadCameraInfo(kIntrinsics / "frame_20121214T142255.814212.xml");
  const fs::path path = dir_ / "from_xml.yml";
  WriteCameraInfoYaml(path, xml);
  const CameraInfo back = ReadCameraInfo(path);
  EXPECT_EQ(back.intrinsics.width, 0);
  EXPECT_EQ(back.intrinsics.fx, 525.0);
  EXPECT_EQ(back.intrinsics.cx, 320.0);
  EXPECT_EQ(back.depth_scale, 0.001);
}

TEST_F(CameraInfoTest, YamlDefaultsDepthScaleAndReadsPose) {
  const CameraInfo info = ReadCameraInfo(
      Write("c.yaml", std::string(kIntrinsicsYaml) +
                          "X_WC:\n  translation: [1, 2, 3]\n  quaternion: [0, 1, 0, 0]\n"));
  EXPECT_EQ(info.depth_scale, CameraInfo{}.depth_scale);
  EXPECT_EQ(info.intrinsics.fy, 524.25);
  ASSERT_TRUE(info.X_WC.has_value());
  EXPECT_EQ(info.X_WC->translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(
      info.X_WC->linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()));
}

TEST_F(CameraInfoTest, YamlErrorsNameTheField) {
  const std::string base = kIntrinsicsYaml;
  auto config_error = [&](const std::string& text) {
    return ErrorOf<ConfigError>(Write("bad.yaml", text));
  };
  EXPECT_THAT(config_error("width: 640\nheight: 480\nfx: 1\nfy: 1\ncx: 1\n"), HasSubstr("'cy'"));
  EXPECT_THAT(config_error(base + "depth_scale: -0.001\n"), HasSubstr("'depth_scale'"));
  // A list as a key escaped as yaml-cpp's own exception (found by fuzz_scenario's twin reader).
  EXPECT_THAT(config_error(base + "? [a, b]\n: 1\n"), HasSubstr("a key that is not a name"));
  EXPECT_THAT(config_error("width: 640\nfx: 1\nfy: 1\ncx: 1\ncy: 1\n"), HasSubstr("'height'"));
  EXPECT_THAT(config_error("width: -640\nheight: 480\nfx: 1\nfy: 1\ncx: 1\ncy: 1\n"),
              HasSubstr("'width'"));
  EXPECT_THAT(config_error("width: 640\nheight: 480\nfx: fast\nfy: 1\ncx: 1\ncy: 1\n"),
              AllOf(HasSubstr("'fx'"), HasSubstr("fast")));
  EXPECT_THAT(config_error("width: 640.5\nheight: 480\nfx: 1\nfy: 1\ncx: 1\ncy: 1\n"),
              HasSubstr("'width'"));
  EXPECT_THAT(config_error(base + "fz: 3\n"), HasSubstr("unknown key 'fz'"));
  EXPECT_THAT(config_error(base + "X_WC:\n  translation: [1, 2]\n  quaternion: [1, 0, 0, 0]\n"),
              HasSubstr("X_WC.translation"));
  EXPECT_THAT(config_error(base + "X_WC:\n  translation: [1, 2, 3]\n  quaternion: [2, 0, 0, 0]\n"),
              HasSubstr("X_WC.quaternion"));
  EXPECT_THAT(config_error(base + "X_WC:\n  translation: [1, 2, 3]\n"),
              HasSubstr("X_WC.quaternion"));
  EXPECT_THAT(config_error(base + "X_WC:\n  translation: [1, 2, 3]\n  quaternion: [1, 0, 0, 0]\n"
                                  "  rotation: 1\n"),
              HasSubstr("unknown key 'X_WC.rotation'"));
}

TEST_F(CameraInfoTest, UnreadableFilesAreIoErrors) {
  EXPECT_THAT(ErrorOf<IoError>(dir_ / "missing.yaml"), HasSubstr("missing.yaml"));
  EXPECT_THAT(ErrorOf<IoError>(dir_ / "missing.xml"), HasSubstr("missing.xml"));
  EXPECT_THAT(ErrorOf<IoError>(Write("syntax.yaml", "fx: 1\nfy: [1, 2\ncx: 3\n")),
              AllOf(HasSubstr("syntax.yaml:"), HasSubstr("YAML syntax error")));
  EXPECT_THAT(ErrorOf<IoError>(Write("list.yaml", "- 1\n- 2\n")), HasSubstr("list.yaml"));
  EXPECT_THAT(ErrorOf<IoError>(Write("camera.json", "{}")), HasSubstr("camera.json"));
}

TEST_F(CameraInfoTest, WritingAnInvalidCameraThrowsAndWritesNothing) {
  CameraInfo info;
  info.intrinsics = CameraIntrinsics{640, 480, 0.0, 525, 320, 240};
  EXPECT_THROW(WriteCameraInfoYaml(dir_ / "bad.yaml", info), ConfigError);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(CameraInfoTest, WritingANonFinitePoseThrowsAndWritesNothing) {
  // `sim render --eye nan nan nan` used to write a camera file that reading then rejected.
  CameraInfo info;
  info.intrinsics = CameraIntrinsics{640, 480, 525, 525, 320, 240};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().x() = std::numeric_limits<double>::quiet_NaN();
  info.X_WC = X;
  EXPECT_THROW(WriteCameraInfoYaml(dir_ / "nan.yaml", info), ConfigError);
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
}  // namespace pushgrasp
