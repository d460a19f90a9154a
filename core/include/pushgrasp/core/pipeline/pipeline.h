#pragma once
// The pipeline's decision state machine (paper Fig. 2): a pure "observe -> decide" step. Frames
// (after S1 and S2) and action outcomes go in, the next action comes out; the loop that carries
// the actions out through the robot interfaces lives in robot/. Every decision carries its reason.
//
// Choices where the paper is silent:
// - The kappa-frame buffer is cleared after every action (grasps that fail usually move the
//   stone too), and a decision waits for `fresh_frames` new frames, so theta' only ever holds
//   hypotheses of the current scene.
// - Segments are matched across frames by their box centres in W (within `heavy_match_m`): that
//   is how a segment marked too heavy is recognised and avoided later, and how a segment seen
//   over several frames is told from noise.
// - "Too large to grasp" (case 2) means a box verdict of too_wide or too_tall; too_small boxes are
//   noise: they count as no segment, and a hypothesis of theta' belongs to the nearest segment
//   that is not too small.
// - The segments a decision sees come from all frames since the last action, not the newest
//   alone: see `min_segment_frames`.
// - theta_failed forgets the failures within eps_discard of a push's stroke once the push is done:
//   the stroke moved what lay there (pushes go toward the centre, where the old failures gather).
// - No push drives a stone into a segment marked too heavy that is in view (PlanPush's
//   obstacles), and a push of a graspable stone not into one too large to grasp either; a segment
//   whose every push would is left, and when nothing else is left the run stops saying so. A
//   border push that cannot keep clear marks its segment too heavy at once.
// - A graspable-sized segment none of theta' belongs to (the filter never confirmed it) is pushed
//   through its centre when neither case applies, rather than ending the run beside it.
// - Views (beyond the paper, for sites larger than one view): a view is empty when a decision there
//   saw no segment that can be grasped or pushed (segments marked too heavy do not count) since
//   the last action that could have changed it: an action changes the views whose coverage lies
//   within `action_reach_m` of its footprint (every view when no coverage is given). A view whose
//   segments are all blocked is done but not empty. Scans go to the next view in the planned order
//   that is neither; the run ends when every view is: kWorkspaceEmpty when all are empty, else
//   kNothingToDo.
// - The site memory (SiteMemory) keeps what was seen where in W across views and base moves; its
//   marks match a position within a tolerance that grows with the metres driven since the mark
//   (odometry drifts with the distance travelled). A segment too large to grasp also matches a
//   too-heavy mark when either's box centre lies in the other's footprint: a boulder seen from
//   another side shows another part of itself, its box centre many centimetres away.
// - A closer look (beyond the paper): a view holding persistent segments too small or with too few
//   points to confirm gets one more look at such a spot from closer (kLook) before it is empty;
//   one look per spot, at most `look.max_per_view` per view between actions.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/core/action/selection.h"
#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/push/push.h"
#include "pushgrasp/core/random.h"

namespace pushgrasp {

/// How the site memory matches positions across views and base moves.
struct SiteMemoryParams {
  /// A mark matches a position within match_m + drift_per_m * (metres driven since the mark),
  /// capped at max_match_m (metres, 0 < match_m <= max_match_m; drift_per_m >= 0). match_m is
  /// heavy_match_m's default; drift_per_m is three standard deviations of the simulated odometry
  /// (0.01 m per metre travelled per axis and 0.005 rad per metre at a 1 m lever arm:
  /// 3 * sqrt(2 * 0.01^2 + 0.005^2) = 0.046); max_match_m keeps neighbouring stones apart.
  double match_m = 0.04;
  double drift_per_m = 0.046;
  double max_match_m = 0.12;
  void Validate() const;
};

/// When a view gets a closer look before it is called empty.
struct CloserLookParams {
  bool enabled = true;
  /// Looks per view between two actions, >= 0.
  int max_per_view = 2;
  /// A spot is worth a look when a segment too small to confirm (box verdict too_small or
  /// too_few_points) lies there in at least this many frames since the last action (>= 1) ...
  int min_frames = 2;
  /// ... and is at least this wide in both directions of the plane, metres, >= 0: a sliver of a
  /// few millimetres is gravel relief, not the top of a stone.
  double min_width_m = 0.01;
  void Validate() const;
};

struct PipelineParams {
  TemporalFilterParams filter;
  SelectionParams selection;
  PushPlannerParams push;
  /// New frames a decision waits for after an action, >= 1; kappa by default (a full buffer).
  int fresh_frames = 10;
  /// Stop after this many grasp and push actions, >= 1.
  int max_actions = 40;
  /// Stop after this many samples; 0 = until the workspace is empty.
  int target_samples = 0;
  /// Views the scanning strategy has (>= 1): the workspace is empty when all of them were seen
  /// without a segment since the last action that could have changed them.
  int num_views = 1;
  /// The part of the workspace each view covers (floor plan of W): num_views boxes, or none (then
  /// every action may have changed every view).
  std::vector<Eigen::AlignedBox2d> view_coverage_W;
  /// Per view, the view of the same part of the workspace from the bed's other side (an index
  /// into the views), or -1; empty, or num_views entries. A view that is some view's other side
  /// is on demand: not in the scan order and not needed for the workspace to be empty. The scan
  /// goes there from its view when that view holds a segment marked too heavy and nothing can be
  /// done there (a boulder hides what lies behind it from one side, not from both), unless the
  /// robot has just come from it. Not in the paper.
  std::vector<int> other_side_view;
  /// An action changes the views whose coverage lies within this of its footprint (the grasp
  /// position, the push stroke), metres, >= 0: a grasp or push disturbs its surroundings.
  double action_reach_m = 0.1;
  SiteMemoryParams site;
  CloserLookParams look;
  /// A segment counts when segments were seen within heavy_match_m of its box centre in at least
  /// this many of the frames since the last action, in [1, fresh_frames]: a noise cluster shows
  /// in one frame, while a low stone's segment stays but drops below the size or point limits in
  /// some frames. A decision sees the counted segments of the newest frame holding one that is not
  /// too small; a view is empty when no frame does.
  int min_segment_frames = 3;
  bool allow_push = true;      ///< ablation "no pushing" when false
  bool border_push = true;     ///< ablation "no border push" when false
  bool failure_memory = true;  ///< ablation "no failure memory" when false (theta_failed unused)
  /// A stone pushed toward the centre (case 1) keeps clear of the segments too large to grasp as
  /// well as of the too-heavy ones: an unmarked boulder, or a pile it would rejoin.
  bool avoid_large_segments = true;
  /// Segments whose box centres are this close (in the plane) are one segment (across frames,
  /// and for the too-heavy ones), metres, > 0.
  double heavy_match_m = 0.04;
  /// Centre of the workspace in W: pushes go toward it.
  Eigen::Vector3d workspace_centre_W = {0.75, 0.0, 0.75};
  /// Where the rod may come down (floor plan of W), see PlanPush; unset = anywhere.
  std::optional<Eigen::AlignedBox2d> push_area_W;
  std::uint64_t seed = 1;
  void Validate() const;
};

/// One perceived frame, after S1 and S2, with everything in or convertible to W.
struct Observation {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  const SegmentationResult* segmentation = nullptr;  ///< required
  const GraspResult* grasps = nullptr;               ///< required, poses in the camera frame
  int view = 0;                                      ///< which scanning view it came from
};

/// kLook: a closer look at Decision::look_at_W before the view is called empty.
enum class ActionType { kObserve, kGrasp, kPush, kScan, kStop, kLook };
enum class StopReason {
  kNone,
  kTargetReached,
  kWorkspaceEmpty,
  kActionBudget,
  kNothingToDo,
  /// Set by the loop, not by Decide: the robot could not carry out an action, or its camera gave
  /// no usable frame.
  kRobotFault,
};
std::string_view ToString(ActionType type);
std::string_view ToString(StopReason reason);

/// Where a decision's time went, wall-clock milliseconds (the split of the paper's IV-D).
struct DecisionTiming {
  double filter_ms = 0.0;            ///< theta' from the kappa-frame buffer (temporal filter)
  double action_selection_ms = 0.0;  ///< S3: theta_exec (failure memory, IK, base placement)
  double grasp_selection_ms = 0.0;   ///< S4's choice among theta_exec
  double push_generation_ms = 0.0;   ///< S5: planning the push (0 unless kPush)
};

struct Decision {
  ActionType type = ActionType::kObserve;
  StopReason stop = StopReason::kNone;
  std::string reason;
  GraspHypothesis grasp;                                ///< kGrasp: pose X_FG in W
  PushPlan push;                                        ///< kPush
  int next_view = 0;                                    ///< kScan: the view to move to
  Eigen::Vector3d look_at_W = Eigen::Vector3d::Zero();  ///< kLook: the spot to look at closer
  GraspSelection selection;  ///< the S3 result the decision came from (kGrasp, kPush)
  DecisionTiming timing;
};

enum class GraspReport { kCollected, kFailed };
/// How a push ended: done, stopped on a high force, or out of the rod's reach (its start lies in a
/// wall, say). Both failures lead to the border push, then mark the segment to be avoided.
enum class PushReport { kDone, kTooHeavy, kUnreachable };

/// What the run has done so far.
struct ActionCounts {
  int actions = 0;  ///< grasps + pushes
  int grasps = 0;
  int grasp_failures = 0;
  int pushes = 0;
  int push_failures = 0;  ///< pushes stopped on force (or unreachable)
  int border_pushes = 0;  ///< pushes of kind kBorder, done or not
  int samples = 0;        ///< grasps reported collected
};

/// One frame's segments as push targets in W, with their box verdicts.
struct RecentSegments {
  std::vector<PushTarget> targets;
  std::vector<BoxVerdict> verdicts;
  /// Centres in W of the frame's segments too small or with too few points to confirm, at least
  /// CloserLookParams::min_width_m wide (the spots a closer look may confirm).
  std::vector<Eigen::Vector3d> unconfirmed_W;
};

/// kUnreachable: a grasp spot the base relocated for without getting the arm to reach it; its
/// hypotheses are not chosen again (as if near a failed grasp, but no grasp was tried) until a
/// push moves what lies there.
enum class SiteMarkKind { kSegment, kTooHeavy, kFailedGrasp, kCollected, kLooked, kUnreachable };
std::string_view ToString(SiteMarkKind kind);

/// A footprint in the floor plan of W: a rectangle about centre_W, its length axis at yaw_rad.
struct FloorRect {
  Eigen::Vector2d centre_W = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector2d half_extent_m = Eigen::Vector2d::Zero();  ///< along the length and width axes
  /// p_W lies in the rectangle grown by grow_m (>= 0) on every side.
  bool Contains(const Eigen::Vector2d& p_W, double grow_m = 0.0) const;
};

/// One thing the robot noted about the site, at a position in W (odometry frame).
struct SiteMark {
  SiteMarkKind kind = SiteMarkKind::kSegment;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  /// kTooHeavy: the footprint of the segment marked (absent for marks noted without one).
  std::optional<FloorRect> footprint_W;
  double odometer_m = 0.0;  ///< SiteMemory::odometer_m when it was (last) noted
  int view = 0;             ///< the view it was noted from
};

/// A memory of the site in W, kept across views and base moves (never cleared by a run).
struct SiteMemory {
  std::vector<SiteMark> marks;
  double odometer_m = 0.0;  ///< metres the base has driven (ReportDrive)
};

/// The tolerance within which `mark` matches a position now (SiteMemoryParams).
double MatchTolerance(const SiteMark& mark, double odometer_m, const SiteMemoryParams& params);
/// The mark of `kind` matching p_W (in the plane) nearest to it; nullptr when none does.
const SiteMark* FindMark(const SiteMemory& memory, SiteMarkKind kind, const Eigen::Vector3d& p_W,
                         const SiteMemoryParams& params);
/// Notes p_W: refreshes the matching mark of `kind` (position, odometer, view, and the footprint
/// when one is given), else adds one.
void NoteMark(SiteMemory* memory, SiteMarkKind kind, const Eigen::Vector3d& p_W, int view,
              const SiteMemoryParams& params,
              const std::optional<FloorRect>& footprint_W = std::nullopt);

/// What the pipeline knows of one view.
enum class ViewStatus {
  kUnseen,   ///< not decided on since the last action that could have changed it
  kEmpty,    ///< seen without a segment that can be grasped or pushed
  kBlocked,  ///< seen with segments, none of which can be grasped or pushed (done, not empty)
};
std::string_view ToString(ViewStatus status);

/// The pipeline's mutable state, explicit.
struct PipelineState {
  TemporalFilterState filter;
  std::vector<Eigen::Vector3d> failed_W;     ///< theta_failed (grasp positions)
  std::vector<Eigen::Vector3d> too_heavy_W;  ///< box centres of segments marked too heavy
  /// The segments (in W) of the frames since the last action, the newest fresh_frames of them.
  std::vector<RecentSegments> recent;
  /// The segments the last decision saw (see PipelineParams::min_segment_frames) and their box
  /// verdicts.
  std::vector<PushTarget> targets;
  std::vector<BoxVerdict> verdicts;
  std::optional<PushTarget> border_pending;         ///< a first push on this segment failed
  PushReport border_cause = PushReport::kTooHeavy;  ///< how that first push failed
  int fresh_frames = 0;
  ActionCounts counts;
  int views_seen_empty = 0;  ///< views whose status is kEmpty or kBlocked
  int current_view = 0;
  /// One per view (num_views; MakePipelineState sizes it).
  std::vector<ViewStatus> view_status;
  SiteMemory site;
  int looks_in_view = 0;  ///< closer looks in the current view since the last action or scan
  /// The base relocated for a grasp and has not returned to the view's pose: the view is not
  /// called empty from there (Decide asks to scan the current view again instead).
  bool away_from_view = false;
  /// The view the last scan came from, -1 after an action.
  int came_from_view = -1;
  Rng rng{1};
};

/// A fresh state for `params` (seeded RNG).
PipelineState MakePipelineState(const PipelineParams& params);

/// Takes one frame: S2's hypotheses (moved to W) into the temporal filter, its segments as push
/// targets into `recent`. A frame whose segmentation status is not kOk (no valid depth, no support
/// plane) says nothing about the workspace and is ignored: it is not one of the fresh frames a
/// decision waits for, so a blind camera never makes a view look empty. Throws
/// std::invalid_argument when the observation lacks its results.
void Observe(const Observation& obs, const PipelineParams& params, PipelineState* state);

/// The next action, from the state only (S3, S4's choice, S5 planning, scanning, stopping).
Decision Decide(const PipelineParams& params, const ReachabilityModel& reachability,
                PipelineState* state);

/// Outcomes of the actions Decide asked for.
void ReportGrasp(const GraspHypothesis& grasp_W, GraspReport outcome, const PipelineParams& params,
                 PipelineState* state);
void ReportPush(const PushPlan& plan, PushReport outcome, const PipelineParams& params,
                PipelineState* state);
/// The robot moved to `view` (after a kScan).
void ReportScan(int view, PipelineState* state);
/// The base drove `driven_m` metres (>= 0) for any reason (a scan, a relocation, a closer look):
/// the site memory's odometer advances, and the frames so far are stale (taken from elsewhere,
/// and odometry drifted): the next decision waits for fresh ones.
void ReportDrive(double driven_m, PipelineState* state);
/// The base relocated (theta_reloc) away from the current view's pose; ReportScan ends that.
void ReportRelocation(PipelineState* state);
/// Relocating for `grasp_W` (pose in W) did not bring it within the arm's reach (the base stopped
/// short, or no pose reached it from there): its spot is marked kUnreachable.
void ReportUnreachable(const GraspHypothesis& grasp_W, const PipelineParams& params,
                       PipelineState* state);
/// The robot looked closer at `spot_W` (after a kLook): the spot is marked, the frames so far are
/// stale.
void ReportLook(const Eigen::Vector3d& spot_W, const PipelineParams& params, PipelineState* state);

}  // namespace pushgrasp
