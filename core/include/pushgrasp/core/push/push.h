#pragma once
// S5: pushing actions toward the workspace centre (paper III-E).
//
// Case 1 (theta' non-empty, theta_exec empty): push the segment of a random element of theta'
// through its box centre, toward the centre, to move and turn it. Case 2 (segments too large to
// grasp): push through a random point of a random segment, toward the centre, to split a pile.
// After a push aborted on force: a second push on the same segment that only crosses its border.
// All three are straight strokes of the rod tip just above the support plane, starting outside
// the segment's footprint; against a wall the stroke turns until it starts where the rod fits.
// Not in the paper: a stroke never drives the stone into an obstacle (a segment marked too
// heavy). The corridor the footprint sweeps must stay clear of every obstacle's footprint; the
// stroke turns away from the centre direction until it is, if need be all the way round (the
// stone is then pushed away from the boulder); with no clear direction the plan is `blocked`.

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "pushgrasp/core/grasp/box_fit.h"
#include "pushgrasp/core/random.h"

namespace pushgrasp {

/// A segment as S5 sees it.
struct PushTarget {
  int segment_id = 0;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< its support-plane frame in W
  OrientedBox box;                                         ///< its box in P
  /// A sample of its points projected on the plane (x, y in P): where case 2 may push through.
  std::vector<Eigen::Vector2f> footprint_P;
};

/// Not given by the paper; chosen for 3–8 cm stones and a rod of about 1 cm.
struct PushPlannerParams {
  /// Stroke beyond the point pushed through, metres, > 0: a stone of 8 cm moves clear of a pile.
  double push_length_m = 0.10;
  /// The stroke starts this far outside the footprint, so the rod comes down on free gravel, > 0.
  double approach_m = 0.04;
  /// Rod-tip height above the support plane, metres, >= 0: below the 1.2 cm of the smallest
  /// stones' half height, above most pebbles.
  double tip_height_m = 0.01;
  /// The border push overlaps the footprint by this much, metres, > 0 (a stone's half width); a
  /// footprint whose half width is less than twice this is overlapped by half its half width.
  double border_depth_m = 0.02;
  /// A segment closer than this to the workspace centre is pushed in a random direction, metres.
  double centre_tolerance_m = 0.03;
  /// A stroke that would start outside PlanPush's area (the stone lies against a wall) turns
  /// away from the centre direction, alternately to either side in steps of max_turn_rad /
  /// turn_steps, until it starts inside; if none does, the straight stroke is kept (and fails on
  /// the wall, which the pipeline then escalates). Radians in [0, pi]; pi/2 = along the wall.
  double max_turn_rad = 1.5707963267948966;
  int turn_steps = 3;  ///< >= 1
  /// Obstacles' footprints are grown by this margin before the corridor test, metres, >= 0.
  double obstacle_clearance_m = 0.01;
  void Validate() const;
};

enum class PushKind {
  kMoveObject,  ///< case 1, through the box centre
  kSplit,       ///< case 2, through a random point of the segment
  kBorder,      ///< the second push after a force abort: only the segment's border
};
std::string_view ToString(PushKind kind);

struct PushPlan {
  PushKind kind = PushKind::kMoveObject;
  int segment_id = 0;
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();    ///< rod-tip start
  Eigen::Vector3d end_W = Eigen::Vector3d::Zero();      ///< rod-tip end
  Eigen::Vector3d through_W = Eigen::Vector3d::Zero();  ///< the point of the segment aimed at
  /// Every direction's corridor (or start) meets an obstacle: not to be executed. The stroke is
  /// then the straight one, for the log.
  bool blocked = false;
};

/// Throws std::invalid_argument naming `field` unless area_W is unset or has finite corners with
/// max > min.
void ValidatePushArea(const std::optional<Eigen::AlignedBox2d>& area_W, const char* field);

/// Plans one push of `target` toward `centre_W` (projected on the segment's plane). Random choices
/// (the point for kSplit, the side for kBorder, the direction near the centre) come from `rng`.
/// `area_W` is the floor plan of W (x, y) where the rod may come down, e.g. the bed's interior
/// less the rod's radius; unset = anywhere. `obstacles` are segments the stone must not be
/// pushed into (their box footprints, on their planes, are compared in the x, y of W).
PushPlan PlanPush(const PushTarget& target, PushKind kind, const Eigen::Vector3d& centre_W,
                  const PushPlannerParams& params, Rng* rng,
                  const std::optional<Eigen::AlignedBox2d>& area_W = std::nullopt,
                  std::span<const PushTarget> obstacles = {});

/// Whether a push of `target` along `plan` keeps clear of `obstacle` (x, y of W): the rod's start
/// lies outside the obstacle's footprint grown by `clearance_m`, and so does the footprint swept
/// from where the rod first meets it to the end of the stroke; a stone already within the
/// clearance may move along the obstacle or away from it, never closer.
bool CorridorClear(const PushTarget& target, const PushPlan& plan, const PushTarget& obstacle,
                   double clearance_m);

}  // namespace pushgrasp
