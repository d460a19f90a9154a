#include "pushgrasp/sim/sim_robot.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pushgrasp/core/random.h"
#include "pushgrasp/robot/skills.h"

namespace pushgrasp::sim {
namespace {

using robot::ArmSide;

// The tool point passes this high above the bin's rim: a stone held at the tool point hangs up to
// half the hand's opening below it (3 cm clearance let stones catch the rim and fall beside it).
constexpr double kCarryAboveRim = 0.08;

// Where the hand releases a stone, in the base frame B: above the back bin's centre.
Eigen::Vector3d DropPoint_B(const RobotModelParams& c) {
  return {c.container_x_m, c.container_y_m,
          c.container_floor_z_m + c.container_depth_m + kCarryAboveRim};
}

int Id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw std::invalid_argument("SimRobot: the world has no robot element '" + name + "'");
  return id;
}

int Steps(const mjModel* m, double dt) {
  return std::max(1, static_cast<int>(std::lround(dt / m->opt.timestep)));
}

Eigen::Isometry3d SitePose(const mjData* d, int site) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = d->site_xpos[3 * site + r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d->site_xmat[9 * site + 3 * r + c];
  }
  return X;
}

// Tool pointing down (z_T = -z_B) at p_B with x_T along x_B_dir.
Eigen::Isometry3d DownPose(const Eigen::Vector3d& p, const Eigen::Vector3d& x) {
  return robot::RodPose(p, x);
}

// The head's pan axis (x, y) and tilt-axis height in B (robot_model.cc).
constexpr double kPanX = 0.1, kTiltZ = 1.6;

// The fault streams (faults.h): one per class and side, mixed from the robot's and the faults'
// seeds.
enum FaultStream : std::uint64_t {
  kDepthStream = 1,
  kFtStream = 2,  // + side (0 left, 1 right)
  kSlipStream = 4,
  kServoStream = 5,  // + side
  kBaseStream = 7,
};

std::uint64_t FaultSeed(const SimRobotParams& p, std::uint64_t stream) {
  return DeriveSeed(DeriveSeed(p.seed, DeriveSeed(p.faults.seed, 0xfa017)), stream);
}

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// `trajectory` (from q0 at time 0) whose setpoint stops at fraction `f` of its duration and holds
// there until the end.
robot::JointTrajectory FreezeAt(const robot::JointTrajectory& trajectory, const Eigen::VectorXd& q0,
                                double f) {
  const double end = trajectory.t_s.back(), tc = f * end;
  if (!(tc < end)) return trajectory;
  robot::JointTrajectory out;
  Eigen::VectorXd prev = q0;
  double t_prev = 0.0;
  for (std::size_t i = 0; i < trajectory.t_s.size(); ++i) {
    const double t = trajectory.t_s[i];
    if (t < tc) {
      out.t_s.push_back(t), out.q.push_back(trajectory.q[i]);
      prev = trajectory.q[i], t_prev = t;
      continue;
    }
    const double s = t > t_prev ? (tc - t_prev) / (t - t_prev) : 1.0;
    const Eigen::VectorXd qc = prev + s * (trajectory.q[i] - prev);
    if (tc > t_prev) out.t_s.push_back(tc), out.q.push_back(qc);
    out.t_s.push_back(end), out.q.push_back(out.q.empty() ? q0 : out.q.back());
    break;
  }
  return out;
}

}  // namespace

void SimRobotParams::Validate() const {
  model.Validate();
  ik.Validate();
  auto req = [](bool ok, const char* f) {
    if (!ok) throw std::invalid_argument(std::string("SimRobotParams.") + f + ": out of range");
  };
  req(ft_bias_N >= 0, "ft_bias_N");
  req(ft_bias_Nm >= 0, "ft_bias_Nm");
  req(ft_noise_N >= 0, "ft_noise_N");
  req(ft_noise_Nm >= 0, "ft_noise_Nm");
  req(odometry_drift >= 0, "odometry_drift");
  req(odometry_yaw_drift >= 0, "odometry_yaw_drift");
  req(base_speed_mps > 0, "base_speed_mps");
  req(base_yaw_speed_radps > 0, "base_yaw_speed_radps");
  req(base_tolerance_m > 0, "base_tolerance_m");
  req(noslip_iterations >= 0, "noslip_iterations");
  faults.Validate();
}

class SimRobot::ArmImpl final : public robot::Arm {
 public:
  ArmImpl(SimRobot& r, char side)
      : r_(r), side_(side), fault_rng_(FaultSeed(r.params_, kServoStream + (side == 'l' ? 0 : 1))) {
    const mjModel* m = r.sim_.model();
    for (const auto& j : RobotNames::ArmJoints(side)) {
      qpos_.push_back(m->jnt_qposadr[Id(m, mjOBJ_JOINT, j)]);
      dof_.push_back(m->jnt_dofadr[Id(m, mjOBJ_JOINT, j)]);
      act_.push_back(Id(m, mjOBJ_ACTUATOR, j));
    }
    limits_ = r.kinematics_->Limits(side == 'l' ? ArmSide::kLeft : ArmSide::kRight);
  }
  int num_joints() const override { return 7; }
  Eigen::VectorXd JointPositions() const override {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = r_.sim_.data()->qpos[qpos_[static_cast<std::size_t>(i)]];
    return q;
  }
  void SetTarget(const Eigen::VectorXd& q) {
    if (q.size() != 7) throw std::invalid_argument("SimRobot arm: q must have 7 joints");
    for (int i = 0; i < 7; ++i)
      r_.sim_.data()->ctrl[act_[static_cast<std::size_t>(i)]] =
          std::clamp(q[i], limits_.lower[i], limits_.upper[i]);
  }
  void Servo(const Eigen::VectorXd& q, double dt_s) override {
    if (!(dt_s > 0)) throw std::invalid_argument("SimRobot arm: dt_s must be > 0");
    SetTarget(q);
    r_.Step(Steps(r_.sim_.model(), dt_s));
  }
  void FollowJointTrajectory(const robot::JointTrajectory& trajectory, double tick_s) override {
    const ServoTimeoutFaults& f = r_.params_.faults.servo_timeout;
    if (f.probability > 0 && !trajectory.t_s.empty() && fault_rng_.Uniform() < f.probability) {
      const double frac = fault_rng_.Uniform(f.min_fraction, f.max_fraction);
      r_.ReportFault("servo_timeout",
                     std::string(side_ == 'l' ? "left" : "right") +
                         Format(" arm: the setpoint stops at %.2f of a %.2f s joint-space move",
                                frac, trajectory.t_s.back()));
      robot::Arm::FollowJointTrajectory(FreezeAt(trajectory, JointPositions(), frac), tick_s);
      return;
    }
    robot::Arm::FollowJointTrajectory(trajectory, tick_s);
  }
  std::vector<int> qpos_, dof_, act_;

 private:
  SimRobot& r_;
  char side_;
  Rng fault_rng_;
  robot::JointLimits limits_;
};

class SimRobot::HandImpl final : public robot::Hand {
 public:
  explicit HandImpl(SimRobot& r) : r_(r) {
    const mjModel* m = r.sim_.model();
    act_ = Id(m, mjOBJ_ACTUATOR, "grip");
    empty_sum_ = 0.0;
    for (const auto& j : RobotNames::FingerJoints()) {
      const int id = Id(m, mjOBJ_JOINT, j);
      qpos_.push_back(m->jnt_qposadr[id]);
      empty_sum_ += m->jnt_range[2 * id + 1];
      open_sum_ += m->qpos_spring[m->jnt_qposadr[id]];
    }
  }
  void CommandClosure(double c) override {
    closure_ = std::clamp(c, 0.0, 1.0);
    Actuate(closure_);
  }
  /// Sets the actuator for closure c without changing the command (the slip fault).
  void Actuate(double c) {
    // Closed: past the joints' upper limits so the tendon servo saturates at its force limit.
    r_.sim_.data()->ctrl[act_] = open_sum_ + c * (empty_sum_ + 1.0 - open_sum_);
  }
  double commanded() const { return closure_; }
  Eigen::VectorXd FingerAngles() const override {
    Eigen::VectorXd a(static_cast<Eigen::Index>(qpos_.size()));
    for (std::size_t i = 0; i < qpos_.size(); ++i)
      a[static_cast<Eigen::Index>(i)] = r_.sim_.data()->qpos[qpos_[i]];
    return a;
  }
  void Wait(double duration_s) override {
    if (duration_s > 0) r_.Step(Steps(r_.sim_.model(), duration_s));
  }
  double EmptyClosedAngleSum() const override { return empty_sum_; }
  std::vector<int> qpos_;

 private:
  SimRobot& r_;
  int act_ = -1;
  double empty_sum_ = 0.0, open_sum_ = 0.0;
  double closure_ = 0.0;
};

class SimRobot::FtImpl final : public robot::ForceTorqueSensor {
 public:
  FtImpl(SimRobot& r, char side, std::uint64_t seed)
      : r_(r),
        rng_(seed),
        side_(side),
        fault_rng_(FaultSeed(r.params_, kFtStream + (side == 'l' ? 0 : 1))) {
    const mjModel* m = r.sim_.model();
    const std::string p(1, side);
    force_adr_ = m->sensor_adr[Id(m, mjOBJ_SENSOR, p + "_force")];
    torque_adr_ = m->sensor_adr[Id(m, mjOBJ_SENSOR, p + "_torque")];
    for (int i = 0; i < 3; ++i) {
      bias_.force_N[i] = r.params_.ft_bias_N * rng_.Normal();
      bias_.torque_Nm[i] = r.params_.ft_bias_Nm * rng_.Normal();
    }
  }
  robot::Wrench Read() const override {
    const mjData* d = r_.sim_.data();
    robot::Wrench w;
    for (int i = 0; i < 3; ++i) {
      // MuJoCo reports what the parent exerts on the tool; the interface wants the reverse.
      w.force_N[i] =
          -d->sensordata[force_adr_ + i] + bias_.force_N[i] + r_.params_.ft_noise_N * rng_.Normal();
      w.torque_Nm[i] = -d->sensordata[torque_adr_ + i] + bias_.torque_Nm[i] +
                       r_.params_.ft_noise_Nm * rng_.Normal();
    }
    AddFaults(&w);
    return w;
  }

 private:
  void AddFaults(robot::Wrench* w) const {
    const FtFaults& f = r_.params_.faults.ft;
    const std::string name = side_ == 'l' ? "left" : "right";
    if (f.bias_walk_N_per_sqrt_s > 0) {
      const double t = r_.sim_.time();
      if (last_read_s_ < 0) {
        r_.ReportFault("ft_bias_walk",
                       name + Format(" wrist: the force bias walks by %.3g N/sqrt(s) from now",
                                     f.bias_walk_N_per_sqrt_s));
      } else if (t > last_read_s_) {
        for (int i = 0; i < 3; ++i) {
          walk_N_[i] +=
              f.bias_walk_N_per_sqrt_s * std::sqrt(t - last_read_s_) * fault_rng_.Normal();
        }
      }
      last_read_s_ = t;
      w->force_N += walk_N_;
    }
    if (f.spike_probability > 0 && f.spike_N > 0 && fault_rng_.Uniform() < f.spike_probability) {
      Eigen::Vector3d dir(fault_rng_.Normal(), fault_rng_.Normal(), fault_rng_.Normal());
      if (dir.norm() < 1e-9) dir = Eigen::Vector3d::UnitZ();
      w->force_N += f.spike_N * dir.normalized();
      r_.ReportFault("ft_spike", name + Format(" wrist: one read off by %.1f N (bias walk %.2f N)",
                                               f.spike_N, walk_N_.norm()));
    }
  }

  SimRobot& r_;
  mutable Rng rng_;
  char side_;
  mutable Rng fault_rng_;
  mutable double last_read_s_ = -1.0;
  mutable Eigen::Vector3d walk_N_ = Eigen::Vector3d::Zero();
  int force_adr_ = 0, torque_adr_ = 0;
  robot::Wrench bias_;
};

class SimRobot::ClockImpl final : public robot::Clock {
 public:
  explicit ClockImpl(SimRobot& r) : r_(r) {}
  double Now() const override { return r_.sim_.time(); }
  void Wait(double duration_s) override {
    if (duration_s > 0) r_.Step(Steps(r_.sim_.model(), duration_s));
  }

 private:
  SimRobot& r_;
};

class SimRobot::BaseImpl final : public robot::MobileBase {
 public:
  BaseImpl(SimRobot& r, std::uint64_t seed)
      : r_(r), rng_(seed), fault_rng_(FaultSeed(r.params_, kBaseStream)) {
    const mjModel* m = r.sim_.model();
    for (int i = 0; i < 3; ++i) {
      qpos_[i] = m->jnt_qposadr[Id(m, mjOBJ_JOINT, RobotNames::kBaseJoints[i])];
      act_[i] = Id(m, mjOBJ_ACTUATOR, RobotNames::kBaseJoints[i]);
    }
  }
  robot::Pose2d True() const {
    const mjData* d = r_.sim_.data();
    return {d->qpos[qpos_[0]], d->qpos[qpos_[1]], d->qpos[qpos_[2]]};
  }
  robot::Pose2d Odometry() const override {
    const robot::Pose2d t = True();
    return {t.x_m + err_.x_m, t.y_m + err_.y_m, t.yaw_rad + err_.yaw_rad};
  }
  bool MoveTo(const robot::Pose2d& target) override {
    mjData* d = r_.sim_.data();
    const robot::Pose2d start = True();
    double goal[3] = {target.x_m - err_.x_m, target.y_m - err_.y_m, target.yaw_rad - err_.yaw_rad};
    const BaseShortFaults& f = r_.params_.faults.base_short;
    double fraction = 1.0;
    if (f.probability > 0 && fault_rng_.Uniform() < f.probability) {
      fraction = fault_rng_.Uniform(f.min_fraction, f.max_fraction);
      goal[0] = start.x_m + fraction * (goal[0] - start.x_m);
      goal[1] = start.y_m + fraction * (goal[1] - start.y_m);
      goal[2] = start.yaw_rad + fraction * (goal[2] - start.yaw_rad);
      r_.ReportFault("base_short", Format("the base stops after %.2f of a %.3f m move", fraction,
                                          std::hypot(target.x_m - err_.x_m - start.x_m,
                                                     target.y_m - err_.y_m - start.y_m)));
    }
    const double dist = std::hypot(goal[0] - start.x_m, goal[1] - start.y_m);
    const double turn = std::abs(goal[2] - start.yaw_rad);
    const double tick = 0.01;
    const double duration_s =
        std::max(dist / r_.params_.base_speed_mps, turn / r_.params_.base_yaw_speed_radps);
    const int n = std::max(1, static_cast<int>(std::ceil(duration_s / tick)));
    const double s0[3] = {start.x_m, start.y_m, start.yaw_rad};
    for (int k = 1; k <= n; ++k) {
      const double s = 0.5 * (1.0 - std::cos(M_PI * k / n));
      for (int i = 0; i < 3; ++i) d->ctrl[act_[i]] = s0[i] + s * (goal[i] - s0[i]);
      r_.Step(Steps(r_.sim_.model(), tick));
    }
    bool ok = false;
    for (int k = 0; k < 100 && !ok; ++k) {
      r_.Step(Steps(r_.sim_.model(), tick));
      const robot::Pose2d t = True();
      ok = std::hypot(t.x_m - goal[0], t.y_m - goal[1]) < r_.params_.base_tolerance_m &&
           std::abs(t.yaw_rad - goal[2]) < 0.02;
    }
    const robot::Pose2d end = True();
    const double travelled = std::hypot(end.x_m - start.x_m, end.y_m - start.y_m) + 0.3 * turn;
    const OdometryFaults& o = r_.params_.faults.odometry;
    const double drift = r_.params_.odometry_drift + o.drift_per_m;
    const double yaw_drift = r_.params_.odometry_yaw_drift + o.yaw_drift_rad_per_m;
    err_.x_m += drift * travelled * rng_.Normal();
    err_.y_m += drift * travelled * rng_.Normal();
    err_.yaw_rad += yaw_drift * travelled * rng_.Normal();
    if ((o.drift_per_m > 0 || o.yaw_drift_rad_per_m > 0) && travelled > 0) {
      r_.ReportFault("odometry_drift",
                     Format("odometry error now %.4f m, %.4f rad after %.3f m travelled",
                            std::hypot(err_.x_m, err_.y_m), err_.yaw_rad, travelled));
    }
    return ok && fraction == 1.0;
  }

 private:
  SimRobot& r_;
  Rng rng_;
  Rng fault_rng_;
  int qpos_[3] = {}, act_[3] = {};
  robot::Pose2d err_{0, 0, 0};
};

class SimRobot::HeadImpl final : public robot::Head {
 public:
  explicit HeadImpl(SimRobot& r) : r_(r) {
    const mjModel* m = r.sim_.model();
    for (int i = 0; i < 2; ++i) {
      const int j = Id(m, mjOBJ_JOINT, RobotNames::kHeadJoints[i]);
      act_[i] = Id(m, mjOBJ_ACTUATOR, RobotNames::kHeadJoints[i]);
      lo_[i] = m->jnt_range[2 * j];
      hi_[i] = m->jnt_range[2 * j + 1];
    }
  }
  bool Command(const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d p = r_.base_->Odometry().ToIsometry().inverse() * p_W;
    const double pan = std::atan2(p.y(), p.x() - kPanX);
    const double tilt = std::atan2(kTiltZ - p.z(), std::hypot(p.y(), p.x() - kPanX));
    const double want[2] = {pan, tilt};
    bool ok = true;
    for (int i = 0; i < 2; ++i) {
      ok = ok && want[i] >= lo_[i] && want[i] <= hi_[i];
      r_.sim_.data()->ctrl[act_[i]] = std::clamp(want[i], lo_[i], hi_[i]);
    }
    return ok;
  }
  bool LookAt(const Eigen::Vector3d& p_W) override {
    const bool ok = Command(p_W);
    r_.Step(Steps(r_.sim_.model(), 0.6));
    return ok;
  }

 private:
  SimRobot& r_;
  int act_[2] = {};
  double lo_[2] = {}, hi_[2] = {};
};

class SimRobot::CameraImpl final : public robot::DepthCamera {
 public:
  CameraImpl(SimRobot& r, std::uint64_t seed)
      : r_(r), fault_rng_(FaultSeed(r.params_, kDepthStream)), seed_(seed) {
    site_ = Id(r.sim_.model(), mjOBJ_SITE, RobotNames::kCameraSite);
  }
  robot::CameraFrame Capture() override {
    const double cpu0 = ProcessCpuSeconds();
    Simulation& sim = r_.sim_;
    mj_kinematics(sim.model(), sim.data());
    const Eigen::Isometry3d X_WC_true = SitePose(sim.data(), site_);
    if (!camera_)
      camera_ = std::make_unique<SimCamera>(sim, CameraPreset(r_.params_.camera), X_WC_true);
    camera_->set_pose(X_WC_true);
    SimFrame f = camera_->Capture(sim, DeriveSeed(seed_, count_++));
    robot::CameraFrame out;
    out.intrinsics = f.intrinsics;
    out.depth = f.depth;
    out.time_s = f.time_s;
    const Eigen::Isometry3d X_WB_true = r_.base_->True().ToIsometry();
    out.X_WC = r_.base_->Odometry().ToIsometry() * X_WB_true.inverse() * X_WC_true;
    r_.last_frame_ = std::move(f);
    const DepthDropoutFaults& d = r_.params_.faults.depth_dropout;
    if (d.probability > 0) {
      if (burst_left_ == 0 && fault_rng_.Uniform() < d.probability) {
        burst_ =
            1 + static_cast<int>(fault_rng_.Index(static_cast<std::uint64_t>(d.max_burst_frames)));
        burst_left_ = burst_;
      }
      if (burst_left_ > 0) {
        std::fill(out.depth.depth_m.begin(), out.depth.depth_m.end(), 0.0f);
        r_.ReportFault("depth_dropout", Format("frame %.0f of a burst of %.0f without depth",
                                               burst_ - burst_left_ + 1, burst_));
        --burst_left_;
      }
    }
    ++r_.capture_stats_.frames;
    r_.capture_stats_.cpu_s += ProcessCpuSeconds() - cpu0;
    return out;
  }

 private:
  SimRobot& r_;
  Rng fault_rng_{1};
  int burst_ = 0, burst_left_ = 0;
  std::uint64_t seed_;
  std::uint64_t count_ = 0;
  int site_ = -1;
  std::unique_ptr<SimCamera> camera_;
};

// The slip fault: watches for a stone raised kLiftedAbove above the gravel while the hand is
// commanded closed (once per closing), and with the configured chance opens the hand for open_s
// after a random delay, then restores the command.
class SimRobot::SlipInjector {
 public:
  static constexpr double kLiftedAbove = 0.15;  // m above the gravel's mean top

  explicit SlipInjector(SimRobot& r) : r_(r), rng_(FaultSeed(r.params_, kSlipStream)) {
    const mjModel* m = r.sim_.model();
    for (const auto& stone : r.sim_.spec().stones) {
      const int b = mj_name2id(m, mjOBJ_BODY, stone.name.c_str());
      if (b >= 0) stone_bodies_.push_back(b);
    }
    lifted_z_ = r.sim_.spec().params.bed.surface_z_m + kLiftedAbove;
  }

  void AfterStep() {
    const SlipFaults& f = r_.params_.faults.slip;
    const double t = r_.sim_.time();
    HandImpl& hand = *r_.hand_;
    if (open_until_s_ >= 0) {
      if (t < open_until_s_) return;
      open_until_s_ = -1.0;
      hand.Actuate(hand.commanded());
    }
    const bool closed = hand.commanded() >= 0.99;
    if (!closed) {
      armed_ = true;
      slip_at_s_ = -1.0;
      return;
    }
    if (armed_ && LiftedStone() >= 0) {
      armed_ = false;
      if (rng_.Uniform() < f.probability)
        slip_at_s_ = t + rng_.Uniform(f.min_delay_s, f.max_delay_s);
    }
    if (slip_at_s_ >= 0 && t >= slip_at_s_) {
      slip_at_s_ = -1.0;
      const int b = LiftedStone();
      if (b < 0) return;  // nothing held high any more
      open_until_s_ = t + f.open_s;
      hand.Actuate(0.0);
      const char* name = mj_id2name(r_.sim_.model(), mjOBJ_BODY, b);
      r_.ReportFault(
          "slip", std::string("the grip loosens on ") + (name ? name : "a stone") +
                      Format(" at %.2f m above the gravel; the hand opens for %.2f s",
                             r_.sim_.data()->xpos[3 * b + 2] + kLiftedAbove - lifted_z_, f.open_s));
    }
  }

 private:
  int LiftedStone() const {
    const mjData* d = r_.sim_.data();
    for (const int b : stone_bodies_) {
      if (d->xpos[3 * b + 2] > lifted_z_) return b;
    }
    return -1;
  }

  SimRobot& r_;
  Rng rng_;
  std::vector<int> stone_bodies_;
  double lifted_z_ = 0.0;
  bool armed_ = true;
  double slip_at_s_ = -1.0;
  double open_until_s_ = -1.0;
};

void SimRobot::ReportFault(const std::string& fault, const std::string& detail) {
  if (fault_callback_) fault_callback_({sim_.time(), fault, detail});
}

SimRobot::SimRobot(Simulation& sim, const SimRobotParams& params) : sim_(sim), params_(params) {
  params_.Validate();
  const mjModel* m = sim.model();
  kinematics_ = std::make_unique<MujocoKinematics>(m, params_.ik);
  arms_[0] = std::make_unique<ArmImpl>(*this, 'l');
  arms_[1] = std::make_unique<ArmImpl>(*this, 'r');
  hand_ = std::make_unique<HandImpl>(*this);
  ft_[0] = std::make_unique<FtImpl>(*this, 'l', DeriveSeed(params_.seed, 0xf7001));
  ft_[1] = std::make_unique<FtImpl>(*this, 'r', DeriveSeed(params_.seed, 0xf7002));
  base_ = std::make_unique<BaseImpl>(*this, DeriveSeed(params_.seed, 0xba5e));
  head_ = std::make_unique<HeadImpl>(*this);
  camera_ = std::make_unique<CameraImpl>(*this, DeriveSeed(params_.seed, 0xca3e7a));
  clock_ = std::make_unique<ClockImpl>(*this);
  robot_.camera = camera_.get();
  robot_.head = head_.get();
  robot_.left_arm = arms_[0].get();
  robot_.right_arm = arms_[1].get();
  robot_.left_ft = ft_[0].get();
  robot_.right_ft = ft_[1].get();
  robot_.hand = hand_.get();
  robot_.base = base_.get();
  robot_.kinematics = kinematics_.get();
  robot_.clock = clock_.get();
  if (params_.faults.slip.probability > 0) slip_ = std::make_unique<SlipInjector>(*this);

  const int root = Id(m, mjOBJ_BODY, RobotNames::kRootBody);
  container_body_ = Id(m, mjOBJ_BODY, RobotNames::kContainerBody);
  for (int j = 0; j < m->nv; ++j)
    if (m->body_rootid[m->dof_bodyid[j]] == root) robot_dofs_.push_back(j);
  is_robot_geom_.resize(static_cast<std::size_t>(m->ngeom));
  is_world_static_geom_.resize(static_cast<std::size_t>(m->ngeom));
  for (int g = 0; g < m->ngeom; ++g) {
    is_robot_geom_[static_cast<std::size_t>(g)] = m->body_rootid[m->geom_bodyid[g]] == root;
    is_world_static_geom_[static_cast<std::size_t>(g)] = m->geom_bodyid[g] == 0;
  }
  for (int i = 0; i < m->npair; ++i) {
    pair_geoms_.push_back(std::minmax(m->pair_geom1[i], m->pair_geom2[i]));
  }
  UseNoslip(params_.noslip_iterations);
  SetArmPose(ArmSide::kLeft, SafePose(ArmSide::kLeft));
  SetArmPose(ArmSide::kRight, SafePose(ArmSide::kRight));
  hand_->CommandClosure(0.0);
  head_->Command(Eigen::Vector3d(sim.spec().params.bed.center_x_m, sim.spec().params.bed.center_y_m,
                                 sim.spec().params.bed.surface_z_m));
  mjData* d = sim_.data();
  const mjModel* mm = sim_.model();
  for (int i = 0; i < 2; ++i) {
    const int j = Id(mm, mjOBJ_JOINT, RobotNames::kHeadJoints[i]);
    d->qpos[mm->jnt_qposadr[j]] = d->ctrl[Id(mm, mjOBJ_ACTUATOR, RobotNames::kHeadJoints[i])];
  }
  mj_forward(mm, d);
  for (int j : robot_dofs_) d->qfrc_applied[j] = d->qfrc_bias[j];
}

void SimRobot::UseNoslip(int iterations) {
  // The only model option the robot changes: a runtime solver setting (no recompilation).
  const_cast<mjModel*>(sim_.model())->opt.noslip_iterations = iterations;
}

SimRobot::~SimRobot() = default;

void SimRobot::SetArmPose(ArmSide side, const Eigen::VectorXd& q) {
  ArmImpl& a = *arms_[side == ArmSide::kLeft ? 0 : 1];
  mjData* d = sim_.data();
  for (int i = 0; i < 7; ++i) {
    d->qpos[a.qpos_[static_cast<std::size_t>(i)]] = q[i];
    d->qvel[a.dof_[static_cast<std::size_t>(i)]] = 0.0;
  }
  a.SetTarget(q);
  mj_forward(sim_.model(), d);
}

void SimRobot::Step(int n) {
  mjData* d = sim_.data();
  const mjModel* m = sim_.model();
  for (int s = 0; s < n; ++s) {
    for (int j : robot_dofs_) d->qfrc_applied[j] = d->qfrc_bias[j];
    sim_.Step(1);
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const auto g1 = static_cast<std::size_t>(con.geom1), g2 = static_cast<std::size_t>(con.geom2);
      const bool hit = (is_robot_geom_[g1] && is_world_static_geom_[g2]) ||
                       (is_robot_geom_[g2] && is_world_static_geom_[g1]);
      if (hit && -con.dist > max_penetration_m_ &&
          std::find(pair_geoms_.begin(), pair_geoms_.end(),
                    std::pair<int, int>(std::minmax(con.geom1, con.geom2))) == pair_geoms_.end()) {
        max_penetration_m_ = -con.dist;
        const int w = static_cast<int>(is_world_static_geom_[g1] ? g1 : g2);
        const char* name = mj_id2name(m, mjOBJ_GEOM, w);
        max_penetration_geom_ = name ? name : "geom " + std::to_string(w);
      }
    }
    if (slip_) slip_->AfterStep();
    if (callback_) callback_(sim_);
  }
}

Eigen::VectorXd SimRobot::SafePose(ArmSide) const {
  Eigen::VectorXd q(7);
  q << 0.0, -1.7, 0.0, -2.4, 0.0, 0.0, 0.0;
  return q;
}

Eigen::VectorXd SimRobot::ReadyPose(ArmSide side) const {
  const bool left = side == ArmSide::kLeft;
  const Eigen::Isometry3d X = DownPose(Eigen::Vector3d(0.55, left ? 0.25 : -0.25, 1.05),
                                       left ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  Eigen::VectorXd seed(7);
  seed << 0.0, -0.5, 0.0, 2.0, 0.0, 0.5, 0.0;
  const robot::IkResult ik = kinematics_->SolveIk(side, X, seed);
  if (!ik.reachable) throw std::logic_error("SimRobot: the ready pose is unreachable");
  return ik.q;
}

robot::SafePoseParams SimRobot::SafeMotion(ArmSide side) const {
  robot::SafePoseParams p;
  p.q_ready = ReadyPose(side);
  p.q_safe = SafePose(side);
  return p;
}

Eigen::Isometry3d SimRobot::ContainerDropPose() const {
  return base_->Odometry().ToIsometry() *
         DownPose(DropPoint_B(params_.model), Eigen::Vector3d::UnitX());
}

std::vector<Eigen::Isometry3d> SimRobot::ContainerPath() const {
  const Eigen::Isometry3d X_WB = base_->Odometry().ToIsometry();
  const Eigen::Vector3d drop_B = DropPoint_B(params_.model);
  const double z = drop_B.z();
  return {X_WB * DownPose(Eigen::Vector3d(0.45, -0.55, z), Eigen::Vector3d::UnitX()),
          X_WB * DownPose(Eigen::Vector3d(drop_B.x(), -0.5, z), Eigen::Vector3d::UnitX()),
          X_WB * DownPose(drop_B, Eigen::Vector3d::UnitX())};
}

robot::Pose2d SimRobot::TrueBasePose() const { return base_->True(); }

std::vector<int> SimRobot::StonesInContainer() const {
  const mjModel* m = sim_.model();
  const mjData* d = sim_.data();
  Eigen::Isometry3d X_WK = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X_WK.translation()[r] = d->xpos[3 * container_body_ + r];
    for (int c = 0; c < 3; ++c) X_WK.linear()(r, c) = d->xmat[9 * container_body_ + 3 * r + c];
  }
  const double a = 0.5 * params_.model.container_inner_m;
  std::vector<int> in;
  const auto& stones = sim_.spec().stones;
  for (std::size_t i = 0; i < stones.size(); ++i) {
    const int b = mj_name2id(m, mjOBJ_BODY, stones[i].name.c_str());
    if (b < 0) continue;
    const Eigen::Vector3d p =
        X_WK.inverse() * Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    if (std::abs(p.x()) < a && std::abs(p.y()) < a && p.z() > 0 &&
        p.z() < params_.model.container_depth_m + 0.05)
      in.push_back(static_cast<int>(i));
  }
  return in;
}

}  // namespace pushgrasp::sim
