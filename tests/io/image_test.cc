#include "pushgrasp/io/image.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tiffio.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/pcd.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kGrabber = fs::path(PUSHGRASP_REAL_DATA_DIR) / "pcl/grabber_sequences";
const char* const kFrames[] = {"frame_20121214T142255.814212", "frame_20121214T142256.068683",
                               "frame_20121214T142256.332395"};

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Writes a TIFF with libtiff: `bits` bits, `samples` channels, optionally tiled.
void WriteTiff(const fs::path& path, int width, int height, int bits, int samples, int format,
               bool tiled, const std::function<double(int, int)>& value) {
  TIFF* tif = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(tif, nullptr);
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, width);
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, height);
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits);
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, samples);
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, format);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, samples == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  const int bytes = bits / 8;
  auto put = [&](std::vector<unsigned char>* buf, std::size_t i, double v) {
    if (bits == 8) (*buf)[i] = static_cast<unsigned char>(v);
    if (bits == 16) {
      const auto s = static_cast<std::uint16_t>(v);
      std::memcpy(buf->data() + 2 * i, &s, 2);
    }
    if (bits == 32) {
      const auto f = static_cast<float>(v);
      std::memcpy(buf->data() + 4 * i, &f, 4);
    }
  };
  if (tiled) {
    const int tile = 16;
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, tile);
    TIFFSetField(tif, TIFFTAG_TILELENGTH, tile);
    std::vector<unsigned char> buf(std::size_t(tile) * tile * samples * bytes);
    for (int y0 = 0; y0 < height; y0 += tile) {
      for (int x0 = 0; x0 < width; x0 += tile) {
        for (int y = 0; y < tile; ++y) {
          for (int x = 0; x < tile; ++x) {
            for (int s = 0; s < samples; ++s) {
              put(&buf, (std::size_t(y) * tile + x) * samples + s, value(x0 + x, y0 + y));
            }
          }
        }
        TIFFWriteTile(tif, buf.data(), x0, y0, 0, 0);
      }
    }
  } else {
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 4);
    std::vector<unsigned char> row(std::size_t(width) * samples * bytes);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        for (int s = 0; s < samples; ++s) put(&row, std::size_t(x) * samples + s, value(x, y));
      }
      TIFFWriteScanline(tif, row.data(), y, 0);
    }
  }
  TIFFClose(tif);
}

class ImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pushgrasp_image_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `read` must throw IoError naming `path` and containing `detail`, and print nothing.
  static void ExpectIoError(const fs::path& path, const std::function<void()>& read,
                            const std::string& detail = "") {
    ::testing::internal::CaptureStderr();
    std::string message;
    try {
      read();
    } catch (const IoError& e) {
      message = e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    EXPECT_THAT(message, HasSubstr(path.string())) << "no IoError naming the file";
    EXPECT_THAT(message, HasSubstr(detail));
  }
  static void ExpectDepthIoError(const fs::path& path, const std::string& detail = "") {
    ExpectIoError(
        path, [&] { ReadDepthImage(path); }, detail);
  }

  fs::path dir_;
};

TEST_F(ImageTest, GrabberTiffDepthAgreesWithItsPcdThroughTheXmlIntrinsics) {
  for (const char* frame : kFrames) {
    SCOPED_TRACE(frame);
    const CameraInfo camera =
        ReadCameraInfo(kGrabber / "intrinsics" / (std::string(frame) + ".xml"));
    const DepthImage depth = ReadDepthImage(
        kGrabber / "tiff" / (std::string(frame) + "_depth.tiff"), camera.depth_scale);
    ASSERT_EQ(depth.width, 640);
    ASSERT_EQ(depth.height, 480);
    const PointCloud pcd = ReadPcd(kGrabber / "pcd" / (std::string(frame) + ".pcd"));
    ASSERT_EQ(pcd.size(), depth.depth_m.size());

    CameraIntrinsics intrinsics = camera.intrinsics;
    intrinsics.width = depth.width;
    intrinsics.height = depth.height;
    PointCloud cloud;
    DepthToCloud(depth, intrinsics, &cloud);
    ASSERT_EQ(cloud.size(), pcd.size());
    int valid = 0, mismatched = 0;
    double worst_z = 0.0, worst_xy = 0.0;
    for (std::size_t i = 0; i < pcd.size(); ++i) {
      const bool has_depth = IsValidDepth(depth.depth_m[i]);
      if (has_depth != pcd.points[i].allFinite()) {
        ++mismatched;
        continue;
      }
      if (!has_depth) continue;
      ++valid;
      worst_z = std::max(worst_z, double(std::abs(depth.depth_m[i] - pcd.points[i].z())));
      worst_z = std::max(worst_z, double(std::abs(cloud.points[i].z() - pcd.points[i].z())));
      worst_xy = std::max(worst_xy, double((cloud.points[i] - pcd.points[i]).head<2>().norm()));
    }
    EXPECT_EQ(mismatched, 0);
    EXPECT_NEAR(double(valid) / pcd.size(), 0.88, 0.01);
    EXPECT_LE(worst_z, 1e-6);
    EXPECT_LE(worst_xy, 1e-6);
  }
}

TEST_F(ImageTest, DepthPngRoundTripRoundsToMillimetresAndZeroesInvalid) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> in = {1.2344f, 1.2346f, 0.0f,  nan,     -1.0f,   inf,
                                 65.535f, 65.6f,   70.0f, 0.0004f, 0.0006f, 3.0f};
  const std::vector<float> expected = {1.234f, 1.235f, 0, 0, 0, 0, 65.535f, 0, 0, 0, 0.001f, 3.0f};
  DepthImage depth{4, 3, in};
  const fs::path path = dir_ / "depth.png";
  WriteDepthPng(path, depth);
  const DepthImage back = ReadDepthImage(path);
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  ASSERT_EQ(back.depth_m.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(back.depth_m[i], expected[i], 1e-6) << i;
  }
  int w = 0, h = 0;
  const std::vector<std::uint16_t> mm = ReadPng16(path, &w, &h);
  EXPECT_EQ(mm[0], 1234);
  EXPECT_EQ(mm[6], 65535);
  EXPECT_EQ(mm[7], 0);
  EXPECT_EQ(mm[10], 1);
}

TEST_F(ImageTest, DepthScaleIsApplied) {
  const fs::path path = dir_ / "units.png";
  const std::vector<std::uint16_t> units = {0, 1, 1000, 65535};
  WritePng16(path, 2, 2, units);
  const DepthImage depth = ReadDepthImage(path, 1e-4);
  EXPECT_FLOAT_EQ(depth.depth_m[0], 0.0f);
  EXPECT_FLOAT_EQ(depth.depth_m[1], 1e-4f);
  EXPECT_FLOAT_EQ(depth.depth_m[2], 0.1f);
  EXPECT_FLOAT_EQ(depth.depth_m[3], 6.5535f);
  EXPECT_THROW(ReadDepthImage(path, 0.0), std::invalid_argument);
  EXPECT_THROW(ReadDepthImage(path, std::nan("")), std::invalid_argument);
}

TEST_F(ImageTest, Png16RoundTrip) {
  std::vector<std::uint16_t> labels(7 * 5);
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<std::uint16_t>(i * 1871);
  labels.back() = 65535;
  const fs::path path = dir_ / "labels.png";
  WritePng16(path, 7, 5, labels);
  int w = 0, h = 0;
  EXPECT_EQ(ReadPng16(path, &w, &h), labels);
  EXPECT_EQ(w, 7);
  EXPECT_EQ(h, 5);
}

TEST_F(ImageTest, RgbRoundTrip) {
  RgbImage image{5, 3, {}};
  for (int i = 0; i < 5 * 3 * 3; ++i) image.rgb.push_back(static_cast<std::uint8_t>(i * 17));
  const fs::path path = dir_ / "rgb.png";
  WritePngRgb(path, image);
  const RgbImage back = ReadPngRgb(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, image.rgb);
}

TEST_F(ImageTest, WrongFormatsAreIoErrorsNamingTheProblem) {
  const fs::path rgb = dir_ / "rgb.png";
  WritePngRgb(rgb, RgbImage{2, 2, std::vector<std::uint8_t>(12, 100)});
  ExpectDepthIoError(rgb, "8-bit RGB");
  ExpectIoError(
      rgb, [&] { ReadPng16(rgb, nullptr, nullptr); }, "expected 16-bit");
  const fs::path grey = dir_ / "grey16.png";
  WritePng16(grey, 2, 2, std::vector<std::uint16_t>(4, 7));
  ExpectIoError(
      grey, [&] { ReadPngRgb(grey); }, "16-bit grey");

  const fs::path rgb_tiff = dir_ / "rgb.tiff";
  WriteTiff(rgb_tiff, 8, 8, 8, 3, SAMPLEFORMAT_UINT, false, [](int x, int) { return x; });
  ExpectDepthIoError(rgb_tiff, "3-channel 8-bit");
  const fs::path float_tiff = dir_ / "float.tiff";
  WriteTiff(float_tiff, 8, 8, 32, 1, SAMPLEFORMAT_IEEEFP, false, [](int, int) { return 1.5; });
  ExpectDepthIoError(float_tiff, "32-bit");
}

TEST_F(ImageTest, TiledAndSniffedTiffsAreRead) {
  const fs::path tiled = dir_ / "tiled.tif";
  auto value = [](int x, int y) { return 1000 + 40 * y + x; };
  WriteTiff(tiled, 40, 20, 16, 1, SAMPLEFORMAT_UINT, true, value);
  const DepthImage depth = ReadDepthImage(tiled);
  ASSERT_EQ(depth.width, 40);
  ASSERT_EQ(depth.height, 20);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) ASSERT_FLOAT_EQ(depth.depth_m[y * 40 + x], value(x, y) * 1e-3f);
  }
  const fs::path unnamed = dir_ / "depth.raw";
  fs::copy_file(kGrabber / "tiff" / (std::string(kFrames[0]) + "_depth.tiff"), unnamed);
  EXPECT_EQ(ReadDepthImage(unnamed).width, 640);
}

TEST_F(ImageTest, CorruptTruncatedAndMissingFilesAreIoErrors) {
  const std::string tiff = ReadBytes(kGrabber / "tiff" / (std::string(kFrames[0]) + "_depth.tiff"));
  for (std::size_t length :
       {std::size_t{0}, std::size_t{6}, std::size_t{100000}, tiff.size() - 300}) {
    SCOPED_TRACE(length);
    const fs::path cut = dir_ / ("cut_" + std::to_string(length) + ".tiff");
    WriteBytes(cut, tiff.substr(0, length));
    ExpectDepthIoError(cut);
  }
  const fs::path png = dir_ / "depth.png";
  WriteDepthPng(png, DepthImage{64, 64, std::vector<float>(64 * 64, 1.5f)});
  const std::string png_bytes = ReadBytes(png);
  for (std::size_t length :
       {std::size_t{0}, std::size_t{8}, std::size_t{40}, png_bytes.size() - 12}) {
    SCOPED_TRACE(length);
    const fs::path cut = dir_ / ("cut_" + std::to_string(length) + ".png");
    WriteBytes(cut, png_bytes.substr(0, length));
    ExpectDepthIoError(cut);
  }
  std::string flipped = png_bytes;
  flipped[png_bytes.size() / 2] ^= 0x5A;
  WriteBytes(dir_ / "flipped.png", flipped);
  ExpectDepthIoError(dir_ / "flipped.png", "corrupt PNG");
  WriteBytes(dir_ / "text.png", "this is not an image at all");
  ExpectDepthIoError(dir_ / "text.png", "not a PNG");
  ExpectDepthIoError(dir_ / "missing.png", "no such file");
  ExpectDepthIoError(dir_ / "missing.tiff", "no such file");
  ExpectIoError(
      dir_ / "missing.png", [&] { ReadPngRgb(dir_ / "missing.png"); }, "no such file");
}

TEST_F(ImageTest, MutatedFilesLoadOrThrowIoErrorButNeverCrash) {
  const fs::path png = dir_ / "source.png";
  WriteDepthPng(png, DepthImage{32, 16, std::vector<float>(32 * 16, 0.75f)});
  const fs::path sources[] = {png, kGrabber / "tiff" / (std::string(kFrames[1]) + "_depth.tiff")};
  std::uint32_t state = 777;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int errors = 0;
  for (const fs::path& source : sources) {
    const std::string original = ReadBytes(source);
    const fs::path path = dir_ / ("mutated" + source.extension().string());
    for (int trial = 0; trial < 150; ++trial) {
      std::string bytes = original;
      // The TIFF directory sits at the end of the file, the PNG header at its start.
      const std::size_t base = source == png ? 0 : original.size() - 800;
      for (int k = 0; k < 1 + trial % 4; ++k) {
        bytes[base + next() % 800 % (original.size() - base)] = static_cast<char>(next() >> 24);
      }
      WriteBytes(path, bytes);
      ::testing::internal::CaptureStderr();
      try {
        const DepthImage depth = ReadDepthImage(path);
        EXPECT_EQ(depth.depth_m.size(), std::size_t(depth.width) * depth.height);
      } catch (const IoError& e) {
        EXPECT_THAT(e.what(), HasSubstr(path.string()));
        ++errors;
      }
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    }
  }
  EXPECT_GT(errors, 50);
}

TEST_F(ImageTest, BadWritesThrowAndLeaveNoFile) {
  EXPECT_THROW(WriteDepthPng(dir_ / "a.png", DepthImage{3, 3, std::vector<float>(8, 1.0f)}),
               IoError);
  EXPECT_THROW(WritePng16(dir_ / "b.png", 0, 0, {}), IoError);
  EXPECT_THROW(WritePngRgb(dir_ / "c.png", RgbImage{2, 2, std::vector<std::uint8_t>(11)}), IoError);
  EXPECT_THROW(WritePngRgb(dir_ / "missing_dir" / "d.png", RgbImage{1, 1, {1, 2, 3}}), IoError);
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
}  // namespace pushgrasp
