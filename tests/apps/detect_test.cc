// End-to-end tests of `pushgrasp detect` on the real captures of data/real: the binary is
// run as a user would run it, and its JSON report and exit code are checked.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "testing/cli.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kData = PUSHGRASP_REAL_DATA_DIR;

using pushgrasp::testing::CliRun;

CliRun Detect(const std::string& args) {
  return pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) + " detect " + args);
}

json DetectJson(const std::string& args) {
  const CliRun r = Detect(args + " --json");
  EXPECT_EQ(r.code, 0) << args;
  return json::parse(r.out);
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pushgrasp_detect_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<json> Segments(const json& j, int min_points) {
  std::vector<json> out;
  for (const json& s : j["segments"]) {
    if (s["num_points"].get<int>() >= min_points) out.push_back(s);
  }
  return out;
}

double Size(const json& s, int k) { return s["box"]["size"][k].get<double>(); }

TEST(DetectTest, FindsTheMugOnTheTable) {
  const json j = DetectJson(kData + "/pcl/table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["frame"], "camera");
  const auto big = Segments(j, 3000);
  ASSERT_EQ(big.size(), 1u) << j["segments"].dump();
  const json& mug = big[0];
  // A mug: about 8 cm across (10 cm with the handle) and about 9.5 cm tall, graspable.
  EXPECT_NEAR(Size(mug, 0), 0.10, 0.02);
  EXPECT_NEAR(Size(mug, 1), 0.08, 0.015);
  EXPECT_NEAR(Size(mug, 2), 0.095, 0.015);
  EXPECT_EQ(mug["verdict"], "graspable");
  bool grasp_on_mug = false;
  for (const json& h : j["hypotheses"]) grasp_on_mug |= h["segment"] == mug["id"];
  EXPECT_TRUE(grasp_on_mug);
  // The table is the support plane: the mug's centroid lies above it.
  const auto n = j["plane"]["normal"].get<std::vector<double>>();
  const auto c = mug["centroid"].get<std::vector<double>>();
  const double height = n[0] * c[0] + n[1] * c[1] + n[2] * c[2] + j["plane"]["d"].get<double>();
  EXPECT_GT(height, 0.02);
}

TEST(DetectTest, FindsTheCartonAndTheBottles) {
  const json j = DetectJson(kData + "/pcl/milk_cartoon_all_small_clorox.pcd");
  // Four objects standing on the carpet, 20-25 cm tall: too tall for the hand, but segmented.
  int tall = 0;
  for (const json& s : Segments(j, 5000)) {
    EXPECT_GT(Size(s, 2), 0.17) << s.dump();
    EXPECT_EQ(s["verdict"], "too_tall");
    ++tall;
  }
  EXPECT_GE(tall, 3);
  EXPECT_LE(tall, 4);
}

TEST(DetectTest, FindsTheBoxFromThePcdAndFromTheDepthImageAlike) {
  const std::string stem = "frame_20121214T142255.814212";
  const json from_pcd = DetectJson(kData + "/pcl/grabber_sequences/pcd/" + stem + ".pcd");
  const json from_tiff =
      DetectJson(kData + "/pcl/grabber_sequences/tiff/" + stem + "_depth.tiff --intrinsics " +
                 kData + "/pcl/grabber_sequences/intrinsics/" + stem + ".xml");
  // The cardboard box: about 22 x 15 x 9 cm, lying on the carpet; too wide for the hand.
  auto find_box = [](const json& j) -> json {
    for (const json& s : Segments(j, 5000)) {
      if (std::abs(Size(s, 0) - 0.22) < 0.03 && std::abs(Size(s, 1) - 0.155) < 0.03 &&
          std::abs(Size(s, 2) - 0.09) < 0.02) {
        return s;
      }
    }
    return {};
  };
  const json a = find_box(from_pcd);
  const json b = find_box(from_tiff);
  ASSERT_FALSE(a.is_null()) << from_pcd["segments"].dump();
  ASSERT_FALSE(b.is_null()) << from_tiff["segments"].dump();
  EXPECT_EQ(a["verdict"], "too_wide");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(Size(a, k), Size(b, k), 0.002);
  EXPECT_EQ(a["num_points"], b["num_points"]);
}

TEST(DetectTest, StreamOfFramesAddsTheFilteredSet) {
  const std::string dir = kData + "/pcl/grabber_sequences/pcd/";
  const json j = DetectJson(dir + "frame_20121214T142255.814212.pcd " + dir +
                            "frame_20121214T142256.068683.pcd " + dir +
                            "frame_20121214T142256.332395.pcd --config /dev/null");
  EXPECT_EQ(j["num_frames"], 3);
  ASSERT_TRUE(j.contains("filtered_hypotheses"));
  // Three frames cannot reach l_min = 5: the paper's filter keeps nothing yet.
  EXPECT_TRUE(j["filtered_hypotheses"].empty());
}

TEST(DetectTest, EveryRealCloudLoadsAndUnorganizedOnesUseThePclBackend) {
  for (const char* f : {"/gpd/krylon.pcd", "/pcl/milk.pcd", "/pcl/sac_plane_test.pcd"}) {
    const json j = DetectJson(kData + f);
    EXPECT_EQ(j["backend"], "pcl") << f;
    EXPECT_EQ(j["height"], 1) << f;
  }
}

TEST(DetectTest, EveryRealFileGivesAResultOrAClearErrorNeverACrash) {
  int clouds = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kData)) {
    if (!entry.is_regular_file()) continue;
    const fs::path& p = entry.path();
    const std::string ext = p.extension().string();
    if (ext == ".txt") continue;  // VPG scene descriptions, not sensor data
    std::string args = p.string();
    if (ext == ".tiff") {  // the grabber frames with their camera file
      std::string xml = p.filename().string();
      xml = xml.substr(0, xml.find("_depth")) + ".xml";
      args += " --intrinsics " + (p.parent_path().parent_path() / "intrinsics" / xml).string();
    }
    const CliRun r = Detect(args + " --json");
    const bool cloud = ext == ".pcd" || ext == ".ply" || ext == ".tiff";
    EXPECT_EQ(r.code, cloud ? 0 : 3) << p;
    if (cloud && r.code == 0) {
      EXPECT_TRUE(json::accept(r.out)) << p;
      ++clouds;
    }
  }
  EXPECT_EQ(clouds, 15);  // 8 PCD, 4 PLY, 3 TIFF
}

TEST(DetectTest, BothBackendsAgreeOnTheMug) {
  const std::string mug = kData + "/pcl/table_scene_mug_stereo_textured.pcd";
  const auto a = Segments(DetectJson(mug + " --backend organized"), 3000);
  const auto b = Segments(DetectJson(mug + " --backend pcl"), 3000);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(Size(a[0], k), Size(b[0], k), 0.01);
}

TEST(DetectTest, OutWritesReportLabelsAndOverview) {
  const fs::path out = TempDir("out");
  const CliRun r = Detect(kData + "/pcl/table_scene_mug_stereo_textured.pcd --out " + out.string());
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("graspable"), std::string::npos);  // the human summary
  for (const char* f : {"detection.json", "segments.png", "overview.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  }
  std::ifstream in(out / "detection.json");
  const json j = json::parse(in);
  EXPECT_TRUE(j.contains("timing_ms"));
  EXPECT_TRUE(j["timing_ms"].contains("outlier_removal"));
}

TEST(DetectTest, BadInputGivesDocumentedExitCodes) {
  const fs::path dir = TempDir("bad");
  EXPECT_EQ(Detect((dir / "missing.pcd").string()).code, 3);
  { std::ofstream(dir / "garbage.pcd") << "this is not a point cloud\n"; }
  EXPECT_EQ(Detect((dir / "garbage.pcd").string()).code, 3);
  // A truncated copy of a real cloud.
  {
    std::ifstream in(kData + "/pcl/table_scene_mug_stereo_textured.pcd", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "truncated.pcd", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_EQ(Detect((dir / "truncated.pcd").string()).code, 3);
  // Intrinsics that do not match the image.
  {
    std::ofstream(dir / "small.yaml") << "width: 320\nheight: 240\nfx: 300\nfy: 300\ncx: 160\ncy: "
                                         "120\n";
  }
  EXPECT_EQ(Detect(kData +
                   "/pcl/grabber_sequences/tiff/frame_20121214T142255.814212_depth.tiff "
                   "--intrinsics " +
                   (dir / "small.yaml").string())
                .code,
            3);
  // A depth image without intrinsics: a bad command line.
  EXPECT_EQ(
      Detect(kData + "/pcl/grabber_sequences/tiff/frame_20121214T142255.814212_depth.tiff").code,
      2);
  // A config with a negative epsilon, an unknown key.
  {
    std::ofstream(dir / "neg.yaml") << "filter:\n  eps_T_m: -0.01\n";
    std::ofstream(dir / "typo.yaml") << "grasp:\n  trim_fractoin: 0.1\n";
  }
  const std::string mug = kData + "/pcl/table_scene_mug_stereo_textured.pcd";
  EXPECT_EQ(Detect(mug + " --config " + (dir / "neg.yaml").string()).code, 2);
  EXPECT_EQ(Detect(mug + " --config " + (dir / "typo.yaml").string()).code, 2);
  EXPECT_EQ(Detect(mug + " --backend magic").code, 2);
  EXPECT_EQ(Detect(mug + " --plane 0,0,0,1").code, 2);
  EXPECT_EQ(Detect(mug + " --plane 1,2").code, 2);
  EXPECT_EQ(Detect("").code, 2);
}

TEST(DetectTest, AllNanFrameExitsWithFour) {
  const fs::path dir = TempDir("nan");
  std::ofstream f(dir / "nan.pcd");
  f << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 2\n"
       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 8\nDATA ascii\n";
  for (int i = 0; i < 8; ++i) f << "nan nan nan\n";
  f.close();
  EXPECT_EQ(Detect((dir / "nan.pcd").string()).code, 4);
}

// A 16-bit grey PNG of the given depths in millimetres, written with pushgrasp's own writer.
void WriteDepth(const fs::path& path, int width, int height, const std::vector<int>& valid,
                int mm) {
  std::vector<std::uint16_t> v(static_cast<std::size_t>(width) * height, 0);
  for (int i : valid) v[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(mm);
  pushgrasp::WritePng16(path, width, height, v);
}

TEST(DetectTest, OutOnAFrameWithoutAPlaneWritesEveryFileAndItsStatus) {
  // Three valid pixels: no support plane. `--out` exited 3 ("cannot write 0 values") with a
  // partial folder.
  const fs::path dir = TempDir("noplane");
  WriteDepth(dir / "three.png", 320, 240, {100, 5000, 9000}, 1000);
  std::ofstream(dir / "cam.yaml")
      << "width: 320\nheight: 240\nfx: 300\nfy: 300\ncx: 160\ncy: 120\n";
  const std::string args =
      (dir / "three.png").string() + " --intrinsics " + (dir / "cam.yaml").string();
  const CliRun r = Detect(args + " --json --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(json::parse(r.out)["status"], "no_plane");
  for (const char* f : {"detection.json", "segments.png", "overview.png"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  int w = 0, h = 0;
  const auto labels = pushgrasp::ReadPng16(dir / "out" / "segments.png", &w, &h);
  EXPECT_EQ(w, 320);
  EXPECT_EQ(labels, std::vector<std::uint16_t>(320 * 240, 0));
}

TEST(DetectTest, ATallNarrowFrameGetsABoundedOverview) {
  // An 8x40000 depth PNG used to ask for a 6 GB overview.png.
  const fs::path dir = TempDir("tall");
  std::vector<int> all(8 * 40000);
  for (int i = 0; i < 8 * 40000; ++i) all[i] = i;
  WriteDepth(dir / "tall.png", 8, 40000, all, 1000);
  std::ofstream(dir / "cam.yaml")
      << "width: 8\nheight: 40000\nfx: 300\nfy: 300\ncx: 4\ncy: 20000\n";
  const CliRun r = Detect((dir / "tall.png").string() + " --intrinsics " +
                          (dir / "cam.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 0);
  const pushgrasp::RgbImage img = pushgrasp::ReadPngRgb(dir / "out" / "overview.png");
  EXPECT_LE(img.height, 2048 + 22);
}

TEST(DetectTest, HugeFiniteCoordinatesDoNotAbort) {
  // An unorganized PCD with |x| near 3e38 aborted in FLANN's k-d tree (SIGABRT, exit 134).
  const fs::path dir = TempDir("huge");
  pushgrasp::PointCloud cloud;
  std::uint32_t state = 7;
  auto uniform = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0f; };
  for (int i = 0; i < 800; ++i) {
    cloud.points.emplace_back((2 * uniform() - 1) * 3e38f, (2 * uniform() - 1) * 3e38f,
                              (2 * uniform() - 1) * 3e38f);
  }
  cloud.width = 800;
  cloud.height = 1;
  pushgrasp::WritePcd(dir / "huge.pcd", cloud);
  EXPECT_EQ(Detect((dir / "huge.pcd").string()).code, 4);  // no valid point left
}

TEST(DetectTest, SilentlyWrongInputsAreRefused) {
  const fs::path dir = TempDir("wrong");
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 20\nHEIGHT 1\n"
      "POINTS 20\nDATA ascii\n";
  {
    std::ofstream f(dir / "abc.pcd");
    f << header;
    for (int i = 0; i < 20; ++i) f << "abc def ghi\n";
  }
  EXPECT_EQ(Detect((dir / "abc.pcd").string()).code, 3);
  // All-zero and negative-z organized points are no depth.
  pushgrasp::PointCloud cloud;
  cloud.width = 32;
  cloud.height = 24;
  cloud.points.assign(32 * 24, Eigen::Vector3f::Zero());
  pushgrasp::WritePcd(dir / "zero.pcd", cloud);
  EXPECT_EQ(Detect((dir / "zero.pcd").string()).code, 4);
  for (auto& p : cloud.points) p = {0.1f, 0.1f, -1.0f};
  pushgrasp::WritePcd(dir / "behind.pcd", cloud);
  EXPECT_EQ(Detect((dir / "behind.pcd").string()).code, 4);
  // Intrinsics for another image size than the organized cloud's.
  std::ofstream(dir / "cam.yaml")
      << "width: 320\nheight: 240\nfx: 300\nfy: 300\ncx: 160\ncy: 120\n";
  EXPECT_EQ(Detect(kData + "/pcl/table_scene_mug_stereo_textured.pcd --intrinsics " +
                   (dir / "cam.yaml").string())
                .code,
            3);
}

TEST(DetectTest, ExitCodesFollowTheReadmeTable) {
  const fs::path dir = TempDir("codes");
  const std::string mug = kData + "/pcl/table_scene_mug_stereo_textured.pcd";
  // 2: an unusable --out (a file, under /proc), a config that cannot be read or parsed.
  std::ofstream(dir / "file") << "x";
  EXPECT_EQ(Detect(mug + " --out " + (dir / "file").string()).code, 2);
  EXPECT_EQ(Detect(mug + " --out " + (dir / "file" / "sub").string()).code, 2);
  EXPECT_EQ(Detect(mug + " --out /proc/pushgrasp_out").code, 2);
  std::ofstream(dir / "syntax.yaml") << "grasp: {trim_fraction: [\n";
  EXPECT_EQ(Detect(mug + " --config " + (dir / "syntax.yaml").string()).code, 2);
  EXPECT_EQ(Detect(mug + " --config " + (dir / "missing.yaml").string()).code, 2);
  EXPECT_EQ(Detect(mug + " --config /dev/zero").code, 2);
  // 3: an input that cannot be resolved (a symlink loop, a name too long), a bad camera file.
  fs::create_symlink(dir / "loop.pcd", dir / "loop.pcd");
  EXPECT_EQ(Detect((dir / "loop.pcd").string()).code, 3);
  EXPECT_EQ(Detect((dir / (std::string(300, 'x') + ".pcd")).string()).code, 3);
  std::ofstream(dir / "bad_cam.yaml") << "fx: -1\nfy: 300\ncx: 160\ncy: 120\n";
  EXPECT_EQ(Detect(mug + " --intrinsics " + (dir / "bad_cam.yaml").string()).code, 3);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
