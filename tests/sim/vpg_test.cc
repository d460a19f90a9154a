#include "pushgrasp/sim/vpg.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {
namespace {

const std::filesystem::path kVpg = std::filesystem::path(PUSHGRASP_REAL_DATA_DIR) / "vpg";

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("pushgrasp_vpg_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(VpgTest, ReadsATestCaseAndDropsObjectsOutsideTheWorkspace) {
  const auto objects = ReadVpgTestCase(kVpg / "test-cases" / "test-10-obj-00.txt");
  ASSERT_EQ(objects.size(), 10u);
  EXPECT_EQ(objects[0].mesh, "0.obj");
  EXPECT_NEAR(objects[0].position.x(), -0.8639966249465942, 1e-12);
  const WorldParams w;
  const Heightfield bed = MakeGravelBed(w.bed, 1);
  const VpgPlacement placed = PlaceVpgObjects(objects, kVpg / "blocks", w, bed, 2600);
  // Outside x in [-0.724, -0.276]: lines 1, 4, 10; outside y in [-0.224, 0.224]: lines 7, 9;
  // line 8 lies at z = -726 m.
  ASSERT_EQ(placed.dropped.size(), 6u);
  const char* expected[] = {"line 1: 0.obj", "line 4: 7.obj", "line 7: 2.obj",
                            "line 8: 6.obj", "line 9: 0.obj", "line 10: 6.obj"};
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(placed.dropped[i].rfind(expected[i], 0), 0u) << placed.dropped[i];
  EXPECT_NE(placed.dropped[3].find("outside the VPG workspace"), std::string::npos);
  EXPECT_EQ(placed.bodies.size(), 4u);
  for (const BodySpec& b : placed.bodies) {
    const Eigen::Vector3d t = b.X_WB.translation();
    EXPECT_LT(std::abs(t.x() - w.bed.center_x_m), 0.5 * w.bed.length_m);
    EXPECT_LT(std::abs(t.y() - w.bed.center_y_m), 0.5 * w.bed.width_m);
    EXPECT_GT(t.z(), w.bed.surface_z_m - 0.02);
  }
}

TEST(VpgTest, UpstreamLayoutIsTurnedSoFarStaysFar) {
  // Upstream, the robot looks along -x: an object at x = -0.7 is farther than one at -0.3.
  std::vector<VpgObject> objects(2);
  objects[0] = {"0.obj", {1, 0, 0}, {-0.7, 0.1, 0.03}, {0, 0, 0}, 1};
  objects[1] = {"0.obj", {1, 0, 0}, {-0.3, 0.1, 0.03}, {0, 0, 0}, 2};
  const WorldParams w;
  const auto placed = PlaceVpgObjects(objects, kVpg / "blocks", w, MakeGravelBed(w.bed, 1), 2600);
  ASSERT_EQ(placed.bodies.size(), 2u);
  EXPECT_GT(placed.bodies[0].X_WB.translation().x(), placed.bodies[1].X_WB.translation().x());
  EXPECT_NEAR(placed.bodies[0].X_WB.translation().x(), w.bed.center_x_m + 0.2, 1e-9);
  EXPECT_NEAR(placed.bodies[0].X_WB.translation().y(), -0.1, 1e-9);
}

TEST(VpgTest, ScenarioLoadsSettlesAndReportsDrops) {
  ScenarioParams p =
      ResolveScenario("vpg:" + (kVpg / "test-cases" / "test-10-obj-07.txt").string());
  ScenarioReport report;
  Simulation sim(BuildScenarioWorld(p, {}, &report));
  const SettleReport r = sim.Settle(p);
  EXPECT_TRUE(r.at_rest);
  EXPECT_EQ(sim.num_stones() + static_cast<int>(report.dropped.size()), 10);
  for (const StoneTruth& s : sim.Truth().stones) {
    EXPECT_TRUE(s.in_workspace) << s.name;
    EXPECT_GT(s.clearance_above_bed_m, -0.003) << s.name;
  }
}

TEST(VpgTest, MalformedCasesGiveClearErrors) {
  auto error = [](const std::filesystem::path& p) -> std::string {
    try {
      ReadVpgTestCase(p);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(
      error(WriteTemp("short.txt", "0.obj 1 0 0 -0.5 0 0.02\n")).find(":1: expected 10 fields"),
      std::string::npos);
  EXPECT_NE(
      error(WriteTemp("nan.txt", "0.obj 1 0 0 -0.5 0 0.02 0 0 0\n1.obj 1 0 0 x 0 0.02 0 0 0\n"))
          .find(":2: field 5 ('x') is not a finite number"),
      std::string::npos);
  EXPECT_NE(error(WriteTemp("empty.txt", "\n")).find("has no objects"), std::string::npos);
  EXPECT_NE(error("/nonexistent/case.txt").find("cannot open"), std::string::npos);
  const auto missing_mesh = WriteTemp("mesh.txt", "99.obj 1 0 0 -0.5 0 0.02 0 0 0\n");
  const WorldParams w;
  try {
    PlaceVpgObjects(ReadVpgTestCase(missing_mesh), kVpg / "blocks", w, MakeGravelBed(w.bed, 1),
                    2600);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("99.obj"), std::string::npos) << e.what();
  }
}

TEST(VpgTest, MeshNamesArePlainFileNamesInTheMeshFolder) {
  for (const char* mesh : {"../../x.obj", "/etc/passwd", "blocks/0.obj", ".."}) {
    const auto path = WriteTemp("path.txt", std::string(mesh) + " 1 0 0 -0.5 0 0.02 0 0 0\n");
    try {
      ReadVpgTestCase(path);
      FAIL() << mesh;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("must be a file name in the mesh folder"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(VpgTest, ObjectCountIsBounded) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "0.obj 1 0 0 -0.5 0 0.02 0 0 0\n";
  try {
    ReadVpgTestCase(WriteTemp("many.txt", text));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(":51: more than 50 objects"), std::string::npos)
        << e.what();
  }
  text.resize(50 * text.size() / 1000);
  EXPECT_EQ(ReadVpgTestCase(WriteTemp("fifty.txt", text)).size(), 50u);
}

}  // namespace
}  // namespace pushgrasp::sim
