#pragma once
// The closed loop of paper Fig. 2 on any robot behind the interfaces: perceive (S1, S2 and the
// temporal filter, frame after frame), decide (core's pipeline: S3, S4's choice, S5 planning,
// scanning, stopping), act (the skills), report the outcome, repeat. The decisions come from
// sensors only.
//
// On a real robot S1/S2 run in their own thread beside S3-S5, as in the paper; this loop is
// sequential: it grabs a frame whenever a decision waits for one (on a simulator, time only moves
// while the robot acts or waits for a frame).

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "pushgrasp/core/perception/segmentation.h"
#include "pushgrasp/core/perception/workspace.h"
#include "pushgrasp/core/pipeline/pipeline.h"
#include "pushgrasp/core/scan/scan_views.h"
#include "pushgrasp/robot/interfaces.h"
#include "pushgrasp/robot/kinematics.h"
#include "pushgrasp/robot/skills.h"

namespace pushgrasp::robot {

/// One view of the scanning strategy: where the base stands and where the head looks, and the
/// part of the workspace it covers (unset: the view does not say).
struct ScanView {
  Pose2d base;
  Eigen::Vector3d look_at_W = Eigen::Vector3d::Zero();
  std::optional<Eigen::AlignedBox2d> coverage_W = std::nullopt;
};

/// The views of PlanScanViews as ScanViews, in order.
std::vector<ScanView> ToScanViews(const std::vector<PlannedView>& planned);

/// How the loop takes a closer look (PipelineParams::look decides when).
struct CloserLookMoveParams {
  /// The base drives toward the spot until the camera is this far from it in the plane, metres,
  /// > 0 (the head then looks at the spot) ...
  double camera_distance_m = 0.45;
  /// ... but by no more than this, metres, >= 0 (0: only the head turns to the spot).
  double max_advance_m = 0.3;
  /// The camera's position in the base frame (x forward), metres: ScanViewParams::camera_B.
  Eigen::Vector3d camera_B = {0.1, 0.0, 1.6};
  void Validate() const;
};

/// The base pose for a closer look at spot_W from `from` (heading kept): moved toward the spot
/// along the line from the camera to it, by at most max_advance_m, and kept inside the placement
/// region of `placement`.
Pose2d CloserLookPose(const Pose2d& from, const Eigen::Vector3d& spot_W,
                      const CloserLookMoveParams& params, const BasePlacementParams& placement);

struct CollectionParams {
  PipelineParams pipeline;
  GraspParams grasp;
  SweepGraspParams sweep;
  TransportParams transport;
  PushParams push;
  BasePlacementParams placement;
  SafePoseParams safe_right;  ///< the hand arm's safe motion (robot-specific)
  SafePoseParams safe_left;   ///< the rod arm's
  /// The area of interest: points outside it are removed from every frame before S1.
  std::optional<WorkspaceRegion> workspace;
  /// The walls round the workspace, when the map has them: once the base has driven
  /// refit_after_m since the start, every frame's crop follows the wall tops (FitBedWalls)
  /// instead of the odometry alone, so the walls stay out of the crop after a long drive.
  std::optional<BedWalls> walls;
  WallFitParams wall_fit;
  double refit_after_m = 0.5;  ///< metres, >= 0
  /// The views of the workspace, >= 1; the run starts at the first. When every view has its
  /// coverage and pipeline.view_coverage_W is empty, the loop gives the pipeline those coverages.
  std::vector<ScanView> views;
  /// The bed's outer floor plan in W, when the base may drive round it: a base move whose
  /// straight line would cross it goes round it (RouteAround) instead. Unset: straight lines.
  std::optional<Eigen::AlignedBox2d> drive_around_W;
  /// How far from that box the base origin drives when going round it, metres, > 0: the robot's
  /// footprint radius (base, arms at their safe poses, the container on its back) and a margin.
  double drive_clearance_m = 0.5;
  CloserLookMoveParams look;
  /// The carry path of a lifted stone in the base frame B (the container rides on the base): tool
  /// poses the hand passes through, the last one where it releases the stone; >= 1 pose.
  std::vector<Eigen::Isometry3d> carry_path_B = {Eigen::Isometry3d::Identity()};
  /// Seconds the camera waits between frames (its frame period), > 0.
  double frame_period_s = 1.0 / 15.0;
  /// A decision that has waited this many frames without an action is an error, and this many
  /// frames in a row without a support plane (no valid depth, say) stop the run with
  /// StopReason::kRobotFault, >= 1.
  int max_frames_per_decision = 100;
  /// A grasp whose base relocation stops short is not tried: the loop goes back to the view and
  /// perceives again. This many base moves that stopped short without an action between them stop
  /// the run with StopReason::kRobotFault; also the most relocations, spot to spot, before the
  /// loop goes back to the view, >= 1.
  int max_base_failures = 3;
  void Validate() const;
};

/// What the loop reports as it goes (logs, pictures, progress). All optional.
class CollectionObserver {
 public:
  virtual ~CollectionObserver() = default;
  /// Every frame: the camera frame, its cloud, S1's and S2's results.
  virtual void OnFrame(const CameraFrame&, const PointCloud&, const SegmentationResult&,
                       const GraspResult&) {}
  /// A decision other than kObserve: the action's index, the decision, the state it came from and
  /// the milliseconds Decide took.
  virtual void OnDecision(int, const Decision&, const PipelineState&, double) {}
  /// After a grasp: the skill's result, the transport's (when the stone was lifted), the report.
  virtual void OnGrasp(int, const GraspSkillResult&, const TransportResult*, GraspReport) {}
  /// After a push: the skill's result and the report.
  virtual void OnPush(int, const PushResult&, PushReport) {}
};

struct CollectionResult {
  StopReason stop = StopReason::kNone;
  std::string stop_detail;
  ActionCounts counts;  ///< samples: collected according to the robot's own sensors
  int too_heavy = 0;    ///< segments marked too heavy (to be avoided)
  int scans = 0;
  int frames = 0;
  int relocations = 0;     ///< base moves to reach a grasp (theta_reloc) or a push, done or not
  int looks = 0;           ///< closer looks
  double driven_m = 0.0;   ///< metres the base drove (odometry, straight lines between poses)
  double driving_s = 0.0;  ///< seconds spent in base moves (Robot::clock)
  std::vector<ViewStatus> view_status;  ///< per view, at the end
  /// The crop's last offset from the wall fit (CollectionParams::walls), metres in W.
  Eigen::Vector2d crop_offset_W = Eigen::Vector2d::Zero();
  int wall_fits = 0;                ///< frames whose crop followed the walls
  SiteMemory site;                  ///< the site memory at the end
  std::vector<double> planning_ms;  ///< Decide time of every action
};

/// The reachability the pipeline asks for, answered with the robot's kinematics: IK for the
/// pre-grasp and the grasp pose (and their half-turned twins, which the sweeping grasp accepts),
/// from the current base pose, else from a base pose FindBasePose finds for both (with its
/// target margin), which the answer carries (Reachability::base_xy_yaw).
class KinematicsReachability final : public ReachabilityModel {
 public:
  KinematicsReachability(const Robot& robot, const SweepGraspParams& sweep,
                         const BasePlacementParams& placement);
  Reachability Check(const Eigen::Isometry3d& X_WG) const override;

 private:
  const Robot& robot_;
  SweepGraspParams sweep_;
  BasePlacementParams placement_;
};

/// The waypoints of a base move from `from` to `to` round the floor-plan box `box_W`, the last
/// one `to`: just `to` when the straight line does not pass through the box's inside; else out
/// to a lane `clearance_m` beyond one of the box's sides (straight across, the heading kept),
/// along it (turning to to's heading) and in to `to`, by the shortest such lane whose legs stay
/// out of the box. A move with no such lane (an end inside the box) is the straight line.
std::vector<Pose2d> RouteAround(const Pose2d& from, const Pose2d& to,
                                const Eigen::AlignedBox2d& box_W, double clearance_m);

/// Sets params->views to the planned views, and pipeline.num_views and pipeline.view_coverage_W to
/// match.
void SetScanViews(const std::vector<PlannedView>& planned, CollectionParams* params);

/// Runs the loop until the pipeline stops, or with StopReason::kRobotFault when an arm cannot get
/// back to its safe pose (it would hide the workspace; one retry), the camera gives
/// max_frames_per_decision frames in a row without a support plane (those frames are skipped, not
/// decided on), or the base stops short max_base_failures times in a row. A stone counts as
/// collected only when the grasp lifted it and the carry delivered it, both judged from the
/// hand's sensors. A grasp chosen from theta_reloc (SelectGrasp takes it only when theta_noreloc is
/// empty) is not executed on the pose it was seen from: the base relocates, the head looks at the
/// spot, and the next decision is made on fresh frames from there (odometry drifted on the way).
/// When the fresh frames still put the same spot out of reach, or the base stopped short, the spot
/// is reported unreachable (ReportUnreachable) and the base goes back to the view.
/// Every base move (scan, relocation, closer look, return to the view) is reported to the
/// pipeline (ReportDrive) and counted. Throws std::invalid_argument for bad params and
/// std::runtime_error when a decision waits for usable frames forever.
CollectionResult RunCollection(const Robot& robot, Segmenter& segmenter,
                               const CollectionParams& params, CollectionObserver* observer);

}  // namespace pushgrasp::robot
