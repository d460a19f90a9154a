#include "pushgrasp/sim/grasp_survey.h"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/skill_trial.h"

namespace pushgrasp::sim {
namespace {

// Moves every stone but `keep` off the bed onto the floor, one beside the other, at rest.
void ClearBedBut(Simulation* sim, int keep) {
  const mjModel* m = sim->model();
  mjData* d = sim->data();
  for (int i = 0; i < sim->num_stones(); ++i) {
    if (i == keep) continue;
    const int body = mj_name2id(m, mjOBJ_BODY, sim->spec().stones[i].name.c_str());
    const int joint = m->body_jntadr[body];
    mjtNum* q = d->qpos + m->jnt_qposadr[joint];
    q[0] = 3.0 + 0.2 * i;
    q[1] = 3.0;
    q[2] = 0.2;
    for (int k = 0; k < 6; ++k) d->qvel[m->jnt_dofadr[joint] + k] = 0.0;
  }
  mj_forward(m, d);
  sim->Step(250);
}

// Heading (rad, about z_W) of the long principal axis of the stone's vertices seen from above.
double LongAxisYaw(const BodySpec& stone, const Eigen::Isometry3d& X_WS) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& v : stone.vertices) mean += (X_WS * v).head<2>();
  mean /= static_cast<double>(stone.vertices.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& v : stone.vertices) {
    const Eigen::Vector2d p = (X_WS * v).head<2>() - mean;
    cov += p * p.transpose();
  }
  const Eigen::Vector2d major =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
  return std::atan2(major.y(), major.x());
}

}  // namespace

std::string_view ToString(ClosingAxis axis) {
  return axis == ClosingAxis::kAcrossShort ? "across_short" : "across_long";
}

std::vector<GraspSurveyAttempt> RunGraspSurvey(const GraspSurveyParams& p,
                                               const std::function<void(int, int)>& progress) {
  p.grasp.Validate();
  ScenarioParams sp = ResolveScenario(p.scenario);
  sp.seed = p.seed;
  // The scene's stones, not stones.count: a vpg scenario takes its objects from its file.
  const int stones = static_cast<int>(BuildScenarioWorld(sp).stones.size());
  std::vector<GraspSurveyAttempt> out;
  for (int k = 0; k < stones; ++k) {
    for (const ClosingAxis axis : {ClosingAxis::kAcrossShort, ClosingAxis::kAcrossLong}) {
      const RobotScene scene = MakeRobotScene(sp, p.robot);
      Simulation& sim = *scene.sim;
      SimRobot& robot = *scene.robot;
      ClearBedBut(&sim, k);
      const StoneTruth before = sim.Truth().stones[static_cast<std::size_t>(k)];
      // x_G, the closing direction, along the footprint's short axis or its long one.
      const double long_yaw =
          LongAxisYaw(sim.spec().stones[static_cast<std::size_t>(k)], before.X_WS);
      const double yaw = axis == ClosingAxis::kAcrossShort ? long_yaw + 0.5 * M_PI : long_yaw;
      Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
      X_WG.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
      X_WG.translation() = before.X_WS.translation();
      const robot::Robot& R = robot.robot();
      robot::MoveJoints(R, robot::ArmSide::kRight, robot.ReadyPose(robot::ArmSide::kRight), 1.0);
      const robot::GraspSkillResult g = robot::SweepGrasp(R, X_WG, p.grasp);
      const StoneTruth after = sim.Truth().stones[static_cast<std::size_t>(k)];
      GraspSurveyAttempt a;
      a.stone = k;
      a.axis = axis;
      a.size_m = before.size_m;
      a.top_above_bed_m = before.top_above_bed_m;
      a.outcome = g.outcome;
      a.truth_lifted = after.clearance_above_bed_m > 0.03;
      a.moved_m = (after.X_WS.translation() - before.X_WS.translation()).head<2>().norm();
      out.push_back(a);
      if (progress) progress(static_cast<int>(out.size()), 2 * stones);
    }
  }
  return out;
}

}  // namespace pushgrasp::sim
