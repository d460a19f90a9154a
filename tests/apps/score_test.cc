// End-to-end test of `pushgrasp score`: a folder of synthetic scenes written in the test (organized
// PCD + ground-truth labels) scores every object found, in the table and the CSV; scenes without
// ground truth or with labels of another size are bad input (exit 3), a bad --iou a bad command
// line (exit 2).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "testing/cli.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;

testing::CliRun Score(const std::string& args) {
  return testing::RunCli("(" + std::string(PUSHGRASP_CLI) + " score " + args + " 2>&1)");
}

using Box = testing::SyntheticObject;

// A fresh folder with `count` synthetic scenes of the given objects (320x240), shifted a little
// from scene to scene.
fs::path WriteScenes(const std::string& name, int count, std::vector<Box> objects) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("pushgrasp_score_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int k = 0; k < count; ++k) {
    testing::SyntheticSceneParams p;
    p.width = 320;
    p.height = 240;
    p.flying_fraction = 0.0;
    p.seed = 7 + k;
    p.objects = objects;
    for (Box& o : p.objects) o.center_P.x() += 0.02f * static_cast<float>(k);
    const testing::SyntheticScene s = testing::MakeSyntheticScene(p);
    const std::string stem = "scene" + std::to_string(k);
    WritePcd(dir / (stem + ".pcd"), s.cloud_C);
    WritePng16(dir / (stem + ".gt.png"), p.width, p.height, s.labels);
  }
  return dir;
}

// Three boxes well apart.
fs::path WriteScenes(const std::string& name, int count) {
  return WriteScenes(name, count,
                     {Box{Box::Kind::kBox, {-0.12f, 0.0f}, 0.3f, {0.07f, 0.05f, 0.04f}},
                      Box{Box::Kind::kBox, {0.0f, 0.08f}, -0.5f, {0.06f, 0.06f, 0.05f}},
                      Box{Box::Kind::kBox, {0.12f, -0.05f}, 1.0f, {0.08f, 0.05f, 0.03f}}});
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ScoreCliTest, FindsEveryObjectOfSeparatedBoxes) {
  const fs::path dir = WriteScenes("ok", 2);
  const fs::path out = fs::path(::testing::TempDir()) / "pushgrasp_score_test_out";
  const auto r = Score(dir.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  // Per-backend totals: 2 scenes, 6 objects, all found by 6 segments.
  EXPECT_NE(
      r.out.find("organized              2       6        6  1.000     1.000      0         0"),
      std::string::npos)
      << r.out;
  const std::string csv = ReadAll(out / "segmentation.csv");
  EXPECT_EQ(csv.rfind("scene,backend,objects,segments,found,recall,precision,merges,", 0), 0u)
      << csv;
  EXPECT_NE(csv.find("\nscene0,organized,3,3,3,1.0000,1.0000,0,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nscene1,organized,3,3,3,1.0000,1.0000,0,0,"), std::string::npos) << csv;
}

TEST(ScoreCliTest, TouchingBoxesAreAMerge) {
  // Two boxes side by side, faces touching, and a third apart: Euclidean clustering (the organized
  // backend without its concave split) joins the two (one segment over both), so 1 of 3 objects is
  // found by 2 segments, and one is a merge.
  const fs::path dir =
      WriteScenes("merge", 1,
                  {Box{Box::Kind::kBox, {-0.03f, 0.0f}, 0.0f, {0.06f, 0.05f, 0.04f}},
                   Box{Box::Kind::kBox, {0.03f, 0.0f}, 0.0f, {0.06f, 0.05f, 0.04f}},
                   Box{Box::Kind::kBox, {0.0f, 0.15f}, 0.0f, {0.06f, 0.05f, 0.04f}}});
  const auto r = Score(dir.string() + " --backend organized-nosplit");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(
      r.out.find("scene0                   organized-nosplit       3        2     1  0.333     "
                 "0.500      1         0"),
      std::string::npos)
      << r.out;
}

TEST(ScoreCliTest, BadInputIsExit3AndBadOptionsExit2) {
  const fs::path missing_gt = WriteScenes("missing_gt", 1);
  fs::remove(missing_gt / "scene0.gt.png");
  const fs::path no_depth = WriteScenes("no_depth", 1);
  fs::remove(no_depth / "scene0.pcd");
  const fs::path mismatch = WriteScenes("mismatch", 1);
  const std::vector<std::uint16_t> small(4, 0);
  WritePng16(mismatch / "scene0.gt.png", 2, 2, small);
  const fs::path empty = fs::path(::testing::TempDir()) / "pushgrasp_score_test_empty";
  fs::create_directories(empty);
  const struct {
    std::string args, says;
    int code;
  } cases[] = {
      {missing_gt.string(), "scene0.gt.png: no such file", 3},
      {no_depth.string(), "no depth for it", 3},
      {mismatch.string(), "2x2 labels, but the depth is 320x240", 3},
      {empty.string(), "no scenes", 3},
      {(empty / "nothing").string(), "not a folder", 3},
      {missing_gt.string() + " --iou 0.3", "iou_threshold", 2},
      {missing_gt.string() + " --backend nosuch", "--backend", 2},
  };
  for (const auto& c : cases) {
    const auto r = Score(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << ": " << r.out;
  }
}

}  // namespace
}  // namespace pushgrasp
