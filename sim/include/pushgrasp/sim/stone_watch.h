#pragma once
// Scoring only, never an input to the pipeline: notices, step by step, when a stone is lost (falls
// off the bed, out of the container or out of the hand, below the gravel's level) and where it
// was before, so a trial's missing stones can be traced to the action that lost them.

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {

/// Where a stone is, from the ground truth.
enum class StonePlace {
  kBed,        ///< StoneTruth::in_workspace: over the bed's inner area
  kContainer,  ///< in a container (the robot's or the world's)
  kElsewhere,  ///< in the hand, in flight, or on a wall's top: not yet lost
  kLost,       ///< centre below the gravel's level outside the bed: on the table or the floor
};
std::string_view ToString(StonePlace place);

struct StoneWatchParams {
  /// A stone is lost when its centre is this far below the bed's mean gravel top (BedParams::
  /// surface_z_m), metres, > 0. A stone on the bed never sinks this deep; the table and the floor
  /// lie lower.
  double lost_below_bed_m = 0.05;
  void Validate() const;
};

/// One lost stone.
struct StoneLoss {
  int stone = 0;                                  ///< StoneTruth::index
  StonePlace from = StonePlace::kBed;             ///< its last place on the bed or in a container
  double left_s = 0.0;                            ///< simulated time when it left that place, s
  double lost_s = 0.0;                            ///< simulated time when it was first seen lost, s
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< its centre then, W
};

/// Follows every stone's place across calls; see Update.
class StoneWatch {
 public:
  explicit StoneWatch(double bed_surface_z_m, const StoneWatchParams& params = {});
  /// The place of one stone; `in_robot_container` from SimRobot::StonesInContainer.
  StonePlace Classify(const StoneTruth& stone, bool in_robot_container) const;
  /// Classifies the stones of `truth` at its time and returns those lost since the previous call,
  /// each stone once (a stone that comes back and is lost again is reported again).
  std::vector<StoneLoss> Update(const GroundTruth& truth,
                                const std::vector<int>& in_robot_container);

 private:
  struct Track {
    StonePlace settled = StonePlace::kBed;  // last kBed or kContainer
    double left_s = 0.0;                    // last time there, or when first seen
    bool lost = false;
  };
  double lost_below_z_m_;
  std::vector<Track> tracks_;
};

}  // namespace pushgrasp::sim
