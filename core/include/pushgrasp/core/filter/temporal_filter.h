#pragma once
// The spatio-temporal filter over grasp hypotheses (paper III-B, Fig. 3).
//
// The hypotheses of the last kappa frames are accumulated into theta. For each g in theta, theta_g
// holds every hypothesis within eps_T (Euclidean distance of the positions) and eps_A (angular
// distance, below) of g, g itself included. Clusters are the connected components of that
// neighbour relation; each cluster keeps the element that maximises |theta_g| (a medoid-like
// representative: ties go to the smallest summed distance to its neighbours, then to the newest
// frame), and is dropped when that maximum is below l_min. Neighbours are found through a spatial
// hash grid with eps_T cells, so the cost is linear in |theta| for bounded density.
//
// Angular distance: the paper's "minimal absolute rotation around any axis required to transform g
// into g^": the angle of the relative rotation R_g^T R_g^ (geodesic distance on SO(3)). A box is
// symmetric under a half turn about the plane normal, and which of its two equivalent poses S2
// returns depends on the hull, so with `half_turn_symmetric` the distance is the smaller of the
// angles to g^ and to g^ turned by pi about its approach (z) axis. Set it false for a hand whose
// grasp is not symmetric under that half turn and a hypothesis source that breaks the tie.

#include <vector>

#include "pushgrasp/core/grasp/hypotheses.h"

namespace pushgrasp {

struct TemporalFilterParams {
  int kappa = 10;          ///< frames accumulated, >= 1
  double eps_T_m = 0.025;  ///< translation neighbourhood, metres, > 0
  double eps_A_rad = 0.1;  ///< rotation neighbourhood, rad, in (0, pi]
  int l_min = 5;           ///< clusters whose best |theta_g| is below this are dropped, >= 1
  bool half_turn_symmetric = true;

  void Validate() const;
};

/// The geodesic angle between two rotations, optionally modulo a half turn about b's z axis.
float AngularDistance(const Eigen::Matrix3f& R_a, const Eigen::Matrix3f& R_b,
                      bool half_turn_symmetric);

/// An element of the filtered set theta'.
struct FilteredHypothesis {
  GraspHypothesis hypothesis;
  int support = 0;  ///< |theta_g|
  int cluster_size = 0;
  int frame_age = 0;  ///< 0 = from the newest frame
};

/// The filter's state: a ring buffer of the last kappa frames and reusable work buffers.
struct TemporalFilterState {
  std::vector<std::vector<GraspHypothesis>> frames;  ///< ring buffer, size kappa once used
  int newest = -1;                                   ///< index of the newest frame, -1 if none
  int num_frames = 0;                                ///< frames held, <= kappa

  struct Scratch {
    std::vector<const GraspHypothesis*> all;
    std::vector<int> age;
    std::vector<int> support;
    std::vector<float> spread;
    std::vector<int> parent;
    std::vector<int> cell_keys_order;
    std::vector<long long> cell_keys;
    std::vector<int> best;
  } scratch;
};

/// Adds one frame's hypotheses, dropping the oldest frame beyond kappa.
void PushFrame(std::span<const GraspHypothesis> hypotheses, const TemporalFilterParams& params,
               TemporalFilterState* state);

/// Forgets every frame (the scene changed).
void ClearFrames(TemporalFilterState* state);

/// Computes theta' from the frames held, sorted by decreasing support. Reuses `out` storage.
void FilterHypotheses(const TemporalFilterParams& params, TemporalFilterState* state,
                      std::vector<FilteredHypothesis>* out);

}  // namespace pushgrasp
