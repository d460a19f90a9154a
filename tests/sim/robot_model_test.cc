#include "pushgrasp/sim/robot_model.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "pushgrasp/sim/scenario.h"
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

TEST(RobotModelParamsTest, ValidateNamesTheField) {
  RobotModelParams p;
  p.arm_kp = 0;
  try {
    MakeRobotMjcf(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm_kp"), std::string::npos);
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
