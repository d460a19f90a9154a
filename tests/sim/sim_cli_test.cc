// End-to-end tests of `pushgrasp sim render` (apps/sim.cc), run as a process.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "pushgrasp/sim/simulation.h"
#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out;
};

CliRun Cli(const std::string& args) {
  const std::string cmd = std::string(PUSHGRASP_CLI) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pushgrasp_sim_cli_" + name);
  fs::remove_all(d);
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SimCliTest, RenderWritesEveryOutputThatDetectReads) {
  const fs::path out = TempDir("scatter");
  const CliRun r = Cli("sim render --scenario scatter --camera S_M --seed 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"depth.png", "intrinsics.yaml", "labels.png", "cloud.pcd", "preview.png",
                        "truth.yaml", "scenario.yaml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const CameraInfo info = ReadCameraInfo(out / "intrinsics.yaml");
  EXPECT_EQ(info.intrinsics.width, 320);
  EXPECT_EQ(info.intrinsics.height, 240);
  ASSERT_TRUE(info.X_WC.has_value());
  EXPECT_TRUE(info.X_WC->isApprox(HeadCameraPose(), 1e-9));
  const DepthImage depth = ReadDepthImage(out / "depth.png");
  int w = 0, h = 0;
  const std::vector<std::uint16_t> labels = ReadPng16(out / "labels.png", &w, &h);
  ASSERT_EQ(w, 320);
  ASSERT_EQ(h, 240);
  int stone_px = 0, stone_valid = 0, labelled_stones = 0;
  std::vector<int> seen(8, 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < kLabelStoneBase) continue;
    ++stone_px;
    stone_valid += IsValidDepth(depth.depth_m[i]);
    ASSERT_LT(labels[i] - kLabelStoneBase, 8);
    seen[labels[i] - kLabelStoneBase] = 1;
  }
  for (int s : seen) labelled_stones += s;
  EXPECT_EQ(labelled_stones, 8);
  EXPECT_GT(stone_valid, 0.8 * stone_px);
  const PointCloud cloud = ReadPcd(out / "cloud.pcd");
  EXPECT_EQ(cloud.width, 320);
  EXPECT_EQ(cloud.height, 240);
  EXPECT_NE(Slurp(out / "truth.yaml").find("in_workspace: true"), std::string::npos);
  ScenarioParams expected = ScenarioPreset("scatter");
  expected.seed = 2;
  EXPECT_EQ(LoadScenarioFile(out / "scenario.yaml"), expected);
  const CliRun d = Cli("detect " + out.string());
  EXPECT_EQ(d.exit_code, 0) << d.out;
}

TEST(SimCliTest, SameSeedSameBytesOtherSeedOtherBytes) {
  const fs::path a = TempDir("a"), b = TempDir("b"), c = TempDir("c");
  ASSERT_EQ(
      Cli("sim render --scenario pile --camera S_L --seed 4 --quiet --out " + a.string()).exit_code,
      0);
  ASSERT_EQ(
      Cli("sim render --scenario pile --camera S_L --seed 4 --quiet --out " + b.string()).exit_code,
      0);
  ASSERT_EQ(
      Cli("sim render --scenario pile --camera S_L --seed 5 --quiet --out " + c.string()).exit_code,
      0);
  for (const char* f : {"depth.png", "labels.png", "truth.yaml"}) {
    EXPECT_EQ(Slurp(a / f), Slurp(b / f)) << f;
    EXPECT_NE(Slurp(a / f), Slurp(c / f)) << f;
  }
}

TEST(SimCliTest, VpgReportsDroppedObjects) {
  const fs::path out = TempDir("vpg");
  const std::string file =
      (fs::path(PUSHGRASP_REAL_DATA_DIR) / "vpg" / "test-cases" / "test-10-obj-00.txt").string();
  const CliRun r = Cli("sim render --scenario vpg:" + file + " --camera S_L --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("dropped VPG object: line 8: 6.obj"), std::string::npos) << r.out;
  EXPECT_NE(Slurp(out / "truth.yaml").find("line 8: 6.obj"), std::string::npos);
}

TEST(SimCliTest, BadInputGivesClearErrorsAndLeavesNothingBehind) {
  const fs::path out = TempDir("bad");
  const fs::path bad = fs::temp_directory_path() / "pushgrasp_sim_cli_bad.yaml";
  std::ofstream(bad) << "stones: {count: 3, colour: red}\n";
  CliRun r = Cli("sim render --scenario " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("stones.colour: unknown key"), std::string::npos) << r.out;
  r = Cli("sim render --scenario heap --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("unknown scenario 'heap'"), std::string::npos) << r.out;
  r = Cli("sim render --camera S_X --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  r = Cli("sim render --scenario vpg:/nonexistent/case.txt --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);  // the scenario's files configure the run
  EXPECT_NE(r.out.find("cannot open the VPG test case"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find(".pushgrasp_sim_cli_bad.partial"),
              std::string::npos);
  // A non-finite --eye used to write a camera file that detect then rejected.
  r = Cli("sim render --scenario single --eye nan,nan,nan --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("must be finite"), std::string::npos) << r.out;
  EXPECT_EQ(Cli("sim render --seed -1 --out " + out.string()).exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
  // An unusable --out: a file, under /proc.
  const fs::path file = fs::temp_directory_path() / "pushgrasp_sim_cli_file";
  std::ofstream(file) << "x";
  EXPECT_EQ(Cli("sim render --scenario single --out " + file.string()).exit_code, 2);
  EXPECT_EQ(Cli("sim render --scenario single --out /proc/pushgrasp_render").exit_code, 2);
  r = Cli("sim render --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
}

}  // namespace
}  // namespace pushgrasp::sim
