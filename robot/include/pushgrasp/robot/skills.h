#pragma once
// Skills over the robot interfaces (interfaces.h, kinematics.h): they run unchanged on a real
// robot. Each takes a Params struct (in-class defaults, units in the names, Validate() throws
// std::invalid_argument naming the field) and returns a result with an outcome; expected failures
// (no contact, not lifted, dropped, too heavy, unreachable) are outcomes, not exceptions. Targets
// are in the odometry frame W and turned into the base frame with the base's odometry.
//
// Every Cartesian motion is streamed: per control tick the next pose on the line, IK seeded with
// the measured joints, one Arm::Servo call, one sensor read.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "pushgrasp/robot/interfaces.h"
#include "pushgrasp/robot/kinematics.h"
#include "pushgrasp/robot/teach_in.h"

namespace pushgrasp::robot {

/// X_WT of an arm's tool from measured joints and odometry.
Eigen::Isometry3d MeasuredToolPose(const Robot& robot, ArmSide side);
/// A sensor reading rotated into W (force only), using the measured tool orientation.
Eigen::Vector3d ForceInWorld(const Robot& robot, ArmSide side, const Wrench& w);
/// Force in W over n reads separated by tick_s of waiting on the hand (the tare): the median of
/// each axis, so one spiking read does not move it.
Eigen::Vector3d TareForce(const Robot& robot, ArmSide side, int n, double tick_s);

// ---------------------------------------------------------------------------------------------
/// kTimeout: a joint-space move ended with the arm short of its target (the controller did not
/// get there, kJointReachedRad).
enum class MoveOutcome { kDone, kUnreachable, kStopped, kTimeout };
std::string_view ToString(MoveOutcome o);

struct MoveParams {
  double speed_mps = 0.15;  ///< peak Cartesian speed of the tool origin, > 0
  double tick_s = 0.01;     ///< control period, > 0
  void Validate() const;
};
/// Straight line from the measured tool pose to X_WT_goal (orientation slerped); kStopped when
/// `stop` (checked after every tick, may be empty) returns true.
MoveOutcome FollowLine(const Robot& robot, ArmSide side, const Eigen::Isometry3d& X_WT_goal,
                       const MoveParams& params, const std::function<bool()>& stop);
/// FollowLine without a stop condition.
MoveOutcome MoveToolLinear(const Robot& robot, ArmSide side, const Eigen::Isometry3d& X_WT_goal,
                           const MoveParams& params = {});
/// IK at the goal, then a joint-space move taking duration_s (no line in Cartesian space);
/// kTimeout when the arm did not get there. When that move would take the tool more than
/// kJointMoveSagM below both its start and the goal (a swing into whatever lies around the goal,
/// the bed's walls), the tool follows the straight line between them instead, on IK solutions
/// that follow each other, at kJointMoveClearSpeedMps at most and in no less than duration_s;
/// the joint-space move when there is no such line.
MoveOutcome MoveToolJoint(const Robot& robot, ArmSide side, const Eigen::Isometry3d& X_WT_goal,
                          double duration_s, double tick_s = 0.01);
inline constexpr double kJointMoveSagM = 0.02;
/// The joint-space move of MoveToolJoint from where the arm is to X_WT_goal would take the tool
/// more than kJointMoveSagM below both ends (false when the goal is unreachable).
bool JointMoveSags(const Robot& robot, ArmSide side, const Eigen::Isometry3d& X_WT_goal);
inline constexpr double kJointMoveClearSpeedMps = 0.3;
/// A joint-space move has reached its target when every joint is within this of it, rad.
inline constexpr double kJointReachedRad = 0.05;
/// How long a joint-space move waits after its trajectory for the arm to get there, s.
inline constexpr double kJointSettleS = 0.3;
/// Joint-space move to q over duration_s; false when the arm is not within kJointReachedRad of q
/// kJointSettleS after the end (a servo timeout).
bool MoveJoints(const Robot& robot, ArmSide side, const Eigen::VectorXd& q, double duration_s,
                double tick_s = 0.01);

// ---------------------------------------------------------------------------------------------
enum class GuardedOutcome { kContact, kNoContact, kUnreachable };
std::string_view ToString(GuardedOutcome o);

struct GuardedMoveParams {
  /// Contact when the force in W differs from the tare by more than this, N, > 0, in a read and
  /// in the next one a tick later (one spiking read is not a contact). 2 N is well above the
  /// sensor noise (~0.05 N) and the hand's inertial forces at these speeds.
  double contact_force_N = 2.0;
  double speed_mps = 0.04;    ///< > 0; 0.4 mm per 10 ms tick
  double max_travel_m = 0.2;  ///< fail (kNoContact) after this distance, > 0
  double tick_s = 0.01;       ///< > 0
  int tare_samples = 10;      ///< F/T reads averaged before moving, >= 1
  void Validate() const;
};
struct GuardedMoveResult {
  GuardedOutcome outcome = GuardedOutcome::kNoContact;
  Eigen::Isometry3d X_WT_contact = Eigen::Isometry3d::Identity();  ///< measured at the stop
  double travel_m = 0.0;
  double force_N = 0.0;  ///< force change at the stop
};
/// Moves the tool from its measured pose along the unit direction direction_W until contact.
GuardedMoveResult GuardedMove(const Robot& robot, ArmSide side, const Eigen::Vector3d& direction_W,
                              const GuardedMoveParams& params = {});

// ---------------------------------------------------------------------------------------------
/// kTimeout: the arm did not reach the pre-grasp (MoveOutcome::kTimeout); nothing was grasped.
enum class GraspOutcome { kGrasped, kNotLifted, kNoContact, kUnreachable, kTimeout };
std::string_view ToString(GraspOutcome o);

struct SweepGraspParams {
  double approach_height_m = 0.12;   ///< pre-grasp: this far back along -z_G from the pose, > 0
  double approach_duration_s = 1.2;  ///< joint move to the pre-grasp, > 0
  GuardedMoveParams guarded;         ///< the descent (max_travel_m beyond approach_height_m)
  SweepTrajectory sweep = DefaultSweepTrajectory();
  double lift_height_m = 0.12;  ///< straight up after closing, > 0
  MoveParams lift;
  double settle_s = 0.3;  ///< still time before judging the lift, >= 0
  /// Lifted when the finger angles sum to less than the empty-closed sum minus this margin, rad,
  /// > 0 (the fingers are blocked by something) ...
  double finger_margin_rad = 0.3;
  /// ... and the load (tare minus force along z_W) is at least this, N, >= 0. A 3 cm stone
  /// weighs ~0.35 N.
  double min_load_N = 0.12;
  /// A grasp judged not lifted opens the hand over this time where it is, s, > 0.
  double release_s = 0.6;
  double tick_s = 0.01;
  void Validate() const;
};
struct GraspSkillResult {
  GraspOutcome outcome = GraspOutcome::kNoContact;
  GuardedMoveResult contact;
  double load_N = 0.0;
  double finger_angle_sum_rad = 0.0;
  Eigen::Isometry3d X_WG_used = Eigen::Isometry3d::Identity();  ///< the hypothesis or its flip
};
/// The sweeping grasp of hypothesis X_WG (z approach, x closing, at the box centre): open hand,
/// pre-grasp above it, guarded move down to contact, teach-in sweep, lift, sensor verdict. If
/// X_WG is unreachable, the same grasp rotated by pi about z_G is tried; the rotated one first
/// when the joint-space move to X_WG's pre-grasp sags (JointMoveSags: the arm changing branch,
/// a swing that can sweep the hand through the bed's walls) and the rotated one's does not. A
/// grasp judged not lifted
/// opens the hand above the spot it grasped, so that whatever the fingers may still hold falls
/// back onto the bed instead of being carried off (and flung) by the retreat.
GraspSkillResult SweepGrasp(const Robot& robot, const Eigen::Isometry3d& X_WG,
                            const SweepGraspParams& params = {});

/// What the hand holds, judged from sensors: fingers blocked and a load measured against a tare.
bool HoldsObject(const Robot& robot, const Eigen::Vector3d& tare_W, const SweepGraspParams& p,
                 double* load_N, double* finger_sum_rad);

// ---------------------------------------------------------------------------------------------
enum class TransportOutcome { kDelivered, kDropped, kUnreachable };
std::string_view ToString(TransportOutcome o);

struct TransportParams {
  /// The carry: straight up to the path's height, then straight lines through the path's poses
  /// with the hand kept pointing down (a joint-space move can tilt the hand and spill the stone),
  /// each line on its own cosine profile at this peak speed, at rest at every corner.
  MoveParams carry{0.2, 0.01};
  double plan_step_m = 0.02;       ///< spacing of the planned points, > 0
  double max_plan_jump_rad = 0.2;  ///< largest joint change between planned points, > 0
  double release_s = 0.6;          ///< the hand opens gradually over this time, > 0
  /// Dropped when the finger angle sum exceeds the empty-closed sum minus this, rad, > 0.
  double finger_margin_rad = 0.3;
  int confirm_ticks = 3;  ///< consecutive ticks the fingers must read empty, >= 1
  void Validate() const;
};
struct TransportResult {
  TransportOutcome outcome = TransportOutcome::kUnreachable;
  double dropped_at_s = -1.0;  ///< time into the move when the drop was seen
};
/// Carries what the hand holds along path_W (tool positions in W ending above the container; the
/// container rides on the base, so callers build the path from the base pose, e.g.
/// sim::SimRobot::ContainerPath) watching the finger angles, then opens the hand. The whole carry
/// is planned before moving, the hand kept pointing down with its heading free. The fingers'
/// angles are watched on every tick: kDropped when they close on nothing (the stone slipped out)
/// or open by more than finger_margin_rad from where they held it at the start (the grip
/// loosened, and the stone with it), confirm_ticks in a row. kUnreachable when
/// no continuous IK solution follows the path: the arm has not moved, and the hand opens where it
/// is, so the stone falls back where it was lifted from (kept in the hand, the caller's next move
/// to a safe pose threw it off the bed). A load drop alone is not used during the carry: the
/// hand's own inertial forces are as large as a small stone's weight.
TransportResult Transport(const Robot& robot, const std::vector<Eigen::Isometry3d>& path_W,
                          const TransportParams& params = {});
/// Transport along the one-pose path {X_WT_drop}.
TransportResult Transport(const Robot& robot, const Eigen::Isometry3d& X_WT_drop,
                          const TransportParams& params = {});

// ---------------------------------------------------------------------------------------------
/// kTimeout: the rod did not reach the point above the start (MoveOutcome::kTimeout).
enum class PushOutcome { kDone, kTooHeavy, kUnreachable, kTimeout };
std::string_view ToString(PushOutcome o);

struct PushParams {
  double approach_height_m = 0.1;  ///< rod tip comes down from this far above the start, > 0
  /// Abort when the horizontal force in W differs from the tare by more than this, N, > 0, in a
  /// read and in the next one a tick later (one spiking read does not stop a push). The
  /// paper does not give the value; 12 N moves stones of up to ~0.7 kg (friction 0.8) and stops
  /// long before anything is damaged.
  double force_limit_N = 25.0;
  double speed_mps = 0.05;  ///< along the push line, > 0
  MoveParams approach;
  double tick_s = 0.01;
  void Validate() const;
};
struct PushResult {
  PushOutcome outcome = PushOutcome::kUnreachable;
  double pushed_m = 0.0;     ///< distance covered along the line
  double max_force_N = 0.0;  ///< largest horizontal force change seen
  Pose2d base;               ///< the base's odometry when the push began
};
/// The rod's poses at the start and the end of a stroke (rod vertical, turned about its axis by
/// the first of a few turns for which both are reachable from base pose X_WB); nullopt when no
/// turn is.
std::optional<std::array<Eigen::Isometry3d, 2>> PushPoses(const Kinematics& kinematics,
                                                          const Eigen::Vector3d& start_W,
                                                          const Eigen::Vector3d& end_W,
                                                          const Pose2d& X_WB,
                                                          const Eigen::VectorXd& q_seed);
/// Pushes with the left rod from start_W to end_W (rod-tip positions, the caller puts them just
/// above the gravel), rod vertical, then retracts up.
PushResult Push(const Robot& robot, const Eigen::Vector3d& start_W, const Eigen::Vector3d& end_W,
                const PushParams& params = {});
/// The rod's tool pose at p_W pointing down, tool x along the horizontal direction dir_W.
Eigen::Isometry3d RodPose(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W);

// ---------------------------------------------------------------------------------------------
struct BasePlacementParams {
  /// Region of W the base may stand in (keeps it clear of the table), metres.
  double min_x_m = -0.4, max_x_m = 0.05;
  double min_y_m = -0.45, max_y_m = 0.45;
  double step_m = 0.05;  ///< grid step, > 0
  /// Required margin of LimitDistance at the found IK solution, in [0, 0.5).
  double min_limit_distance = 0.02;
  /// A cell counts only when the arm also reaches each target moved this far toward and away
  /// from the cell in the plane, metres, >= 0: the base stops within the odometry's drift of the
  /// cell, and the frames taken there place the target anew. 0.03 is about the drift of a 0.5 m
  /// drive at three standard deviations plus a centimetre of re-perception.
  double target_margin_m = 0.03;
  /// Grid cells farther than this from the target (in the plane) are not tried, metres, >= 0;
  /// 0 = all are. The arm's reach: on a large region it saves the IK of cells that cannot reach.
  double max_target_distance_m = 0.0;
  /// Floor-plan boxes of W the base origin may not stand in (a walled bed, say, grown by the
  /// base's radius), each finite and non-empty.
  std::vector<Eigen::AlignedBox2d> keep_out_W = {};
  void Validate() const;
};
/// A base pose (heading kept) inside the region from which the arm reaches X_WT, closest to the
/// current pose; nullopt if there is none. Uses only the kinematics.
std::optional<Pose2d> FindBasePose(const Kinematics& kinematics, ArmSide side,
                                   const Eigen::Isometry3d& X_WT, const Pose2d& current,
                                   const Eigen::VectorXd& q_seed,
                                   const BasePlacementParams& params = {});
/// The same for several tool poses reached in turn from one base pose (a pre-grasp, then the
/// grasp): each one's IK is seeded with the previous one's solution. At least one pose.
std::optional<Pose2d> FindBasePose(const Kinematics& kinematics, ArmSide side,
                                   std::span<const Eigen::Isometry3d> X_WT, const Pose2d& current,
                                   const Eigen::VectorXd& q_seed,
                                   const BasePlacementParams& params = {});
/// A base pose from which the rod reaches the stroke start_W -> end_W (FindBasePose for both ends,
/// with its margin, over the rod's turns), closest to `current`; nullopt if there is none.
std::optional<Pose2d> FindPushBasePose(const Kinematics& kinematics, const Eigen::Vector3d& start_W,
                                       const Eigen::Vector3d& end_W, const Pose2d& current,
                                       const Eigen::VectorXd& q_seed,
                                       const BasePlacementParams& params = {});
/// Whether the tool pose X_WT is reachable from base pose X_WB (IK verdict; q out if given).
bool Reachable(const Kinematics& kinematics, ArmSide side, const Eigen::Isometry3d& X_WT,
               const Pose2d& X_WB, const Eigen::VectorXd& q_seed, Eigen::VectorXd* q = nullptr);

enum class RelocateOutcome { kNotNeeded, kMoved, kNoPlacement, kBaseFailed };
std::string_view ToString(RelocateOutcome o);
/// Moves the base so the arm reaches X_WT (no motion when it already does).
RelocateOutcome RelocateBase(const Robot& robot, ArmSide side, const Eigen::Isometry3d& X_WT,
                             const BasePlacementParams& params = {});

/// Points the head at p_W (Head::LookAt).
bool PointHead(const Robot& robot, const Eigen::Vector3d& p_W);

/// The arms' safe configuration: q_ready (in front, above the bed's walls) and q_safe (out of the
/// camera's view). Robot-specific; the simulated robot gives its own (sim::SafePoses).
struct SafePoseParams {
  Eigen::VectorXd q_ready;
  Eigen::VectorXd q_safe;
  double duration_s = 1.0;  ///< per leg, > 0
  void Validate() const;
};
/// Moves an arm to q_ready then q_safe (q_ready is skipped when empty); false when it did not get
/// to q_safe (MoveJoints).
bool MoveToSafePose(const Robot& robot, ArmSide side, const SafePoseParams& params);

}  // namespace pushgrasp::robot
