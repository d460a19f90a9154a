#pragma once
// S3 and the grasp choice of S4 (paper III-C, III-D): which elements of the filtered set theta'
// are executable, and which one to grasp.
//
// theta_exec = theta' minus the hypotheses within eps_discard of any failed grasp, minus the
// kinematically unreachable ones. theta_exec splits into theta_noreloc (reachable from the current
// base pose) and theta_reloc (reachable after a base move); theta_reloc is considered only when
// theta_noreloc is empty, and within the considered set the hypothesis with the largest distance
// to the joint limits along its whole trajectory wins (with prefer_short_side, among those that
// close across their footprint's short side when there are any).

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "pushgrasp/core/filter/temporal_filter.h"

namespace pushgrasp {

/// What the robot side knows about one grasp pose (the kinematics live outside core).
struct Reachability {
  bool reachable = false;         ///< from the current base pose
  bool needs_relocation = false;  ///< reachable only after moving the base
  /// Minimum over the grasp trajectory of the normalised distance to the joint limits (0 at a
  /// limit, 0.5 at mid-range); larger is smoother.
  double limit_distance = 0.0;
  /// When needs_relocation: the base pose the robot side found for it (x, y in W, metres; yaw,
  /// radians); the loop drives there.
  std::optional<Eigen::Vector3d> base_xy_yaw;
};

/// The robot's answer to "can the hand reach this grasp pose X_WG?".
class ReachabilityModel {
 public:
  virtual ~ReachabilityModel() = default;
  virtual Reachability Check(const Eigen::Isometry3d& X_WG) const = 0;
};

struct SelectionParams {
  /// The paper's eps_discard: hypotheses closer than this to a failed grasp are not executed
  /// again, metres, >= 0.
  double eps_discard_m = 0.05;
  /// Beyond the paper: within the considered set, hypotheses that close across the footprint's
  /// short side come first (then the joint-limit distance decides). Such a hypothesis closes
  /// within short_side_max_angle_rad of the width axis (in [0, pi/2]) of a footprint at least
  /// short_side_min_aspect times as long as wide (>= 1) and at most short_side_max_height_m tall
  /// (metres, > 0): a low stone slips out of fingers closing along its length, while in a pile
  /// closing across the short side puts the fingers' span across the neighbours. Off (the
  /// paper's rule): what it does on E1 is in docs/RESULTS.md.
  bool prefer_short_side = false;
  double short_side_max_angle_rad = 0.5;
  double short_side_min_aspect = 1.15;
  double short_side_max_height_m = 0.03;
  /// Beyond the paper: the sweeping hand shoves a stone it does not lift along +x_G, its
  /// closing direction (docs/RESULTS.md, E1): toward the workspace centre it can be grasped
  /// again, away it ends at a wall, and into a boulder it is pinned. So a
  /// hypothesis is replaced by its rotation by pi about z_G (when that one is executable) when
  /// a segment too large to grasp lies within shove_obstacle_m (metres, >= 0) of it ahead of
  /// +x_G and none behind, or, with no such segment on one side only, when the centre lies more
  /// than close_toward_centre_min_m (metres, >= 0) behind +x_G. Uses SelectGrasp's
  /// surroundings; false is the paper's rule.
  bool close_toward_centre = true;
  double close_toward_centre_min_m = 0.02;
  double shove_obstacle_m = 0.2;
  void Validate() const;
};

enum class CandidateStatus {
  kExecutable,
  kNearFailed,   ///< within eps_discard of an element of theta_failed
  kUnreachable,  ///< neither from here nor after a base move
};
std::string_view ToString(CandidateStatus status);

struct Candidate {
  FilteredHypothesis hypothesis;  ///< pose in W
  CandidateStatus status = CandidateStatus::kUnreachable;
  Reachability reach;  ///< filled for the hypotheses not near a failed grasp
  /// The hypothesis is theta''s element rotated by pi about z_G (close_toward_centre).
  bool flipped = false;
};

struct GraspSelection {
  std::vector<Candidate> candidates;  ///< theta', in its order, annotated
  int chosen = -1;                    ///< index into candidates; -1 when theta_exec is empty
  int num_executable = 0;             ///< |theta_exec|
  int num_reachability_checks = 0;
  /// Wall-clock milliseconds building theta_exec (failure memory, then the reachability checks
  /// with their IK and base placement: the paper's "action selection") ...
  double exec_ms = 0.0;
  /// ... and choosing among it (theta_noreloc first, largest limit distance: "grasp selection";
  /// the limit distances come with the reachability checks' IK, so this is only the comparison).
  double choice_ms = 0.0;
};

/// What close_toward_centre turns the hand by (in W); without a centre it does nothing.
struct GraspSurroundings {
  std::optional<Eigen::Vector3d> centre_W;
  std::vector<Eigen::Vector3d> obstacles_W;  ///< centres of segments too large to grasp
};

/// S3 + S4's choice over theta' (poses in W). `failed_W` holds the positions of theta_failed.
GraspSelection SelectGrasp(std::span<const FilteredHypothesis> theta_prime_W,
                           std::span<const Eigen::Vector3d> failed_W,
                           const ReachabilityModel& reachability, const SelectionParams& params,
                           const GraspSurroundings& around = {});

}  // namespace pushgrasp
