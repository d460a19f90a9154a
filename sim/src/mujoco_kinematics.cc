#include "pushgrasp/sim/mujoco_kinematics.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/core/random.h"
#include "pushgrasp/sim/robot_model.h"

namespace pushgrasp::sim {

// One body of an arm's serial chain: its fixed offset on the parent body and at most one arm
// joint (a hinge: axis and anchor in the body frame, angle q - qpos0), as mj_kinematics applies
// them.
struct ChainLink {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  int joint = -1;  ///< 0..6 into the arm's joints, -1 for a body without a joint
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX(), anchor = Eigen::Vector3d::Zero();
  double qpos0 = 0.0;
};

struct MujocoKinematics::ArmIndex {
  std::vector<int> qpos, dof;
  int site = -1;
  robot::JointLimits limits;
  // The chain from the first arm joint's body to the tool site's body, starting from the pose of
  // that body's parent in B (which no arm joint moves), and the site's offset on the last body.
  std::vector<ChainLink> chain;
  Eigen::Matrix3d root_rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d root_pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d site_rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d site_pos = Eigen::Vector3d::Zero();
  // The first joint's anchor in B and an upper bound of the tool site's distance from it.
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  double reach_m = 0.0;
};

namespace {

Eigen::Matrix3d QuatToMatrix(const mjtNum* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// The arm's tool pose in B at joints q, with the world axis and anchor of every arm joint (the
// columns of the 6D Jacobian of a hinge chain are axis x (p_tool - anchor) and axis). The same
// arithmetic as mj_kinematics on the chain's bodies only.
struct ChainPose {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  Eigen::Matrix<double, 3, 7> axes, anchors;
};

void ChainFk(const std::vector<ChainLink>& chain, const Eigen::Matrix3d& root_rot,
             const Eigen::Vector3d& root_pos, const Eigen::Matrix3d& site_rot,
             const Eigen::Vector3d& site_pos, const Eigen::Matrix<double, 7, 1>& q,
             ChainPose* out) {
  Eigen::Matrix3d R = root_rot;
  Eigen::Vector3d p = root_pos;
  for (const ChainLink& l : chain) {
    p += R * l.pos;
    R = R * l.rot;
    if (l.joint < 0) continue;
    const Eigen::Vector3d w = p + R * l.anchor;
    out->axes.col(l.joint) = R * l.axis;
    out->anchors.col(l.joint) = w;
    R = R * Eigen::AngleAxisd(q[l.joint] - l.qpos0, l.axis).toRotationMatrix();
    p = w - R * l.anchor;
  }
  out->p = p + R * site_pos;
  out->R = R * site_rot;
}

}  // namespace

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
  std::array<int, 7> arm_joints[2];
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
    arm_joints[s] = {};
    for (int i = 0; i < 7; ++i)
      arm_joints[s][i] = Id(m, mjOBJ_JOINT, names[static_cast<std::size_t>(i)]);
    arms_[s] = std::move(a);
  }
  camera_site_ = Id(m, mjOBJ_SITE, RobotNames::kCameraSite);
  for (int i = 0; i < 2; ++i)
    head_qpos_[i] = m->jnt_qposadr[Id(m, mjOBJ_JOINT, RobotNames::kHeadJoints[i])];
  for (const char* b : RobotNames::kBaseJoints) d_->qpos[m->jnt_qposadr[Id(m, mjOBJ_JOINT, b)]] = 0;
  mj_kinematics(m_, d_);
  for (int s = 0; s < 2; ++s) BuildChain(arm_joints[s], arms_[s].get());
}

void MujocoKinematics::BuildChain(const std::array<int, 7>& joints, ArmIndex* a) const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("MujocoKinematics: the arm is not a serial hinge chain: " + what);
  };
  const int first = m_->jnt_bodyid[joints[0]];
  std::vector<int> bodies;
  for (int b = m_->site_bodyid[a->site];; b = m_->body_parentid[b]) {
    if (b <= 0) fail("the tool site is not below the first arm joint");
    bodies.push_back(b);
    if (b == first) break;
  }
  std::reverse(bodies.begin(), bodies.end());
  int found = 0;
  for (const int b : bodies) {
    ChainLink l;
    l.pos = Eigen::Map<const Eigen::Vector3d>(m_->body_pos + 3 * b);
    l.rot = QuatToMatrix(m_->body_quat + 4 * b);
    if (m_->body_jntnum[b] > 1) fail("a body with several joints");
    if (m_->body_jntnum[b] == 1) {
      const int j = m_->body_jntadr[b];
      const auto it = std::find(joints.begin(), joints.end(), j);
      if (it == joints.end() || m_->jnt_type[j] != mjJNT_HINGE)
        fail("a joint that is not the arm's");
      l.joint = static_cast<int>(it - joints.begin());
      l.axis = Eigen::Map<const Eigen::Vector3d>(m_->jnt_axis + 3 * j).normalized();
      l.anchor = Eigen::Map<const Eigen::Vector3d>(m_->jnt_pos + 3 * j);
      l.qpos0 = m_->qpos0[m_->jnt_qposadr[j]];
      ++found;
    }
    a->chain.push_back(l);
  }
  if (found != 7) fail("not all 7 arm joints lie between the arm's root and the tool site");
  const int parent = m_->body_parentid[first];
  a->root_pos = Eigen::Map<const Eigen::Vector3d>(d_->xpos + 3 * parent);
  a->root_rot = QuatToMatrix(d_->xquat + 4 * parent);
  a->site_pos = Eigen::Map<const Eigen::Vector3d>(m_->site_pos + 3 * a->site);
  a->site_rot = QuatToMatrix(m_->site_quat + 4 * a->site);
  // The site's offset from the first anchor is a sum of rotated link offsets: bounded by the sum
  // of their lengths (each joint's rotation about its anchor moves the body origin by at most
  // twice the anchor's offset).
  ChainPose fk;
  ChainFk(a->chain, a->root_rot, a->root_pos, a->site_rot, a->site_pos,
          Eigen::Matrix<double, 7, 1>::Zero(), &fk);
  a->shoulder = fk.anchors.col(0);
  a->reach_m = a->chain[0].anchor.norm() + a->site_pos.norm();
  for (std::size_t k = 1; k < a->chain.size(); ++k) {
    a->reach_m += a->chain[k].pos.norm() + 2.0 * a->chain[k].anchor.norm();
  }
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
  if (q_seed.size() != 7)
    throw std::invalid_argument("MujocoKinematics: q_seed must have 7 joints");
  const IkParams& p = params_;
  const Eigen::Map<const Eigen::Matrix<double, 7, 1>> lower(a.limits.lower.data());
  const Eigen::Map<const Eigen::Matrix<double, 7, 1>> upper(a.limits.upper.data());
  robot::IkResult best;
  Eigen::Matrix<double, 7, 1> best_q;
  double best_cost = 1e300;
  Rng rng(p.seed);
  ChainPose fk;
  const Eigen::Matrix3d R_target = X_BT.linear();
  const Eigen::Vector3d p_target = X_BT.translation();
  const double lambda2 = p.damping * p.damping;
  if ((p_target - a.shoulder).norm() > a.reach_m + p.position_tol_m) {
    // Out of the arm's reach: no joint values can get there; the clamped seed is the attempt.
    for (int i = 0; i < 7; ++i) best_q[i] = std::clamp(q_seed[i], lower[i], upper[i]);
    ChainFk(a.chain, a.root_rot, a.root_pos, a.site_rot, a.site_pos, best_q, &fk);
    best.q = best_q;
    best.position_error_m = (p_target - fk.p).norm();
    best.orientation_error_rad = std::abs(Eigen::AngleAxisd(R_target * fk.R.transpose()).angle());
    return best;
  }
  for (int start = 0; start <= p.restarts; ++start) {
    Eigen::Matrix<double, 7, 1> q;
    for (int i = 0; i < 7; ++i)
      q[i] =
          start == 0 ? std::clamp(q_seed[i], lower[i], upper[i]) : rng.Uniform(lower[i], upper[i]);
    double prev = 1e300;
    int stall = 0;
    for (int it = 0; it < p.max_iterations; ++it) {
      ++best.iterations;
      ChainFk(a.chain, a.root_rot, a.root_pos, a.site_rot, a.site_pos, q, &fk);
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = p_target - fk.p;
      const Eigen::AngleAxisd aa(R_target * fk.R.transpose());
      e.tail<3>() = aa.angle() * aa.axis();
      const double ep = e.head<3>().norm(), er = std::abs(aa.angle());
      const double cost = ep + 0.1 * er;
      const bool converged = ep < p.position_tol_m && er < p.orientation_tol_rad;
      if (cost < best_cost || converged) {
        best_cost = cost;
        best_q = q;
        best.position_error_m = ep;
        best.orientation_error_rad = er;
      }
      if (converged) {
        best.reachable = true;
        best.q = best_q;
        return best;
      }
      stall = cost > 0.98 * prev ? stall + 1 : 0;
      if (stall >= 6) break;
      prev = cost;
      Eigen::Matrix<double, 6, 7> J;
      for (int c = 0; c < 7; ++c) {
        J.block<3, 1>(0, c) = fk.axes.col(c).cross(fk.p - fk.anchors.col(c));
        J.block<3, 1>(3, c) = fk.axes.col(c);
      }
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::Matrix<double, 7, 1> dq = J.transpose() * A.ldlt().solve(e);
      const double maxstep = dq.cwiseAbs().maxCoeff();
      if (maxstep > 0.25) dq *= 0.25 / maxstep;
      q = (q + dq).cwiseMax(lower).cwiseMin(upper);
    }
  }
  best.q = best_q;
  return best;
}

}  // namespace pushgrasp::sim
