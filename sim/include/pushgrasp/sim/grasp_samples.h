#pragma once
// Grasp hypotheses on the simulated bed, as S2 and the temporal filter would hand them to S3, for
// benchmarks and tests of the action selection (S3) without rendering and segmenting a scene of
// that many stones: boxes of the paper's 3-8 cm stones lying on the gravel anywhere on the bed,
// each with a random yaw, approached from above (G's z axis pointing down, W).

#include <cstdint>
#include <vector>

#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {

struct BedGraspSampleParams {
  /// Smallest distance of a box centre from the bed's inner walls, metres, >= 0.
  double margin_m = 0.04;
  /// Box extents (width, length, height) drawn uniformly in [min_size_m, max_size_m], metres,
  /// 0 < min_size_m <= max_size_m.
  double min_size_m = 0.03;
  double max_size_m = 0.08;
  /// Support |theta_g| of every hypothesis (the filter's l_min is 5), >= 1.
  int support = 10;
  std::uint64_t seed = 1;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// `count` (>= 0) hypotheses with poses in W on `bed`. Deterministic in params.seed; the first n
/// of a larger count are the n of a smaller one.
std::vector<FilteredHypothesis> BedGraspHypotheses(const BedParams& bed, int count,
                                                   const BedGraspSampleParams& params = {});

}  // namespace pushgrasp::sim
