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
  std::vector<int> qpos, dof, jnt;
  int site = -1;
  robot::JointLimits limits;
  // The bodies the arm's joints move (the arm and what it carries), in index order.
  std::vector<int> moving;
  // The first joint's anchor in B and an upper bound of the tool site's distance from it.
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  double reach_m = 0.0;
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

double Norm3(const mjtNum* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Body i's pose from its parent's and its hinge joints, the arithmetic of mj_kinematics (the same
// mju_ calls in the same order, so the same bits), then its inertial frame.
void BodyPose(const mjModel* m, mjData* d, int i) {
  mjtNum xpos[3], xquat[4], qloc[4], vec[3];
  const int pid = m->body_parentid[i];
  mju_rotVecMat(xpos, m->body_pos + 3 * i, d->xmat + 9 * pid);
  mju_addTo3(xpos, d->xpos + 3 * pid);
  mju_mulQuat(xquat, d->xquat + 4 * pid, m->body_quat + 4 * i);
  for (int j = m->body_jntadr[i]; j < m->body_jntadr[i] + m->body_jntnum[i]; ++j) {
    const int qadr = m->jnt_qposadr[j];
    mju_rotVecQuat(d->xaxis + 3 * j, m->jnt_axis + 3 * j, xquat);
    mju_rotVecQuat(d->xanchor + 3 * j, m->jnt_pos + 3 * j, xquat);
    mju_addTo3(d->xanchor + 3 * j, xpos);
    mju_axisAngle2Quat(qloc, m->jnt_axis + 3 * j, d->qpos[qadr] - m->qpos0[qadr]);
    mju_mulQuat(xquat, xquat, qloc);
    mju_rotVecQuat(vec, m->jnt_pos + 3 * j, xquat);
    mju_sub3(xpos, d->xanchor + 3 * j, vec);
  }
  mju_normalize4(xquat);
  mju_copy4(d->xquat + 4 * i, xquat);
  mju_copy3(d->xpos + 3 * i, xpos);
  mju_quat2Mat(d->xmat + 9 * i, xquat);
  mj_local2Global(d, d->xipos + 3 * i, d->ximat + 9 * i, m->body_ipos + 3 * i,
                  m->body_iquat + 4 * i, i, m->body_sameframe[i]);
}
}  // namespace

MujocoKinematics::MujocoKinematics(const mjModel* m, const IkParams& params)
    : m_(m), d_(mj_makeData(m)), params_(params) {
  params_.Validate();
  for (const char* b : RobotNames::kBaseJoints) d_->qpos[m->jnt_qposadr[Id(m, mjOBJ_JOINT, b)]] = 0;
  mj_kinematics(m_, d_);
  for (int s = 0; s < 2; ++s) {
    const char c = s == 0 ? 'l' : 'r';
    auto a = std::make_unique<ArmIndex>();
    const auto names = RobotNames::ArmJoints(c);
    a->limits.lower.resize(7);
    a->limits.upper.resize(7);
    for (int i = 0; i < 7; ++i) {
      const int j = Id(m, mjOBJ_JOINT, names[static_cast<std::size_t>(i)]);
      a->jnt.push_back(j);
      a->qpos.push_back(m->jnt_qposadr[j]);
      a->dof.push_back(m->jnt_dofadr[j]);
      a->limits.lower[i] = m->jnt_range[2 * j];
      a->limits.upper[i] = m->jnt_range[2 * j + 1];
    }
    a->site = Id(m, mjOBJ_SITE, std::string(1, c) + "_tool");
    BuildArm(a.get());
    arms_[s] = std::move(a);
  }
  camera_site_ = Id(m, mjOBJ_SITE, RobotNames::kCameraSite);
  for (int i = 0; i < 2; ++i)
    head_qpos_[i] = m->jnt_qposadr[Id(m, mjOBJ_JOINT, RobotNames::kHeadJoints[i])];
}

void MujocoKinematics::BuildArm(ArmIndex* a) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("MujocoKinematics: the arm is not a hinge chain: " + what);
  };
  const int first = m_->jnt_bodyid[a->jnt[0]];
  root_ = m_->body_rootid[first];
  // Every body below the arm's first body moves with it; only hinges below it.
  for (int b = first; b < m_->nbody; ++b) {
    int up = b;
    while (up > first) up = m_->body_parentid[up];
    if (up != first) continue;
    for (int j = m_->body_jntadr[b]; j < m_->body_jntadr[b] + m_->body_jntnum[b]; ++j) {
      if (m_->jnt_type[j] != mjJNT_HINGE) fail("a joint below the arm that is not a hinge");
    }
    a->moving.push_back(b);
  }
  // The site's body must be below the first arm body, and the arm's 7 joints on its way up.
  std::vector<int> chain;
  for (int b = m_->site_bodyid[a->site]; b != first; b = m_->body_parentid[b]) {
    if (b <= 0) fail("the tool site is not below the first arm joint");
    chain.push_back(b);
  }
  int found = 0;
  for (const int b : chain) {
    for (int j = m_->body_jntadr[b]; j < m_->body_jntadr[b] + m_->body_jntnum[b]; ++j) {
      found += std::count(a->jnt.begin(), a->jnt.end(), j) > 0;
    }
  }
  if (found != 6 || m_->body_jntnum[first] != 1 || m_->body_jntadr[first] != a->jnt[0]) {
    fail("the 7 arm joints are not the joints between the arm's root and the tool site");
  }
  // The site's offset from the first anchor is a sum of rotated link offsets, bounded by the sum
  // of their lengths (each joint's rotation about its anchor moves the body origin by at most
  // twice the anchor's offset).
  a->shoulder = Eigen::Map<const Eigen::Vector3d>(d_->xanchor + 3 * a->jnt[0]);
  a->reach_m = Norm3(m_->jnt_pos + 3 * a->jnt[0]) + Norm3(m_->site_pos + 3 * a->site);
  for (const int b : chain) {
    a->reach_m += Norm3(m_->body_pos + 3 * b);
    for (int j = m_->body_jntadr[b]; j < m_->body_jntadr[b] + m_->body_jntnum[b]; ++j) {
      a->reach_m += 2.0 * Norm3(m_->jnt_pos + 3 * j);
    }
  }
  robot_bodies_.clear();
  for (int b = m_->nbody - 1; b > 0; --b) {
    if (m_->body_rootid[b] == root_) robot_bodies_.push_back(b);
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

void MujocoKinematics::ArmPoseAndJacobian(const ArmIndex& a, const Eigen::VectorXd& q,
                                          Eigen::Isometry3d* X_BT,
                                          Eigen::Matrix<double, 6, 7>* J) const {
  const mjModel* m = m_;
  mjData* d = d_;
  for (int i = 0; i < 7; ++i) d->qpos[a.qpos[static_cast<std::size_t>(i)]] = q[i];
  for (const int b : a.moving) BodyPose(m, d, b);
  const int s = a.site;
  mj_local2Global(d, d->site_xpos + 3 * s, d->site_xmat + 9 * s, m->site_pos + 3 * s,
                  m->site_quat + 4 * s, m->site_bodyid[s], m->site_sameframe[s]);
  *X_BT = SitePose(s);
  // The robot's centre of mass as mj_comPos accumulates it (backward over the bodies, children
  // into parents before the body's own mass, then normalised); only the robot's subtree.
  mjtNum* com = d->subtree_com;
  for (const int b : robot_bodies_) mju_zero3(com + 3 * b);
  mju_zero3(com + 3 * root_);
  std::vector<mjtNum>& mass = com_mass_;
  mass.assign(static_cast<std::size_t>(m->nbody), 0.0);
  for (const int b : robot_bodies_) {
    mju_addToScl3(com + 3 * b, d->xipos + 3 * b, m->body_mass[b]);
    mass[b] += m->body_mass[b];
    if (b != root_) {
      const int p = m->body_parentid[b];
      mju_addTo3(com + 3 * p, com + 3 * b);
      mass[p] += mass[b];
    }
    if (mass[b] < mjMINVAL) {
      mju_copy3(com + 3 * b, d->xipos + 3 * b);
    } else {
      mju_scl3(com + 3 * b, com + 3 * b, 1.0 / mass[b]);
    }
  }
  // mj_jacSite's columns of the arm's hinges: cdof = (axis, axis x (com - anchor)), then
  // rotation part axis, translation part cdof_lin + cdof_rot x (site - com).
  mjtNum offset[3], cdof_lin[3], tmp[3], point_offset[3];
  mju_sub3(point_offset, d->site_xpos + 3 * s, com + 3 * root_);
  for (int c = 0; c < 7; ++c) {
    const int j = a.jnt[static_cast<std::size_t>(c)];
    const mjtNum* axis = d->xaxis + 3 * j;
    mju_sub3(offset, com + 3 * root_, d->xanchor + 3 * j);
    mju_cross(cdof_lin, axis, offset);
    mju_cross(tmp, axis, point_offset);
    for (int r = 0; r < 3; ++r) {
      (*J)(r, c) = cdof_lin[r] + tmp[r];
      (*J)(3 + r, c) = axis[r];
    }
  }
}

void MujocoKinematics::ToolPoseAndJacobian(robot::ArmSide side, const Eigen::VectorXd& q,
                                           Eigen::Isometry3d* X_BT,
                                           Eigen::Matrix<double, 6, 7>* J) const {
  const ArmIndex& a = *arms_[side == robot::ArmSide::kLeft ? 0 : 1];
  if (q.size() != 7) throw std::invalid_argument("MujocoKinematics: q must have 7 joints");
  mj_kinematics(m_, d_);
  ArmPoseAndJacobian(a, q, X_BT, J);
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
  robot::IkResult best;
  double best_cost = 1e300;
  Rng rng(p.seed);
  Eigen::Matrix<double, 6, 7> J;
  // d_ holds the poses of every body at its qpos (each public call leaves it so: mj_kinematics, or
  // ArmPoseAndJacobian for the bodies an arm moves), so only the arm's bodies are recomputed.
  if ((X_BT.translation() - a.shoulder).norm() > a.reach_m + p.position_tol_m) {
    // Out of the arm's reach: no joint values can get there; the clamped seed is the attempt.
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::clamp(q_seed[i], a.limits.lower[i], a.limits.upper[i]);
    Eigen::Isometry3d X;
    ArmPoseAndJacobian(a, q, &X, &J);
    best.q = q;
    best.position_error_m = (X_BT.translation() - X.translation()).norm();
    best.orientation_error_rad =
        std::abs(Eigen::AngleAxisd(X_BT.linear() * X.linear().transpose()).angle());
    return best;
  }
  for (int start = 0; start <= p.restarts; ++start) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i)
      q[i] = start == 0 ? std::clamp(q_seed[i], a.limits.lower[i], a.limits.upper[i])
                        : rng.Uniform(a.limits.lower[i], a.limits.upper[i]);
    double prev = 1e300;
    int stall = 0;
    for (int it = 0; it < p.max_iterations; ++it) {
      ++best.iterations;
      Eigen::Isometry3d X;
      ArmPoseAndJacobian(a, q, &X, &J);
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
