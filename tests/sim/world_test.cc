#include "pushgrasp/sim/world.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>

namespace pushgrasp::sim {
namespace {

TEST(WorldTest, GravelBedHasPebbleReliefAroundTheSurfaceHeight) {
  const BedParams bed;
  const Heightfield hf = MakeGravelBed(bed, 1);
  EXPECT_EQ(hf.cols, 121);  // 0.6 m at 5 mm
  EXPECT_EQ(hf.rows, 161);  // 0.8 m at 5 mm
  double sum = 0, sum2 = 0;
  for (float h : hf.heights_m) sum += h, sum2 += h * h;
  const double n = static_cast<double>(hf.heights_m.size());
  EXPECT_NEAR(hf.z0_m + sum / n, bed.surface_z_m, 1e-9);
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_GT(sd, 0.001);
  EXPECT_LT(sd, 0.006);
  EXPECT_GT(hf.MaxHeight(), 0.008);
  EXPECT_LT(hf.MaxHeight(), 0.025);
  EXPECT_EQ(MakeGravelBed(bed, 1).heights_m, hf.heights_m);
  EXPECT_NE(MakeGravelBed(bed, 2).heights_m, hf.heights_m);
  // Grid vertices are exact; x along columns, y along rows.
  const double x = bed.center_x_m - 0.5 * bed.length_m + 10 * bed.cell_m;
  const double y = bed.center_y_m - 0.5 * bed.width_m + 20 * bed.cell_m;
  EXPECT_NEAR(hf.HeightAt(bed, x, y), hf.z0_m + hf.heights_m[20 * hf.cols + 10], 1e-6);
}

TEST(WorldTest, CompiledModelHasTheNotesSettingsAndTheBedMuJoCoCollidesWith) {
  WorldSpec spec;
  spec.bed = MakeGravelBed(spec.params.bed, 4);
  ModelPtr m = LoadWorld(spec);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
  EXPECT_DOUBLE_EQ(m->opt.impratio, 10);
  EXPECT_EQ(m->vis.quality.offsamples, 0);
  EXPECT_GE(m->vis.global.offwidth, 640);
  EXPECT_EQ(m->hfield_nrow[0], 161);
  EXPECT_EQ(m->hfield_ncol[0], 121);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  // Rays straight down hit the heightfield where HeightAt says (bilinear vs MuJoCo's triangles).
  const BedParams& bed = spec.params.bed;
  double max_err = 0;
  for (int i = 0; i < 200; ++i) {
    const double x = bed.center_x_m - 0.25 + 0.0025 * i, y = bed.center_y_m - 0.3 + 0.003 * i;
    const mjtNum from[3] = {x, y, 1.5}, dir[3] = {0, 0, -1};
    int geom = -1;
    const double dist = mj_ray(m.get(), d.get(), from, dir, nullptr, 1, -1, &geom);
    ASSERT_EQ(geom, mj_name2id(m.get(), mjOBJ_GEOM, "bed"));
    max_err = std::max(max_err, std::abs(1.5 - dist - spec.bed.HeightAt(bed, x, y)));
  }
  EXPECT_LT(max_err, 0.003);
}

TEST(WorldTest, HeadCameraLooksAtTheBedCentre) {
  const WorldParams w;
  const Eigen::Isometry3d X = HeadCameraPose(w);
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0.1, 0, 1.6)));
  const Eigen::Vector3d to_bed =
      (Eigen::Vector3d(w.bed.center_x_m, w.bed.center_y_m, w.bed.surface_z_m) - X.translation())
          .normalized();
  EXPECT_NEAR(X.linear().col(2).dot(to_bed), 1.0, 1e-12);
  EXPECT_NEAR(X.linear().col(0).dot(Eigen::Vector3d(0, -1, 0)), 1.0, 1e-12);  // image x: right
  EXPECT_LT(X.linear().col(1).z(), 0.0);                                      // image y: down
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
  const Eigen::Isometry3d down = LookAt({0.7, 0, 1.5}, {0.7, 0, 0.75});
  EXPECT_TRUE(down.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(down.linear().col(0).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_NEAR(down.linear().determinant(), 1.0, 1e-12);
  EXPECT_THROW(LookAt({0, 0, 1}, {0, 0, 1}), std::invalid_argument);
}

TEST(WorldTest, ExtraMjcfIsSplicedIn) {
  WorldSpec spec;
  spec.bed = MakeGravelBed(spec.params.bed, 1);
  spec.extra_assets = R"(<mesh name="tool" vertex="0 0 0  0.01 0 0  0 0.01 0  0 0 0.01"/>)";
  spec.extra_worldbody = R"(<body name="robot_rod" pos="0.5 0 1.2"><joint name="rod_z"
    type="slide" axis="0 0 1"/><geom type="mesh" mesh="tool" mass="0.1"/></body>)";
  spec.extra_sections = R"(<actuator><position name="rod" joint="rod_z" kp="100"/></actuator>)";
  ModelPtr m = LoadWorld(spec);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "robot_rod"), 0);
  EXPECT_EQ(m->nu, 1);
}

TEST(WorldTest, ParamsValidateNamingTheField) {
  WorldParams w;
  w.bed.cell_m = 0;
  try {
    w.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bed.cell_m"), std::string::npos);
  }
  w = {};
  w.physics.stone_solref_s = 0.001;
  EXPECT_THROW(w.Validate(), std::invalid_argument);
  EXPECT_THROW(LoadMjcf("<mujoco><worldbody><geom type='box'/></worldbody>"), std::runtime_error);
}

}  // namespace
}  // namespace pushgrasp::sim
