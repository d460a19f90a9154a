#include "pushgrasp/sim/mujoco_kinematics.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>
#include <vector>

#include "pushgrasp/core/random.h"
#include "pushgrasp/robot/skills.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {
namespace {

using robot::ArmSide;

class MujocoKinematicsTest : public ::testing::Test {
 protected:
  MujocoKinematicsTest() : sim_(Spec()), kin_(sim_.model()) {}
  static WorldSpec Spec() {
    WorldSpec spec = BuildScenarioWorld(ScenarioPreset("single"));
    AddRobot(&spec);
    return spec;
  }
  Eigen::VectorXd RandomQ(Rng& rng, ArmSide side, double margin = 0.1) const {
    const robot::JointLimits l = kin_.Limits(side);
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.Uniform(l.lower[i] + margin, l.upper[i] - margin);
    return q;
  }
  Simulation sim_;
  MujocoKinematics kin_;
};

// The solver's own forward kinematics and Jacobian are MuJoCo's, bit for bit, so the solutions are
// those of mj_kinematics + mj_comPos + mj_jacSite on the whole model.
TEST_F(MujocoKinematicsTest, SolverKinematicsAreMujocosBitForBit) {
  const mjModel* m = sim_.model();
  mjData* d = mj_makeData(m);
  for (const char* b : RobotNames::kBaseJoints) {
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, b)]] = 0;
  }
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  Rng rng(17);
  int compared = 0;
  for (ArmSide side : {ArmSide::kLeft, ArmSide::kRight}) {
    const char c = side == ArmSide::kLeft ? 'l' : 'r';
    const int site = mj_name2id(m, mjOBJ_SITE, (std::string(1, c) + "_tool").c_str());
    const auto names = RobotNames::ArmJoints(c);
    for (int k = 0; k < 20; ++k) {
      // Both arms move, so the centre of mass of the whole robot changes between calls.
      const Eigen::VectorXd q = RandomQ(rng, side), q_other = RandomQ(rng, side);
      kin_.ToolPose(side == ArmSide::kLeft ? ArmSide::kRight : ArmSide::kLeft, q_other);
      const auto other = RobotNames::ArmJoints(side == ArmSide::kLeft ? 'r' : 'l');
      for (int i = 0; i < 7; ++i) {
        const int j = mj_name2id(m, mjOBJ_JOINT, names[static_cast<std::size_t>(i)].c_str());
        const int o = mj_name2id(m, mjOBJ_JOINT, other[static_cast<std::size_t>(i)].c_str());
        d->qpos[m->jnt_qposadr[j]] = q[i];
        d->qpos[m->jnt_qposadr[o]] = q_other[i];
      }
      mj_kinematics(m, d);
      mj_comPos(m, d);
      mj_jacSite(m, d, jacp.data(), jacr.data(), site);
      Eigen::Isometry3d X;
      Eigen::Matrix<double, 6, 7> J;
      kin_.ToolPoseAndJacobian(side, q, &X, &J);
      for (int r = 0; r < 3; ++r) {
        EXPECT_EQ(X.translation()[r], d->site_xpos[3 * site + r]);
        for (int col = 0; col < 3; ++col) {
          EXPECT_EQ(X.linear()(r, col), d->site_xmat[9 * site + 3 * r + col]);
        }
      }
      for (int i = 0; i < 7; ++i) {
        const int j = mj_name2id(m, mjOBJ_JOINT, names[static_cast<std::size_t>(i)].c_str());
        const int dof = m->jnt_dofadr[j];
        for (int r = 0; r < 3; ++r) {
          EXPECT_EQ(J(r, i), jacp[static_cast<std::size_t>(r * m->nv + dof)]) << "joint " << i;
          EXPECT_EQ(J(3 + r, i), jacr[static_cast<std::size_t>(r * m->nv + dof)]) << "joint " << i;
        }
      }
      ++compared;
    }
  }
  mj_deleteData(d);
  EXPECT_EQ(compared, 40);
}

TEST_F(MujocoKinematicsTest, LimitsAreRealAndSevenJoints) {
  for (ArmSide side : {ArmSide::kLeft, ArmSide::kRight}) {
    const robot::JointLimits l = kin_.Limits(side);
    ASSERT_EQ(l.lower.size(), 7);
    EXPECT_EQ(kin_.num_joints(side), 7);
    for (int i = 0; i < 7; ++i) {
      EXPECT_LT(l.lower[i], 0.0);
      EXPECT_GT(l.upper[i], 0.0);
      EXPECT_LT(l.upper[i], 3.2) << "joint " << i;
    }
  }
}

// FK(IK(x)) for poses made reachable by construction (FK of random joints), solved from a
// different seed (its cost per call is BM_IkRandom in benchmarks/selection_benchmark).
TEST_F(MujocoKinematicsTest, IkReproducesRandomReachablePoses) {
  Rng rng(11);
  int solved = 0, total = 0;
  for (ArmSide side : {ArmSide::kLeft, ArmSide::kRight}) {
    const robot::JointLimits limits = kin_.Limits(side);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Isometry3d X = kin_.ToolPose(side, RandomQ(rng, side));
      const Eigen::VectorXd seed = RandomQ(rng, side);
      const robot::IkResult ik = kin_.SolveIk(side, X, seed);
      ++total;
      EXPECT_TRUE(limits.Contains(ik.q));
      if (!ik.reachable) continue;
      ++solved;
      const Eigen::Isometry3d X_ik = kin_.ToolPose(side, ik.q);
      EXPECT_LT(robot::PositionError(X, X_ik), 1e-3);
      EXPECT_LT(robot::OrientationError(X, X_ik), 0.01);
    }
  }
  std::printf("IK: %d/%d random reachable poses solved\n", solved, total);
  EXPECT_GE(solved, 95);
}

// The skills' case: small steps from the current joints all solve (its cost per call is
// BM_IkWarmStarted in benchmarks/selection_benchmark).
TEST_F(MujocoKinematicsTest, WarmStartedIkSolvesEveryStep) {
  Rng rng(3);
  const Eigen::VectorXd q = RandomQ(rng, ArmSide::kRight, 0.5);
  Eigen::Isometry3d X = kin_.ToolPose(ArmSide::kRight, q);
  int ok = 0;
  for (int k = 0; k < 200; ++k) {
    X.translation().z() -= 0.0005;
    const robot::IkResult ik = kin_.SolveIk(ArmSide::kRight, X, q);
    ok += ik.reachable;
    if (ik.reachable) {
      EXPECT_LT(robot::PositionError(X, kin_.ToolPose(ArmSide::kRight, ik.q)), 1e-3);
    }
  }
  EXPECT_EQ(ok, 200);
}

TEST_F(MujocoKinematicsTest, OutOfReachIsUnreachableNeverAWrongSolution) {
  Rng rng(5);
  for (ArmSide side : {ArmSide::kLeft, ArmSide::kRight}) {
    const robot::JointLimits limits = kin_.Limits(side);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(2.5, 0, 1), Eigen::Vector3d(0.2, 0, 3.0), Eigen::Vector3d(1.6, 1.2, 0.7),
          Eigen::Vector3d(0.15, side == ArmSide::kLeft ? -1.4 : 1.4, 0.9)}) {
      const robot::IkResult ik =
          kin_.SolveIk(side, robot::RodPose(p, Eigen::Vector3d::UnitX()), RandomQ(rng, side));
      EXPECT_FALSE(ik.reachable) << p.transpose();
      EXPECT_TRUE(limits.Contains(ik.q));
      EXPECT_GT(ik.position_error_m, 1e-3);
    }
    // Within the sphere of the arm's length but out of reach: 2 cm short of the straight arm's
    // tool position (q = 0 stretches the arm forward), with the tool pointing down, so the last
    // link points away from the rest of the arm. These are solved (and fail), not rejected early.
    const Eigen::Vector3d stretched = kin_.ToolPose(side, Eigen::VectorXd::Zero(7)).translation();
    const Eigen::Vector3d dirs[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
    for (const Eigen::Vector3d& dir : dirs) {
      const robot::IkResult ik =
          kin_.SolveIk(side, robot::RodPose(stretched - 0.02 * Eigen::Vector3d::UnitX(), dir),
                       RandomQ(rng, side));
      EXPECT_FALSE(ik.reachable);
      EXPECT_GT(ik.iterations, 0);
      EXPECT_TRUE(limits.Contains(ik.q));
      EXPECT_GT(ik.position_error_m, 1e-3);
    }
  }
}

TEST_F(MujocoKinematicsTest, ReachesTheBedFromTheOrigin) {
  int ok = 0, n = 0;
  for (double x : {0.5, 0.75, 1.0})
    for (double y : {-0.35, 0.0, 0.35}) {
      ++n;
      ok += kin_.SolveIk(ArmSide::kRight, robot::RodPose({x, y, 0.8}, Eigen::Vector3d::UnitY()),
                         Eigen::VectorXd::Zero(7))
                .reachable;
    }
  EXPECT_EQ(ok, n);
}

TEST_F(MujocoKinematicsTest, CameraPoseIsTheDefaultHeadPoseWhenPointedAtTheBed) {
  const Eigen::Isometry3d X = kin_.CameraPose(0.0, std::atan2(1.6 - 0.75, 0.65));
  const Eigen::Isometry3d ref = HeadCameraPose();
  EXPECT_LT(robot::PositionError(X, ref), 1e-6);
  EXPECT_LT(robot::OrientationError(X, ref), 1e-6);
}

TEST(IkParamsTest, ValidateNamesTheField) {
  IkParams p;
  p.max_iterations = 0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_iterations"), std::string::npos);
  }
}

}  // namespace
}  // namespace pushgrasp::sim
