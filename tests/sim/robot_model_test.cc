#include "pushgrasp/sim/robot_model.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/sim_robot.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {
namespace {

class RobotModelTest : public ::testing::Test {
 protected:
  static WorldSpec Spec() {
    WorldSpec spec = BuildScenarioWorld(ScenarioPreset("single"));
    AddRobot(&spec);
    return spec;
  }
  RobotModelTest() : sim_(Spec()) {}
  int Id(int type, const std::string& name) const {
    return mj_name2id(sim_.model(), type, name.c_str());
  }
  Simulation sim_;
};

TEST_F(RobotModelTest, ArmsHaveSevenLimitedHingesAndForceLimitedServos) {
  const mjModel* m = sim_.model();
  for (char side : {'l', 'r'}) {
    for (const auto& j : RobotNames::ArmJoints(side)) {
      const int id = Id(mjOBJ_JOINT, j);
      ASSERT_GE(id, 0) << j;
      EXPECT_EQ(m->jnt_type[id], mjJNT_HINGE);
      EXPECT_TRUE(m->jnt_limited[id]);
      const int a = Id(mjOBJ_ACTUATOR, j);
      ASSERT_GE(a, 0);
      EXPECT_TRUE(m->actuator_forcelimited[a]);
      EXPECT_GT(m->actuator_forcerange[2 * a + 1], 0.0);
    }
    EXPECT_GE(Id(mjOBJ_SENSOR, std::string(1, side) + "_force"), 0);
    EXPECT_GE(Id(mjOBJ_SENSOR, std::string(1, side) + "_torque"), 0);
    EXPECT_GE(Id(mjOBJ_SITE, std::string(1, side) + "_tool"), 0);
  }
}

TEST_F(RobotModelTest, HandIsUnderactuatedThroughOneTendon) {
  const mjModel* m = sim_.model();
  const auto fingers = RobotNames::FingerJoints();
  EXPECT_EQ(fingers.size(), 6u);  // 3 fingers x 2 hinges
  const int t = Id(mjOBJ_TENDON, "grip");
  ASSERT_GE(t, 0);
  EXPECT_EQ(m->tendon_num[t], 6);
  int grip_actuators = 0;
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_TENDON) ++grip_actuators;
  EXPECT_EQ(grip_actuators, 1);
  for (const auto& f : fingers) {
    const int j = Id(mjOBJ_JOINT, f);
    ASSERT_GE(j, 0);
    EXPECT_GT(m->jnt_stiffness[j], 0.0) << "return spring on " << f;
  }
}

TEST_F(RobotModelTest, BaseIsHolonomicAndHeadPansAndTilts) {
  const mjModel* m = sim_.model();
  EXPECT_EQ(m->jnt_type[Id(mjOBJ_JOINT, "base_x")], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_type[Id(mjOBJ_JOINT, "base_y")], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_type[Id(mjOBJ_JOINT, "base_yaw")], mjJNT_HINGE);
  EXPECT_GE(Id(mjOBJ_JOINT, "head_pan"), 0);
  EXPECT_GE(Id(mjOBJ_JOINT, "head_tilt"), 0);
  EXPECT_GE(Id(mjOBJ_SITE, RobotNames::kCameraSite), 0);
  EXPECT_GE(Id(mjOBJ_BODY, RobotNames::kContainerBody), 0);
}

TEST_F(RobotModelTest, TheFingersMeetSoftGravelAndEverythingElseRigidGravel) {
  const mjModel* m = sim_.model();
  const RobotModelParams defaults;
  const int bed = Id(mjOBJ_GEOM, kBedGeomName);
  ASSERT_GE(bed, 0);
  ASSERT_EQ(m->npair, 6);
  for (int i = 0; i < m->npair; ++i) {
    EXPECT_EQ(m->pair_geom1[i], bed);
    EXPECT_EQ(m->pair_geom2[i], Id(mjOBJ_GEOM, RobotNames::FingerGeoms()[i]));
    EXPECT_DOUBLE_EQ(m->pair_solimp[mjNIMP * i + 2], defaults.finger_gravel_sink_m);
    EXPECT_DOUBLE_EQ(m->pair_friction[5 * i], defaults.finger_friction);
  }
  RobotModelParams rigid;
  rigid.finger_gravel_sink_m = 0;
  WorldSpec spec = BuildScenarioWorld(ScenarioPreset("single"));
  AddRobot(&spec, rigid);
  EXPECT_EQ(Simulation(spec).model()->npair, 0);
}

// The stones of a pile released one after the other where the carry releases them (their centres
// 25 cm above the bin's floor), onto those already in: each lands at about 2 m/s, and the soft
// stone contact lets it sink centimetres into what it hits. Counted by the same rule as a trial's
// collected stones (SimRobot::StonesInContainer). With a 1 cm floor, pile seed 7's third stone
// came out underneath in the on-edge case.
TEST(RobotModelContainerTest, StonesDroppedIntoTheBinOneByOneStayInIt) {
  struct Case {
    const char* name;
    Eigen::Quaterniond q_WS;
    double stagger_m;  // stone i is released (i % 3 - 1) times this off the centre in x and -y
  };
  const Case cases[] = {
      {"flat, staggered", Eigen::Quaterniond::Identity(), 0.01},
      {"on edge, centred",
       Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())), 0.0}};
  for (const Case& c : cases) {
    ScenarioParams sp = ScenarioPreset("pile");
    sp.seed = 7;
    WorldSpec spec = BuildScenarioWorld(sp);
    spec.pour_box.reset();
    AddRobot(&spec);
    Simulation sim(spec);
    SimRobot robot(sim);  // holds the arms in their safe poses, out of the way
    const mjModel* m = sim.model();
    mjData* d = sim.data();
    const RobotModelParams p;
    const Eigen::Vector3d floor_W(p.container_x_m, p.container_y_m, p.container_floor_z_m);
    ASSERT_EQ(spec.stones.size(), 5u);
    std::vector<int> bodies;
    for (const BodySpec& s : spec.stones)
      bodies.push_back(mj_name2id(m, mjOBJ_BODY, s.name.c_str()));
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const int j = m->body_jntadr[bodies[i]];
      const double dx = c.stagger_m * (static_cast<double>(i % 3) - 1.0);
      const double pose[7] = {floor_W.x() + dx, floor_W.y() - dx, floor_W.z() + 0.25, c.q_WS.w(),
                              c.q_WS.x(),       c.q_WS.y(),       c.q_WS.z()};
      std::copy(pose, pose + 7, d->qpos + m->jnt_qposadr[j]);
      std::fill(d->qvel + m->jnt_dofadr[j], d->qvel + m->jnt_dofadr[j] + 6, 0.0);
      robot.Step(500);
      const std::vector<int> in = robot.StonesInContainer();
      for (std::size_t k = 0; k <= i; ++k) {
        EXPECT_NE(std::find(in.begin(), in.end(), static_cast<int>(k)), in.end())
            << c.name << ": stone " << k << " after dropping stone " << i << " is at "
            << (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * bodies[k]) - floor_W).transpose()
            << " from the floor's centre";
      }
    }
  }
}

TEST(RobotModelParamsTest, ValidateNamesTheField) {
  RobotModelParams p;
  p.arm_kp = 0;
  try {
    MakeRobotMjcf(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm_kp"), std::string::npos);
  }
  for (const double sink_m : {-0.01, 0.1, std::nan("")}) {
    RobotModelParams q;
    q.finger_gravel_sink_m = sink_m;
    WorldSpec spec;
    try {
      AddRobot(&spec, q);
      FAIL() << sink_m;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("finger_gravel_sink_m: must be in [0, 0.1)"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(RobotModelParamsTest, AddRobotAppendsToTheSplicePoints) {
  WorldSpec spec;
  AddRobot(&spec);
  EXPECT_NE(spec.extra_worldbody.find("robot_base"), std::string::npos);
  EXPECT_NE(spec.extra_sections.find("<actuator>"), std::string::npos);
}

}  // namespace
}  // namespace pushgrasp::sim
