#include "pushgrasp/robot/skills.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace pushgrasp::robot {
namespace {

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(field) + ": " + what);
}

Eigen::Isometry3d BasePose(const Robot& r) { return r.base->Odometry().ToIsometry(); }

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = a.translation() + s * (b.translation() - a.translation());
  X.linear() =
      Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return X;
}

// Largest joint change per control tick a streamed Cartesian motion accepts. IK may converge to
// another branch (a restart); following it would swing the arm wildly, so the line is treated as
// unreachable there.
constexpr double kMaxJointStepRad = 0.1;

// One streamed step toward X_WT; false when IK finds no solution near the current joints.
bool ServoTool(const Robot& r, ArmSide side, const Eigen::Isometry3d& X_WT, double dt) {
  Arm& arm = r.arm(side);
  const Eigen::VectorXd q_now = arm.JointPositions();
  const IkResult ik = r.kinematics->SolveIk(side, BasePose(r).inverse() * X_WT, q_now);
  if (!ik.reachable || (ik.q - q_now).cwiseAbs().maxCoeff() > kMaxJointStepRad) return false;
  arm.Servo(ik.q, dt);
  return true;
}

double FingerSum(const Robot& r) { return r.hand->FingerAngles().sum(); }

// Opens the hand from closed over duration_s: snapping stiff fingers open can fling the stone.
void OpenSlowly(const Robot& r, double duration_s, double tick_s) {
  r.hand->FollowClosureTrajectory({0.0, duration_s}, {1.0, 0.0}, tick_s);
}

}  // namespace

Eigen::Isometry3d MeasuredToolPose(const Robot& r, ArmSide side) {
  return BasePose(r) * r.kinematics->ToolPose(side, r.arm(side).JointPositions());
}

Eigen::Vector3d ForceInWorld(const Robot& r, ArmSide side, const Wrench& w) {
  return MeasuredToolPose(r, side).linear() * w.force_N;
}

Eigen::Vector3d TareForce(const Robot& r, ArmSide side, int n, double tick_s) {
  std::vector<Eigen::Vector3d> reads;
  for (int i = 0; i < n; ++i) {
    r.hand->Wait(tick_s);
    reads.push_back(ForceInWorld(r, side, r.ft(side).Read()));
  }
  if (reads.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d median;
  std::vector<double> axis(reads.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < reads.size(); ++i) axis[i] = reads[i][k];
    std::sort(axis.begin(), axis.end());
    const std::size_t m = axis.size() / 2;
    median[k] = axis.size() % 2 ? axis[m] : 0.5 * (axis[m - 1] + axis[m]);
  }
  return median;
}

std::string_view ToString(MoveOutcome o) {
  switch (o) {
    case MoveOutcome::kDone:
      return "done";
    case MoveOutcome::kUnreachable:
      return "unreachable";
    case MoveOutcome::kStopped:
      return "stopped";
    case MoveOutcome::kTimeout:
      return "timeout";
  }
  return "?";
}

void MoveParams::Validate() const {
  Require(speed_mps > 0, "MoveParams.speed_mps", "must be > 0");
  Require(tick_s > 0, "MoveParams.tick_s", "must be > 0");
}

MoveOutcome FollowLine(const Robot& r, ArmSide side, const Eigen::Isometry3d& X_WT_goal,
                       const MoveParams& p, const std::function<bool()>& stop) {
  p.Validate();
  const Eigen::Isometry3d X_start = MeasuredToolPose(r, side);
  const double len = PositionError(X_start, X_WT_goal);
  const double ang = OrientationError(X_start, X_WT_goal);
  // Cosine velocity profile: no velocity steps at the ends (they shake a held stone loose).
  const int n = std::max(1, static_cast<int>(std::ceil(0.5 * M_PI * std::max(len, 0.1 * ang) /
                                                       (p.speed_mps * p.tick_s))));
  for (int k = 1; k <= n; ++k) {
    const double s = 0.5 * (1.0 - std::cos(M_PI * k / n));
    if (!ServoTool(r, side, Interpolate(X_start, X_WT_goal, s), p.tick_s))
      return MoveOutcome::kUnreachable;
    if (stop && stop()) return MoveOutcome::kStopped;
  }
  return MoveOutcome::kDone;
}

MoveOutcome MoveToolLinear(const Robot& r, ArmSide side, const Eigen::Isometry3d& X_WT_goal,
                           const MoveParams& p) {
  return FollowLine(r, side, X_WT_goal, p, {});
}

namespace {

// Follows `traj`, then waits up to kJointSettleS for the arm to be within kJointReachedRad of q.
bool FollowAndSettle(const Robot& r, ArmSide side, const JointTrajectory& traj,
                     const Eigen::VectorXd& q, double tick_s) {
  r.arm(side).FollowJointTrajectory(traj, tick_s);
  const auto reached = [&] {
    return (r.arm(side).JointPositions() - q).cwiseAbs().maxCoeff() < kJointReachedRad;
  };
  for (double t = 0.0; !reached(); t += tick_s) {
    if (t >= kJointSettleS) return false;
    r.hand->Wait(tick_s);
  }
  return true;
}

// The joint-space line from q0 to q1 (the path of MoveJoints), sampled, takes the tool more than
// kJointMoveSagM below both its ends.
bool Sags(const Robot& r, ArmSide side, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1) {
  constexpr int kSamples = 16;
  const Eigen::Isometry3d X_WB = BasePose(r);
  const auto z_at = [&](const Eigen::VectorXd& q) {
    return (X_WB * r.kinematics->ToolPose(side, q)).translation().z();
  };
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSamples; ++i) {
    lowest = std::min(lowest, z_at(q0 + (static_cast<double>(i) / kSamples) * (q1 - q0)));
  }
  return lowest < std::min(z_at(q0), z_at(q1)) - kJointMoveSagM;
}

// Joint positions along the tool's straight line from X_WT0 to X_WT1 (orientation slerped), every
// kClearStepM at most; each IK seeded with the previous solution and within kClearMaxJumpRad of
// it. Nothing when a point has none.
constexpr double kClearStepM = 0.02;
constexpr double kClearMaxJumpRad = 0.3;
std::optional<std::vector<Eigen::VectorXd>> PlanToolLine(const Robot& r, ArmSide side,
                                                         const Eigen::Isometry3d& X_WT0,
                                                         const Eigen::Isometry3d& X_WT1,
                                                         const Eigen::VectorXd& q0) {
  const Eigen::Isometry3d X_BW = BasePose(r).inverse();
  const int n = static_cast<int>(std::ceil(PositionError(X_WT0, X_WT1) / kClearStepM));
  std::vector<Eigen::VectorXd> q = {q0};
  for (int k = 1; k <= n; ++k) {
    const IkResult ik = r.kinematics->SolveIk(
        side, X_BW * Interpolate(X_WT0, X_WT1, static_cast<double>(k) / n), q.back());
    if (!ik.reachable || (ik.q - q.back()).cwiseAbs().maxCoeff() > kClearMaxJumpRad) {
      return std::nullopt;
    }
    q.push_back(ik.q);
  }
  return q;
}

}  // namespace

bool JointMoveSags(const Robot& r, ArmSide side, const Eigen::Isometry3d& X_WT_goal) {
  const Eigen::VectorXd q0 = r.arm(side).JointPositions();
  const IkResult ik = r.kinematics->SolveIk(side, BasePose(r).inverse() * X_WT_goal, q0);
  return ik.reachable && Sags(r, side, q0, ik.q);
}

bool MoveJoints(const Robot& r, ArmSide side, const Eigen::VectorXd& q, double duration_s,
                double tick_s) {
  Require(duration_s > 0, "MoveJoints.duration_s", "must be > 0");
  JointTrajectory traj;
  // Smooth start and stop: a few waypoints on a cosine profile.
  const Eigen::VectorXd q0 = r.arm(side).JointPositions();
  constexpr int kWaypoints = 8;
  for (int i = 1; i <= kWaypoints; ++i) {
    const double s = static_cast<double>(i) / kWaypoints;
    traj.t_s.push_back(s * duration_s);
    traj.q.push_back(q0 + 0.5 * (1.0 - std::cos(M_PI * s)) * (q - q0));
  }
  return FollowAndSettle(r, side, traj, q, tick_s);
}

MoveOutcome MoveToolJoint(const Robot& r, ArmSide side, const Eigen::Isometry3d& X_WT_goal,
                          double duration_s, double tick_s) {
  const Eigen::VectorXd q0 = r.arm(side).JointPositions();
  const IkResult ik = r.kinematics->SolveIk(side, BasePose(r).inverse() * X_WT_goal, q0);
  if (!ik.reachable) return MoveOutcome::kUnreachable;
  const Eigen::Isometry3d X_WT0 = BasePose(r) * r.kinematics->ToolPose(side, q0);
  // A joint-space line that swings the tool down (into the bed's walls, say): the straight line
  // instead, no lower than its lower end, on IK solutions that follow each other.
  const double length_m = PositionError(X_WT0, X_WT_goal);
  std::optional<std::vector<Eigen::VectorXd>> line;
  if (length_m > 0 && Sags(r, side, q0, ik.q)) line = PlanToolLine(r, side, X_WT0, X_WT_goal, q0);
  if (!line) {
    return MoveJoints(r, side, ik.q, duration_s, tick_s) ? MoveOutcome::kDone
                                                         : MoveOutcome::kTimeout;
  }
  // Cosine speed profile along the line: t(s) inverts s = (1 - cos(pi t / T)) / 2.
  const double total_s = std::max(duration_s, length_m / kJointMoveClearSpeedMps);
  const std::size_t n = line->size() - 1;
  JointTrajectory traj;
  for (std::size_t i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(n);
    traj.t_s.push_back(total_s * std::acos(1.0 - 2.0 * s) / M_PI);
    traj.q.push_back((*line)[i]);
  }
  return FollowAndSettle(r, side, traj, line->back(), tick_s) ? MoveOutcome::kDone
                                                              : MoveOutcome::kTimeout;
}

// ---------------------------------------------------------------------------------------------
std::string_view ToString(GuardedOutcome o) {
  switch (o) {
    case GuardedOutcome::kContact:
      return "contact";
    case GuardedOutcome::kNoContact:
      return "no_contact";
    case GuardedOutcome::kUnreachable:
      return "unreachable";
  }
  return "?";
}

void GuardedMoveParams::Validate() const {
  Require(contact_force_N > 0, "GuardedMoveParams.contact_force_N", "must be > 0");
  Require(speed_mps > 0, "GuardedMoveParams.speed_mps", "must be > 0");
  Require(max_travel_m > 0, "GuardedMoveParams.max_travel_m", "must be > 0");
  Require(tick_s > 0, "GuardedMoveParams.tick_s", "must be > 0");
  Require(tare_samples >= 1, "GuardedMoveParams.tare_samples", "must be >= 1");
}

GuardedMoveResult GuardedMove(const Robot& r, ArmSide side, const Eigen::Vector3d& direction_W,
                              const GuardedMoveParams& p) {
  p.Validate();
  Require(direction_W.norm() > 1e-9, "GuardedMove.direction_W", "must be non-zero");
  const Eigen::Vector3d dir = direction_W.normalized();
  GuardedMoveResult res;
  const Eigen::Vector3d tare = TareForce(r, side, p.tare_samples, p.tick_s);
  const Eigen::Isometry3d X_start = MeasuredToolPose(r, side);
  const double step = p.speed_mps * p.tick_s;
  for (double s = step; s <= p.max_travel_m + 1e-12; s += step) {
    Eigen::Isometry3d X = X_start;
    X.translation() += s * dir;
    if (!ServoTool(r, side, X, p.tick_s)) {
      res.outcome = GuardedOutcome::kUnreachable;
      break;
    }
    const auto force = [&] { return (ForceInWorld(r, side, r.ft(side).Read()) - tare).norm(); };
    res.force_N = force();
    if (res.force_N > p.contact_force_N) {
      r.hand->Wait(p.tick_s);  // the next read confirms it
      res.force_N = force();
      if (res.force_N > p.contact_force_N) {
        res.outcome = GuardedOutcome::kContact;
        break;
      }
    }
  }
  res.X_WT_contact = MeasuredToolPose(r, side);
  res.travel_m = (res.X_WT_contact.translation() - X_start.translation()).dot(dir);
  if (res.outcome == GuardedOutcome::kContact) {
    // Hold at the measured pose so the arm stops pressing.
    r.arm(side).Servo(r.arm(side).JointPositions(), p.tick_s);
  }
  return res;
}

// ---------------------------------------------------------------------------------------------
std::string_view ToString(GraspOutcome o) {
  switch (o) {
    case GraspOutcome::kGrasped:
      return "grasped";
    case GraspOutcome::kNotLifted:
      return "not_lifted";
    case GraspOutcome::kNoContact:
      return "no_contact";
    case GraspOutcome::kUnreachable:
      return "unreachable";
    case GraspOutcome::kTimeout:
      return "timeout";
  }
  return "?";
}

void SweepGraspParams::Validate() const {
  Require(approach_height_m > 0, "SweepGraspParams.approach_height_m", "must be > 0");
  Require(approach_duration_s > 0, "SweepGraspParams.approach_duration_s", "must be > 0");
  guarded.Validate();
  sweep.Validate();
  Require(lift_height_m > 0, "SweepGraspParams.lift_height_m", "must be > 0");
  lift.Validate();
  Require(settle_s >= 0, "SweepGraspParams.settle_s", "must be >= 0");
  Require(finger_margin_rad > 0, "SweepGraspParams.finger_margin_rad", "must be > 0");
  Require(min_load_N >= 0, "SweepGraspParams.min_load_N", "must be >= 0");
  Require(release_s > 0, "SweepGraspParams.release_s", "must be > 0");
  Require(tick_s > 0, "SweepGraspParams.tick_s", "must be > 0");
}

bool HoldsObject(const Robot& r, const Eigen::Vector3d& tare_W, const SweepGraspParams& p,
                 double* load_N, double* finger_sum_rad) {
  const Eigen::Vector3d f = TareForce(r, ArmSide::kRight, p.guarded.tare_samples, p.tick_s);
  *load_N = tare_W.z() - f.z();
  *finger_sum_rad = FingerSum(r);
  return *finger_sum_rad < r.hand->EmptyClosedAngleSum() - p.finger_margin_rad &&
         *load_N >= p.min_load_N;
}

GraspSkillResult SweepGrasp(const Robot& r, const Eigen::Isometry3d& X_WG,
                            const SweepGraspParams& p) {
  p.Validate();
  constexpr ArmSide kSide = ArmSide::kRight;
  GraspSkillResult res;
  const Eigen::Isometry3d back(Eigen::Translation3d(0, 0, -p.approach_height_m));
  const Eigen::Isometry3d flip(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  r.hand->CommandClosure(0.0);
  MoveOutcome moved = MoveOutcome::kUnreachable;
  // The hypothesis as it is (the sweep was taught for it), unless the joint-space move to its
  // pre-grasp would swing the hand down and the flip's would not.
  std::array<Eigen::Isometry3d, 2> options = {X_WG, Eigen::Isometry3d(X_WG * flip)};
  if (JointMoveSags(r, kSide, options[0] * back) && !JointMoveSags(r, kSide, options[1] * back)) {
    std::swap(options[0], options[1]);
  }
  for (const Eigen::Isometry3d& X : options) {
    const Eigen::Isometry3d pre = X * back;
    // The whole sweep must be reachable too, not only the pre-grasp.
    if (!Reachable(*r.kinematics, kSide, X, r.base->Odometry(), r.arm(kSide).JointPositions()))
      continue;
    moved = MoveToolJoint(r, kSide, pre, p.approach_duration_s, p.tick_s);
    if (moved == MoveOutcome::kDone || moved == MoveOutcome::kTimeout) {
      res.X_WG_used = X;
      break;
    }
  }
  if (moved != MoveOutcome::kDone) {
    res.outcome =
        moved == MoveOutcome::kTimeout ? GraspOutcome::kTimeout : GraspOutcome::kUnreachable;
    return res;
  }
  r.hand->Wait(0.3);
  const Eigen::Vector3d tare = TareForce(r, kSide, p.guarded.tare_samples, p.tick_s);
  GuardedMoveParams gp = p.guarded;
  gp.max_travel_m += p.approach_height_m;
  res.contact = GuardedMove(r, kSide, res.X_WG_used.linear().col(2), gp);
  if (res.contact.outcome != GuardedOutcome::kContact) {
    res.outcome = res.contact.outcome == GuardedOutcome::kUnreachable ? GraspOutcome::kUnreachable
                                                                      : GraspOutcome::kNoContact;
    MoveToolLinear(r, kSide, res.X_WG_used * back, p.lift);
    return res;
  }
  const Eigen::Isometry3d X_c = res.contact.X_WT_contact;
  for (double t = p.tick_s; t <= p.sweep.duration_s() + 1e-9; t += p.tick_s) {
    double rot = 0, dist = 0, closure = 0;
    p.sweep.Sample(t, &rot, &dist, &closure);
    r.hand->CommandClosure(closure);
    const Eigen::Isometry3d X =
        X_c * Eigen::Translation3d(0, 0, -dist) * Eigen::AngleAxisd(rot, Eigen::Vector3d::UnitY());
    if (!ServoTool(r, kSide, X, p.tick_s)) r.hand->Wait(p.tick_s);
  }
  r.hand->CommandClosure(1.0);
  Eigen::Isometry3d up = MeasuredToolPose(r, kSide);
  up.translation().z() += p.lift_height_m;
  MoveToolLinear(r, kSide, up, p.lift);
  r.hand->Wait(p.settle_s);
  res.outcome = HoldsObject(r, tare, p, &res.load_N, &res.finger_angle_sum_rad)
                    ? GraspOutcome::kGrasped
                    : GraspOutcome::kNotLifted;
  if (res.outcome == GraspOutcome::kNotLifted) {
    OpenSlowly(r, p.release_s, p.tick_s);
  }
  return res;
}

// ---------------------------------------------------------------------------------------------
std::string_view ToString(TransportOutcome o) {
  switch (o) {
    case TransportOutcome::kDelivered:
      return "delivered";
    case TransportOutcome::kDropped:
      return "dropped";
    case TransportOutcome::kUnreachable:
      return "unreachable";
  }
  return "?";
}

void TransportParams::Validate() const {
  carry.Validate();
  Require(plan_step_m > 0, "TransportParams.plan_step_m", "must be > 0");
  Require(max_plan_jump_rad > 0, "TransportParams.max_plan_jump_rad", "must be > 0");
  Require(release_s > 0, "TransportParams.release_s", "must be > 0");
  Require(finger_margin_rad > 0, "TransportParams.finger_margin_rad", "must be > 0");
  Require(confirm_ticks >= 1, "TransportParams.confirm_ticks", "must be >= 1");
}

TransportResult Transport(const Robot& r, const std::vector<Eigen::Isometry3d>& path_W,
                          const TransportParams& p) {
  p.Validate();
  Require(!path_W.empty(), "Transport.path_W", "must not be empty");
  constexpr ArmSide kSide = ArmSide::kRight;
  TransportResult res;
  // Plan first: points every plan_step_m along the polyline (straight up to the first waypoint's
  // height, then through the waypoints), the hand level with its heading free. At each point the
  // heading closest to the previous one whose IK (seeded with the previous solution) stays on the
  // same branch is taken.
  const Eigen::Isometry3d X_WB = BasePose(r);
  const Eigen::Isometry3d X0 = MeasuredToolPose(r, kSide);
  std::vector<Eigen::Vector3d> corners = {X0.translation()};
  Eigen::Vector3d up = X0.translation();
  up.z() = std::max(up.z(), path_W.front().translation().z());
  corners.push_back(up);
  for (const auto& X : path_W) corners.push_back(X.translation());
  Eigen::Vector3d heading = X0.linear().col(0);
  Eigen::VectorXd q = r.arm(kSide).JointPositions();
  std::vector<Eigen::VectorXd> plan;
  std::vector<double> arc = {0.0};
  std::vector<double> corner_arc = {0.0};
  for (std::size_t c = 1; c < corners.size(); ++c) {
    const Eigen::Vector3d d = corners[c] - corners[c - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / p.plan_step_m)));
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d pos = corners[c - 1] + (static_cast<double>(k) / n) * d;
      bool found = false;
      for (int j = 0; j <= 16 && !found; ++j) {
        const double off = (j % 2 ? 1 : -1) * 0.2 * ((j + 1) / 2);
        const Eigen::Vector3d h = Eigen::AngleAxisd(off, Eigen::Vector3d::UnitZ()) * heading;
        const IkResult ik = r.kinematics->SolveIk(kSide, X_WB.inverse() * RodPose(pos, h), q);
        if (!ik.reachable || (ik.q - q).cwiseAbs().maxCoeff() > p.max_plan_jump_rad) continue;
        q = ik.q;
        heading = Eigen::Vector3d(h.x(), h.y(), 0.0).normalized();
        found = true;
      }
      if (!found) {
        OpenSlowly(r, p.release_s, p.carry.tick_s);
        return res;
      }
      plan.push_back(q);
      arc.push_back(arc.back() + d.norm() / n);
    }
    corner_arc.push_back(arc.back());
  }
  // Execute each straight piece on its own cosine time profile (the hand comes to rest at every
  // corner: turning at speed threw off stones resting loosely on the hand), watching the fingers.
  const double empty = r.hand->EmptyClosedAngleSum() - p.finger_margin_rad;
  const double opened = FingerSum(r) - p.finger_margin_rad;
  const double tick = p.carry.tick_s;
  const Eigen::VectorXd q0 = r.arm(kSide).JointPositions();
  int empty_ticks = 0, ticks = 0;
  std::size_t seg = 0;
  for (std::size_t c = 1; c < corner_arc.size(); ++c) {
    const double a0 = corner_arc[c - 1], length = corner_arc[c] - a0;
    const int n =
        std::max(1, static_cast<int>(std::ceil(0.5 * M_PI * length / (p.carry.speed_mps * tick))));
    for (int k = 1; k <= n; ++k, ++ticks) {
      const double s = a0 + length * 0.5 * (1.0 - std::cos(M_PI * k / n));
      while (seg + 1 < arc.size() - 1 && arc[seg + 1] < s) ++seg;
      const double a = arc[seg], b = arc[seg + 1];
      const double t = b > a ? std::clamp((s - a) / (b - a), 0.0, 1.0) : 1.0;
      const Eigen::VectorXd& qa = seg == 0 ? q0 : plan[seg - 1];
      r.arm(kSide).Servo(qa + t * (plan[seg] - qa), tick);
      const double sum = FingerSum(r);
      empty_ticks = sum > empty || sum < opened ? empty_ticks + 1 : 0;
      if (empty_ticks >= p.confirm_ticks) {
        res.outcome = TransportOutcome::kDropped;
        res.dropped_at_s = (ticks + 1) * tick;
        return res;
      }
    }
  }
  OpenSlowly(r, p.release_s, tick);
  r.hand->Wait(0.2);
  res.outcome = TransportOutcome::kDelivered;
  return res;
}

TransportResult Transport(const Robot& r, const Eigen::Isometry3d& X_WT_drop,
                          const TransportParams& p) {
  return Transport(r, std::vector<Eigen::Isometry3d>{X_WT_drop}, p);
}

// ---------------------------------------------------------------------------------------------
std::string_view ToString(PushOutcome o) {
  switch (o) {
    case PushOutcome::kDone:
      return "done";
    case PushOutcome::kTooHeavy:
      return "too_heavy";
    case PushOutcome::kUnreachable:
      return "unreachable";
    case PushOutcome::kTimeout:
      return "timeout";
  }
  return "?";
}

void PushParams::Validate() const {
  Require(approach_height_m > 0, "PushParams.approach_height_m", "must be > 0");
  Require(force_limit_N > 0, "PushParams.force_limit_N", "must be > 0");
  Require(speed_mps > 0, "PushParams.speed_mps", "must be > 0");
  approach.Validate();
  Require(tick_s > 0, "PushParams.tick_s", "must be > 0");
}

Eigen::Isometry3d RodPose(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W) {
  Eigen::Vector3d x(dir_W.x(), dir_W.y(), 0.0);
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d z = -Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = p_W;
  return X;
}

namespace {
// The rod is symmetric about its axis: every turn about it pushes alike.
constexpr double kRodTurns[] = {0.0, 0.5, -0.5, 1.0, 0.25, -0.25, 0.75, -0.75};

std::array<Eigen::Isometry3d, 2> TurnedRodPoses(const Eigen::Vector3d& start_W,
                                                const Eigen::Vector3d& end_W, double turn) {
  const Eigen::Vector3d line = end_W - start_W;
  const Eigen::AngleAxisd about_axis(turn * M_PI, Eigen::Vector3d::UnitZ());
  return {RodPose(start_W, line) * about_axis, RodPose(end_W, line) * about_axis};
}
}  // namespace

std::optional<std::array<Eigen::Isometry3d, 2>> PushPoses(const Kinematics& k,
                                                          const Eigen::Vector3d& start_W,
                                                          const Eigen::Vector3d& end_W,
                                                          const Pose2d& X_WB,
                                                          const Eigen::VectorXd& q_seed) {
  for (const double turn : kRodTurns) {
    const auto X = TurnedRodPoses(start_W, end_W, turn);
    Eigen::VectorXd q_s;
    if (Reachable(k, ArmSide::kLeft, X[0], X_WB, q_seed, &q_s) &&
        Reachable(k, ArmSide::kLeft, X[1], X_WB, q_s)) {
      return X;
    }
  }
  return std::nullopt;
}

std::optional<Pose2d> FindPushBasePose(const Kinematics& k, const Eigen::Vector3d& start_W,
                                       const Eigen::Vector3d& end_W, const Pose2d& current,
                                       const Eigen::VectorXd& q_seed,
                                       const BasePlacementParams& p) {
  std::optional<Pose2d> best;
  for (const double turn : kRodTurns) {
    const auto X = TurnedRodPoses(start_W, end_W, turn);
    const auto pose = FindBasePose(k, ArmSide::kLeft, X, current, q_seed, p);
    if (pose && (!best || std::hypot(pose->x_m - current.x_m, pose->y_m - current.y_m) <
                              std::hypot(best->x_m - current.x_m, best->y_m - current.y_m))) {
      best = pose;
    }
  }
  return best;
}

PushResult Push(const Robot& r, const Eigen::Vector3d& start_W, const Eigen::Vector3d& end_W,
                const PushParams& p) {
  p.Validate();
  constexpr ArmSide kSide = ArmSide::kLeft;
  PushResult res;
  const Eigen::Vector3d line = end_W - start_W;
  res.base = r.base->Odometry();
  const auto poses =
      PushPoses(*r.kinematics, start_W, end_W, res.base, r.arm(kSide).JointPositions());
  if (!poses) return res;
  const Eigen::Isometry3d X_start = (*poses)[0];
  Eigen::Isometry3d X_above = X_start;
  X_above.translation().z() += p.approach_height_m;
  const MoveOutcome above = MoveToolJoint(r, kSide, X_above, 1.2, p.tick_s);
  if (above == MoveOutcome::kTimeout) res.outcome = PushOutcome::kTimeout;
  if (above != MoveOutcome::kDone) return res;
  const Eigen::Vector3d tare = TareForce(r, kSide, 5, p.tick_s);
  auto horizontal_force = [&] {
    Eigen::Vector3d f = ForceInWorld(r, kSide, r.ft(kSide).Read()) - tare;
    return f.head<2>().norm();
  };
  res.outcome = PushOutcome::kDone;
  if (MoveToolLinear(r, kSide, X_start, p.approach) != MoveOutcome::kDone)
    res.outcome = PushOutcome::kUnreachable;
  const double len = line.norm();
  const double step = p.speed_mps * p.tick_s;
  for (double s = step; res.outcome == PushOutcome::kDone && s <= len + 1e-12; s += step) {
    Eigen::Isometry3d X = X_start;
    X.translation() += (s / len) * line;
    if (!ServoTool(r, kSide, X, p.tick_s)) {
      res.outcome = PushOutcome::kUnreachable;
      break;
    }
    double f = horizontal_force();
    if (f > p.force_limit_N) {
      r.hand->Wait(p.tick_s);  // the next read confirms it
      f = horizontal_force();
    }
    res.max_force_N = std::max(res.max_force_N, f);
    if (f > p.force_limit_N) res.outcome = PushOutcome::kTooHeavy;
    res.pushed_m = s;
  }
  if (res.outcome == PushOutcome::kTooHeavy) {
    // Back off along the line before lifting so the rod does not drag on what stopped it.
    Eigen::Isometry3d back = MeasuredToolPose(r, kSide);
    back.translation() -= 0.02 * line.normalized();
    MoveToolLinear(r, kSide, back, p.approach);
  }
  Eigen::Isometry3d up = MeasuredToolPose(r, kSide);
  up.translation().z() += p.approach_height_m;
  MoveToolLinear(r, kSide, up, p.approach);
  return res;
}

// ---------------------------------------------------------------------------------------------
void BasePlacementParams::Validate() const {
  Require(max_x_m >= min_x_m, "BasePlacementParams.max_x_m", "must be >= min_x_m");
  Require(max_y_m >= min_y_m, "BasePlacementParams.max_y_m", "must be >= min_y_m");
  Require(step_m > 0, "BasePlacementParams.step_m", "must be > 0");
  Require(min_limit_distance >= 0 && min_limit_distance < 0.5,
          "BasePlacementParams.min_limit_distance", "must be in [0, 0.5)");
  Require(std::isfinite(target_margin_m) && target_margin_m >= 0,
          "BasePlacementParams.target_margin_m", "must be >= 0");
  Require(std::isfinite(max_target_distance_m) && max_target_distance_m >= 0,
          "BasePlacementParams.max_target_distance_m", "must be >= 0");
  for (const Eigen::AlignedBox2d& box : keep_out_W) {
    Require(box.min().allFinite() && box.max().allFinite() && !box.isEmpty(),
            "BasePlacementParams.keep_out_W", "must hold finite, non-empty boxes");
  }
}

bool Reachable(const Kinematics& k, ArmSide side, const Eigen::Isometry3d& X_WT, const Pose2d& X_WB,
               const Eigen::VectorXd& q_seed, Eigen::VectorXd* q) {
  const IkResult ik = k.SolveIk(side, X_WB.ToIsometry().inverse() * X_WT, q_seed);
  if (q) *q = ik.q;
  return ik.reachable;
}

std::optional<Pose2d> FindBasePose(const Kinematics& k, ArmSide side, const Eigen::Isometry3d& X_WT,
                                   const Pose2d& current, const Eigen::VectorXd& q_seed,
                                   const BasePlacementParams& p) {
  return FindBasePose(k, side, std::span<const Eigen::Isometry3d>(&X_WT, 1), current, q_seed, p);
}

std::optional<Pose2d> FindBasePose(const Kinematics& k, ArmSide side,
                                   std::span<const Eigen::Isometry3d> X_WT, const Pose2d& current,
                                   const Eigen::VectorXd& q_seed, const BasePlacementParams& p) {
  p.Validate();
  if (X_WT.empty()) throw std::invalid_argument("FindBasePose: no tool pose given");
  std::optional<Pose2d> best;
  double best_d = std::numeric_limits<double>::infinity();
  const JointLimits limits = k.Limits(side);
  const Eigen::Vector2d target = X_WT.front().translation().head<2>();
  // Every pose reached in turn, each seeded with the previous solution, all with the margin.
  const auto reaches = [&](const Pose2d& c, const Eigen::Vector2d& shift) {
    Eigen::VectorXd seed = q_seed, q;
    for (Eigen::Isometry3d X : X_WT) {
      X.translation().head<2>() += shift;
      if (!Reachable(k, side, X, c, seed, &q) || LimitDistance(limits, q) < p.min_limit_distance) {
        return false;
      }
      seed = q;
    }
    return true;
  };
  for (double x = p.min_x_m; x <= p.max_x_m + 1e-9; x += p.step_m) {
    for (double y = p.min_y_m; y <= p.max_y_m + 1e-9; y += p.step_m) {
      const Pose2d c{x, y, current.yaw_rad};
      const double d = std::hypot(x - current.x_m, y - current.y_m);
      if (d >= best_d) continue;
      const Eigen::Vector2d to_target = target - Eigen::Vector2d(x, y);
      if (p.max_target_distance_m > 0 && to_target.norm() > p.max_target_distance_m) continue;
      if (std::any_of(p.keep_out_W.begin(), p.keep_out_W.end(),
                      [&](const Eigen::AlignedBox2d& box) {
                        return box.contains(Eigen::Vector2d(x, y));
                      })) {
        continue;
      }
      if (!reaches(c, Eigen::Vector2d::Zero())) continue;
      if (p.target_margin_m > 0 && to_target.norm() > 1e-9) {
        const Eigen::Vector2d shift = p.target_margin_m * to_target.normalized();
        if (!reaches(c, shift) || !reaches(c, -shift)) continue;
      }
      best = c;
      best_d = d;
    }
  }
  return best;
}

std::string_view ToString(RelocateOutcome o) {
  switch (o) {
    case RelocateOutcome::kNotNeeded:
      return "not_needed";
    case RelocateOutcome::kMoved:
      return "moved";
    case RelocateOutcome::kNoPlacement:
      return "no_placement";
    case RelocateOutcome::kBaseFailed:
      return "base_failed";
  }
  return "?";
}

RelocateOutcome RelocateBase(const Robot& r, ArmSide side, const Eigen::Isometry3d& X_WT,
                             const BasePlacementParams& p) {
  const Pose2d now = r.base->Odometry();
  const Eigen::VectorXd q = r.arm(side).JointPositions();
  if (Reachable(*r.kinematics, side, X_WT, now, q)) return RelocateOutcome::kNotNeeded;
  const std::optional<Pose2d> target = FindBasePose(*r.kinematics, side, X_WT, now, q, p);
  if (!target) return RelocateOutcome::kNoPlacement;
  return r.base->MoveTo(*target) ? RelocateOutcome::kMoved : RelocateOutcome::kBaseFailed;
}

bool PointHead(const Robot& r, const Eigen::Vector3d& p_W) { return r.head->LookAt(p_W); }

void SafePoseParams::Validate() const {
  Require(q_safe.size() > 0, "SafePoseParams.q_safe", "must not be empty");
  Require(duration_s > 0, "SafePoseParams.duration_s", "must be > 0");
}

bool MoveToSafePose(const Robot& r, ArmSide side, const SafePoseParams& p) {
  p.Validate();
  if (p.q_ready.size() > 0) MoveJoints(r, side, p.q_ready, p.duration_s);
  return MoveJoints(r, side, p.q_safe, p.duration_s);
}

}  // namespace pushgrasp::robot
