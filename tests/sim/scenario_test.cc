#include "pushgrasp/sim/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace pushgrasp::sim {
namespace {

const std::filesystem::path kScenarioDir =
    std::filesystem::path(PUSHGRASP_SOURCE_DIR) / "config" / "scenarios";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseScenario(yaml, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, ConfigFilesMatchThePresets) {
  for (const std::string& name : ScenarioPresetNames()) {
    const auto file = kScenarioDir / (name + ".yaml");
    if (!std::filesystem::exists(file)) continue;
    EXPECT_EQ(LoadScenarioFile(file), ScenarioPreset(name)) << file;
  }
  EXPECT_EQ(ScenarioPreset("pile").stones.count, 5);  // the paper's E1
  EXPECT_EQ(ResolveScenario("pile"), ScenarioPreset("pile"));
  EXPECT_EQ(ResolveScenario((kScenarioDir / "scatter.yaml").string()), ScenarioPreset("scatter"));
}

TEST(ScenarioTest, VpgScenarioFileResolvesItsPathRelativeToItself) {
  const ScenarioParams p = LoadScenarioFile(kScenarioDir / "vpg_test_10_obj_00.yaml");
  EXPECT_EQ(p.type, ScenarioType::kVpg);
  EXPECT_TRUE(std::filesystem::exists(p.vpg.file)) << p.vpg.file;
  const ScenarioParams q = ResolveScenario("vpg:some/case.txt");
  EXPECT_EQ(q.type, ScenarioType::kVpg);
  EXPECT_EQ(q.vpg.file, "some/case.txt");
}

TEST(ScenarioTest, YamlRoundTripsEveryValue) {
  for (const std::string& name : ScenarioPresetNames()) {
    const ScenarioParams p = ScenarioPreset(name);
    EXPECT_EQ(ParseScenario(ScenarioToYaml(p), name), p) << ScenarioToYaml(p);
  }
  ScenarioParams odd = ScenarioPreset("boulder_line");
  odd.seed = 18446744073709551615ull;
  odd.stones.min_size_m = 0.1 / 3;
  odd.boulder.offset_m = {0.1, -0.05};
  odd.vpg.mesh_dir = "/some/dir with spaces";
  EXPECT_EQ(ParseScenario(ScenarioToYaml(odd), "odd"), odd) << ScenarioToYaml(odd);
}

TEST(ScenarioTest, TextThatWouldNotReadBackIsRefused) {
  // A name with bytes that are not UTF-8 was accepted and then written to scenario.yaml as
  // something else (found by fuzz_scenario, fuzz/regressions/scenario/).
  EXPECT_NE(ErrorOf("name: \"ab\\xA1\\x04\"").find("test.yaml: name: must be printable UTF-8"),
            std::string::npos)
      << ErrorOf("name: \"ab\\xA1\\x04\"");
  EXPECT_NE(ErrorOf(std::string("name: ab\xa1\x04\xff")).find("name: must be printable UTF-8"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: \"tab\\there\"").find("name: must be printable UTF-8"),
            std::string::npos);
  EXPECT_NE(ErrorOf("vpg: {file: \"a\\x01.txt\"}").find("vpg.file: must be printable UTF-8"),
            std::string::npos);
  // Bytes shaped like UTF-8 that are not: a lead byte past U+10FFFF, an overlong form, a
  // surrogate, and a C1 control and a line separator, which YAML writes back otherwise.
  for (const char* bad : {"name: \"a\xF6\x8C\x8B\x8C" "b\"", "name: \"\xC0\xAF\"",
                          "name: \"\xED\xA0\x80\"", "name: \"a\u0085b\"", "name: \"a\u2028b\""}) {
    EXPECT_NE(ErrorOf(bad).find("name: must be printable UTF-8"), std::string::npos) << bad;
  }
  // A list as a key escaped as yaml-cpp's own exception (found by fuzz_scenario).
  EXPECT_NE(ErrorOf("? [A, single]\n: 1\n").find("test.yaml: <root>: a key that is not a name"),
            std::string::npos)
      << ErrorOf("? [A, single]\n: 1\n");
  EXPECT_NE(ErrorOf("stones: {? {a: 1}: 2}").find("stones: a key that is not a name"),
            std::string::npos);
  // UTF-8 text stays, and reads back as itself.
  EXPECT_EQ(ErrorOf("name: Geröll östlich"), "");
  ScenarioParams p = ScenarioPreset("pile");
  p.name = "Geröll östlich";
  EXPECT_EQ(ParseScenario(ScenarioToYaml(p), "utf8"), p) << ScenarioToYaml(p);
}

TEST(ScenarioTest, BadFilesGiveClearErrors) {
  EXPECT_NE(
      ErrorOf("stones: {count: 3, colour: red}").find("test.yaml: stones.colour: unknown key"),
      std::string::npos)
      << ErrorOf("stones: {count: 3, colour: red}");
  EXPECT_NE(ErrorOf("stone_count: 3").find("stone_count: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("stones: {count: -2}").find("stones.count"), std::string::npos);
  EXPECT_NE(ErrorOf("stones: {count: many}").find("stones.count: has the wrong type"),
            std::string::npos);
  EXPECT_NE(ErrorOf("seed: -1").find("seed: must be >= 0"), std::string::npos);
  const std::string big = ErrorOf("stones: {min_size_m: 0.1, max_size_m: 0.2}");
  EXPECT_NE(big.find("larger than the pour box"), std::string::npos) << big;
  const std::string huge = ErrorOf("stones: {min_size_m: 0.1, max_size_m: 0.5}");
  EXPECT_NE(huge.find("stones.max_size_m"), std::string::npos) << huge;
  EXPECT_EQ(ErrorOf("type: scatter\nstones: {min_size_m: 0.1, max_size_m: 0.2}"), "");
  EXPECT_NE(ErrorOf("type: boulder\nstones: {count: 1, min_size_m: 0.1, max_size_m: 0.21}")
                .find("boulder.size_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: heap").find("unknown scenario type 'heap'"), std::string::npos);
  EXPECT_NE(ErrorOf("type: boulder\nboulder: {side: left}").find("unknown side 'left'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: single\nstones: {count: 2}").find("must be 1"), std::string::npos);
  EXPECT_NE(ErrorOf("pile: {offset_m: [1]}").find("pile.offset_m"), std::string::npos);
  EXPECT_NE(ErrorOf("type: vpg").find("vpg.file: is required"), std::string::npos);
  EXPECT_NE(ErrorOf("stones: [1, 2]").find("stones: must be a mapping"), std::string::npos);
  EXPECT_NE(ErrorOf("stones: {count: 3").find("YAML syntax error at line"), std::string::npos);
  EXPECT_THROW(LoadScenarioFile("/nonexistent/scenario.yaml"), ScenarioError);
  EXPECT_THROW(ResolveScenario("nonsense"), ScenarioError);
  EXPECT_EQ(ErrorOf(""), "");
}

TEST(ScenarioTest, TooManyScatteredStonesCannotBePlaced) {
  ScenarioParams p = ScenarioPreset("scatter");
  p.stones.count = 50;
  p.stones.min_size_m = 0.07;
  p.scatter.min_gap_m = 0.05;
  try {
    BuildScenarioWorld(p);
    ADD_FAILURE() << "50 large separated stones were placed";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot place 50 separated stones"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(kScenarioDraws) + " random draws"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioTest, EverySeedOfEveryPresetIsASceneRedrawnDeterministically) {
  // A seed whose first draw does not fit the pour box draws again from derived streams: every
  // seed builds, and a redrawn seed gives the same scene twice.
  constexpr int kSeeds = 300;
  int redrawn_seed = 0;
  for (const std::string& name : ScenarioPresetNames()) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      ScenarioParams p = ScenarioPreset(name);
      p.seed = seed;
      ScenarioReport report;
      ASSERT_NO_THROW(BuildScenarioWorld(p, {}, &report)) << name << " seed " << seed;
      ASSERT_LT(report.draw, kScenarioDraws);
      if (report.draw > 0 && redrawn_seed == 0 && name == "pile") redrawn_seed = seed;
    }
  }
  // About one pile seed in eight does not fit at its first draw.
  ASSERT_GT(redrawn_seed, 0) << "no pile seed in 1.." << kSeeds << " needed a second draw";
  ScenarioParams p = ScenarioPreset("pile");
  p.seed = redrawn_seed;
  const WorldSpec a = BuildScenarioWorld(p), b = BuildScenarioWorld(p);
  EXPECT_EQ(WorldToMjcf(a), WorldToMjcf(b));
  ASSERT_EQ(a.stones.size(), 5u);
}

TEST(ScenarioTest, WorldsAreDeterministicAndFollowTheirType) {
  ScenarioParams p = ScenarioPreset("pile");
  const WorldSpec a = BuildScenarioWorld(p), b = BuildScenarioWorld(p);
  EXPECT_EQ(WorldToMjcf(a), WorldToMjcf(b));
  EXPECT_EQ(a.bed.heights_m, b.bed.heights_m);
  p.seed = 2;
  EXPECT_NE(WorldToMjcf(BuildScenarioWorld(p)), WorldToMjcf(a));
  ASSERT_EQ(a.stones.size(), 5u);
  ASSERT_TRUE(a.pour_box.has_value());
  for (const BodySpec& s : a.stones) {
    const double size = MaxExtent(s.vertices);
    EXPECT_GE(size, 0.03 - 1e-9);
    EXPECT_LE(size, 0.08 + 1e-9);
    const Eigen::Vector3d t = s.X_WB.translation();
    EXPECT_LE(std::abs(t.x() - a.pour_box->center_xy.x()), 0.5 * a.pour_box->inner_m);
    EXPECT_LE(std::abs(t.y() - a.pour_box->center_xy.y()), 0.5 * a.pour_box->inner_m);
  }
}

TEST(ScenarioTest, BoulderSidesPutTheStoneWhereTheyShould) {
  const WorldParams w;
  const Eigen::Vector2d centre(w.bed.center_x_m, w.bed.center_y_m);
  for (const auto& [name, side] : {std::pair{"boulder_near", BoulderSide::kNear},
                                   {"boulder_far", BoulderSide::kFar},
                                   {"boulder_line", BoulderSide::kLine}}) {
    const WorldSpec s = BuildScenarioWorld(ScenarioPreset(name));
    ASSERT_EQ(s.boulders.size(), 1u);
    const Eigen::Vector2d b = s.boulders[0].X_WB.translation().head<2>();
    const Eigen::Vector2d st = s.stones[0].X_WB.translation().head<2>();
    const Eigen::Vector2d d = st - b;
    // The boulder's distance from the line through the stone and the workspace centre.
    const Eigen::Vector2d to_centre = centre - st;
    const Eigen::Vector2d u = to_centre.normalized();
    const double off_line = std::abs(u.x() * (b - st).y() - u.y() * (b - st).x());
    if (side == BoulderSide::kNear) {
      EXPECT_LT(d.x(), -0.05) << name;  // nearer the robot
      // and the stone's push toward the centre clears the boulder
      EXPECT_GT(off_line, HorizontalRadius(s.boulders[0].vertices, s.boulders[0].X_WB.linear()) +
                              HorizontalRadius(s.stones[0].vertices, s.stones[0].X_WB.linear()))
          << name;
    }
    if (side == BoulderSide::kFar) {
      EXPECT_GT(d.x(), 0.05) << name;
    }
    if (side == BoulderSide::kLine) {
      // The boulder lies between the stone and the workspace centre.
      const double along = (b - st).dot(u);
      EXPECT_GT(along, 0.05) << name;
      EXPECT_LT(along, to_centre.norm()) << name;
      EXPECT_LT(off_line, 1e-9) << name;
    }
  }
}

TEST(ScenarioTest, TheFieldIsALongBedWithPilesBouldersAndScatteredStonesInItsNearBand) {
  const ScenarioParams p = ScenarioPreset("field");
  const WorldParams base;
  const WorldParams w = ScenarioWorld(p, base);
  // 2.4 m along the drive (y), 1.2 m deep, its near edge where the default bed's is, the robot's
  // start (the origin) 0.3 m from its right end.
  EXPECT_DOUBLE_EQ(w.bed.width_m, 2.4);
  EXPECT_DOUBLE_EQ(w.bed.length_m, 1.2);
  EXPECT_DOUBLE_EQ(w.bed.center_x_m - 0.6, base.bed.center_x_m - 0.5 * base.bed.length_m);
  EXPECT_DOUBLE_EQ(w.bed.center_y_m - 1.2, -0.3);
  EXPECT_EQ(ScenarioWorld(ScenarioPreset("pile"), base).bed.width_m, base.bed.width_m);

  const WorldSpec s = BuildScenarioWorld(p);
  EXPECT_DOUBLE_EQ(s.params.bed.width_m, 2.4);
  ASSERT_EQ(s.stones.size(), 12u);
  ASSERT_EQ(s.boulders.size(), 2u);
  EXPECT_EQ(s.boulders[0].name, "boulder");
  EXPECT_EQ(s.boulders[1].name, "boulder_1");
  EXPECT_FALSE(s.pour_box.has_value());
  const double near_x = w.bed.center_x_m - 0.5 * w.bed.length_m;
  for (const BodySpec& b : s.stones) {
    const Eigen::Vector3d t = b.X_WB.translation();
    EXPECT_GT(t.x(), near_x) << b.name;
    EXPECT_LT(t.x(), near_x + p.field.stone_depth_m) << b.name;
    EXPECT_LT(std::abs(t.y() - w.bed.center_y_m), 0.5 * w.bed.width_m) << b.name;
  }
  // Stones 0-2 and 3-5 are the two piles: each within its pile radius (and a stone) of its
  // centre; the piles lie apart.
  auto centre = [&](int first) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = first; i < first + 3; ++i) c += s.stones[i].X_WB.translation().head<2>() / 3.0;
    return c;
  };
  for (int first : {0, 3})
    for (int i = first; i < first + 3; ++i)
      EXPECT_LT((s.stones[i].X_WB.translation().head<2>() - centre(first)).norm(),
                p.field.pile_radius_m + 0.5 * p.stones.max_size_m)
          << i;
  EXPECT_GT((centre(0) - centre(3)).norm(), 2 * p.field.pile_radius_m);
  // Stone 6 lies beside the first boulder (within the gap and a few mm), stones 7-11 are scattered
  // clear of every boulder.
  const auto gap_to_boulder = [&](const BodySpec& st, const BodySpec& b) {
    return (st.X_WB.translation() - b.X_WB.translation()).head<2>().norm() -
           HorizontalRadius(b.vertices, b.X_WB.linear()) -
           HorizontalRadius(st.vertices, st.X_WB.linear());
  };
  EXPECT_LT(gap_to_boulder(s.stones[6], s.boulders[0]), p.field.boulder_gap_m + 0.005);
  for (int i = 7; i < 12; ++i)
    for (const BodySpec& b : s.boulders)
      EXPECT_GT(gap_to_boulder(s.stones[i], b), p.scatter.min_gap_m - 1e-9) << i;
}

TEST(ScenarioTest, FieldParametersAreValidatedByName) {
  EXPECT_EQ(ErrorOf("type: field\nstones: {count: 12}"), "");
  EXPECT_NE(ErrorOf("type: field\nfield: {width_m: 2}").find("field.width_m: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {length_m: 0.1}").find("field.length_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {depth_m: 9}").find("field.depth_m"), std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {stone_depth_m: 1.5}").find("field.stone_depth_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {piles: 4}").find("field.piles"), std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {boulders: 0}").find("field.beside_boulder"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nstones: {count: 5}").find("stones.count: must be >= "),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {boulder_size_m: 0.05}").find("field.boulder_size_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {start_offset_m: 3}").find("field.start_offset_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("type: field\nfield: {piles: many}").find("field.piles: has the wrong type"),
            std::string::npos);
  // A layout that fits no draw is an error naming what did not fit.
  ScenarioParams crowded = ScenarioPreset("field");
  crowded.field.length_m = 0.6;
  crowded.stones.count = 30;
  EXPECT_THROW(BuildScenarioWorld(crowded), ScenarioError);
}

TEST(ScenarioTest, PhaseTimesAreBounded) {
  // settle_time_s: 1e9 used to simulate for ever; every phase time is at most kMaxScenarioTimeS.
  EXPECT_NE(ErrorOf("settle_time_s: 1e9\nmax_settle_time_s: 1e9").find("settle_time_s: must be in"),
            std::string::npos);
  EXPECT_NE(ErrorOf("max_settle_time_s: 61").find("max_settle_time_s: must be in"),
            std::string::npos);
  EXPECT_NE(ErrorOf("pile: {hold_s: 1e9}").find("pile.hold_s"), std::string::npos);
  EXPECT_NE(ErrorOf("pile: {lift_s: 1e9}").find("pile.lift_s"), std::string::npos);
  EXPECT_EQ(ErrorOf("settle_time_s: 60\nmax_settle_time_s: 60"), "");
}

TEST(ScenarioTest, FilesLargerThanTheLimitAreRefusedBeforeReading) {
  const auto path = std::filesystem::temp_directory_path() / "pushgrasp_scenario_big.yaml";
  std::ofstream(path) << "name: " << std::string(2 << 20, 'x') << "\n";
  try {
    LoadScenarioFile(path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadScenarioFile("/dev/zero"), ScenarioError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushgrasp::sim
