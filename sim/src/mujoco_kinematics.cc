#include "pushgrasp/sim/mujoco_kinematics.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/core/random.h"
#include "pushgrasp/sim/robot_model.h"

namespace pushgrasp::sim {

struct MujocoKinematics::ArmIndex {
  std::vector<int> qpos, dof;
  int site = -1;
  robot::JointLimits limits;
};

void IkParams::Validate() const {
  auto req = [](bool ok, const char* f, const char* w) {
    if (!ok) throw std::invalid_argument(std::string("IkParams.") + f + ": " + w);
  };
  req(position_tol_m > 0, "position_tol_m", "must be > 0");
  req(orientation_tol_rad > 0, "orientation_tol_rad", "must be > 0");
  req(max_iterations >= 1, "max_iterations", "must be >= 1");
  req(restarts >= 0, "restarts", "must be >= 0");
  req(damping > 0, "damping", "must be > 0");
}

namespace {
int Id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::invalid_argument("MujocoKinematics: the model has no '" + name + "'");
  return id;
}
}  // namespace

MujocoKinematics::MujocoKinematics(const mjModel* m, const IkParams& params)
    : m_(m), d_(mj_makeData(m)), params_(params) {
  params_.Validate();
  for (int s = 0; s < 2; ++s) {
    const char c = s == 0 ? 'l' : 'r';
    auto a = std::make_unique<ArmIndex>();
    const auto names = RobotNames::ArmJoints(c);
    a->limits.lower.resize(7);
    a->limits.upper.resize(7);
    for (int i = 0; i < 7; ++i) {
      const int j = Id(m, mjOBJ_JOINT, names[static_cast<std::size_t>(i)]);
      a->qpos.push_back(m->jnt_qposadr[j]);
      a->dof.push_back(m->jnt_dofadr[j]);
      a->limits.lower[i] = m->jnt_range[2 * j];
      a->limits.upper[i] = m->jnt_range[2 * j + 1];
    }
    a->site = Id(m, mjOBJ_SITE, std::string(1, c) + "_tool");
    arms_[s] = std::move(a);
  }
  camera_site_ = Id(m, mjOBJ_SITE, RobotNames::kCameraSite);
  for (int i = 0; i < 2; ++i)
    head_qpos_[i] = m->jnt_qposadr[Id(m, mjOBJ_JOINT, RobotNames::kHeadJoints[i])];
  for (const char* b : RobotNames::kBaseJoints) d_->qpos[m->jnt_qposadr[Id(m, mjOBJ_JOINT, b)]] = 0;
}

MujocoKinematics::~MujocoKinematics() { mj_deleteData(d_); }

robot::JointLimits MujocoKinematics::Limits(robot::ArmSide side) const {
  return arms_[side == robot::ArmSide::kLeft ? 0 : 1]->limits;
}

void MujocoKinematics::SetArm(const ArmIndex& a, const Eigen::VectorXd& q) const {
  if (q.size() != 7) throw std::invalid_argument("MujocoKinematics: q must have 7 joints");
  for (int i = 0; i < 7; ++i) d_->qpos[a.qpos[static_cast<std::size_t>(i)]] = q[i];
  mj_kinematics(m_, d_);
}

Eigen::Isometry3d MujocoKinematics::SitePose(int site) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = d_->site_xpos[3 * site + r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d_->site_xmat[9 * site + 3 * r + c];
  }
  return X;
}

Eigen::Isometry3d MujocoKinematics::ToolPose(robot::ArmSide side, const Eigen::VectorXd& q) const {
  const ArmIndex& a = *arms_[side == robot::ArmSide::kLeft ? 0 : 1];
  SetArm(a, q);
  return SitePose(a.site);
}

Eigen::Isometry3d MujocoKinematics::CameraPose(double pan, double tilt) const {
  d_->qpos[head_qpos_[0]] = pan;
  d_->qpos[head_qpos_[1]] = tilt;
  mj_kinematics(m_, d_);
  return SitePose(camera_site_);
}

robot::IkResult MujocoKinematics::SolveIk(robot::ArmSide side, const Eigen::Isometry3d& X_BT,
                                          const Eigen::VectorXd& q_seed) const {
  const ArmIndex& a = *arms_[side == robot::ArmSide::kLeft ? 0 : 1];
  const IkParams& p = params_;
  robot::IkResult best;
  double best_cost = 1e300;
  Rng rng(p.seed);
  std::vector<mjtNum> jacp(3 * m_->nv), jacr(3 * m_->nv);
  Eigen::Matrix<double, 6, 7> J;
  for (int start = 0; start <= p.restarts; ++start) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i)
      q[i] = start == 0 ? std::clamp(q_seed[i], a.limits.lower[i], a.limits.upper[i])
                        : rng.Uniform(a.limits.lower[i], a.limits.upper[i]);
    double prev = 1e300;
    int stall = 0;
    for (int it = 0; it < p.max_iterations; ++it) {
      ++best.iterations;
      SetArm(a, q);
      mj_comPos(m_, d_);
      const Eigen::Isometry3d X = SitePose(a.site);
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = X_BT.translation() - X.translation();
      const Eigen::AngleAxisd aa(X_BT.linear() * X.linear().transpose());
      e.tail<3>() = aa.angle() * aa.axis();
      const double ep = e.head<3>().norm(), er = std::abs(aa.angle());
      const double cost = ep + 0.1 * er;
      if (cost < best_cost) {
        best_cost = cost;
        best.q = q;
        best.position_error_m = ep;
        best.orientation_error_rad = er;
      }
      if (ep < p.position_tol_m && er < p.orientation_tol_rad) {
        best.q = q;
        best.position_error_m = ep;
        best.orientation_error_rad = er;
        best.reachable = true;
        return best;
      }
      stall = cost > 0.98 * prev ? stall + 1 : 0;
      if (stall >= 6) break;
      prev = cost;
      mj_jacSite(m_, d_, jacp.data(), jacr.data(), a.site);
      for (int c = 0; c < 7; ++c) {
        const int dof = a.dof[static_cast<std::size_t>(c)];
        for (int r = 0; r < 3; ++r) {
          J(r, c) = jacp[static_cast<std::size_t>(r * m_->nv + dof)];
          J(3 + r, c) = jacr[static_cast<std::size_t>(r * m_->nv + dof)];
        }
      }
      const double lambda2 = p.damping * p.damping;
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::Matrix<double, 7, 1> dq = J.transpose() * A.ldlt().solve(e);
      const double maxstep = dq.cwiseAbs().maxCoeff();
      if (maxstep > 0.25) dq *= 0.25 / maxstep;
      for (int i = 0; i < 7; ++i)
        q[i] = std::clamp(q[i] + dq[i], a.limits.lower[i], a.limits.upper[i]);
    }
  }
  return best;
}

}  // namespace pushgrasp::sim
