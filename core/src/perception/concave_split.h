#pragma once
// The organized backend's convexity-aware step (ConvexityParams): clusters of a label image are
// split along concave creases found on the image grid, and the pieces regrown over the creases.

#include <cstdint>
#include <span>
#include <vector>

#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp::detail {

/// Work buffers, sized on first use per resolution and kept.
struct ConcaveSplitWorkspace {
  std::vector<Eigen::Vector3f> gh, gv;      // 3D gradients along rows / columns, then box sums
  std::vector<Eigen::Vector3f> tmp;         // the separable box filter's first pass
  std::vector<Eigen::Vector3f> acc;         // its second pass: one running sum per column
  std::vector<std::uint8_t> crease;         // 1 = crease pixel
  std::vector<std::uint16_t> normal_label;  // the pixel's label where its normal is defined, or 0
  std::vector<std::int32_t> piece;          // piece id per pixel, -1 = none
  std::vector<std::int32_t> piece_size;     // per piece: 1 = big enough to be a seed
  std::vector<double> piece_area;           // per piece: sum of z^2 over its pixels
  std::vector<std::int32_t> piece_cluster;  // the cluster label of each piece
  std::vector<std::int32_t> seeds;          // seed pieces per cluster
  std::vector<std::int32_t> new_label;      // per piece: its new label, 0 = not a seed
  std::vector<std::int32_t> cluster_of;     // per new label: the cluster it was split from
  std::vector<std::int32_t> queue;          // breadth-first queue of pixel indices
  struct BoundarySample {                   // a pixel pair across the boundary of two regions
    std::uint64_t key = 0;                  // (region pair, image block)
    std::int32_t a = 0, b = 0;              // its pixels, a in the lower-numbered region
  };
  std::vector<BoundarySample> samples;
  struct Verdict {  // one boundary: its regions, samples, convexity
    std::int32_t a = 0, b = 0, samples = 0;
    bool convex = false;
  };
  std::vector<Verdict> verdicts;
  std::vector<std::int32_t> region_parent;  // union-find over the regrown regions
};

/// Splits the clusters of `labels` (one per pixel of the organized cloud, 0 = none, k = cluster k
/// for k in [1, num_labels]) along concave creases and writes the new labels into it: pixels of a
/// cluster that yields fewer than two seed pieces keep one label, the others take the label of
/// the seed piece they were regrown from; pixels regrowing cannot reach become 0. Returns the
/// number of labels now in use (labels are in [1, returned value], some maybe unused).
int SplitConcaveClusters(const PointCloud& cloud_C, const ConvexityParams& params,
                         std::span<std::uint16_t> labels, int num_labels,
                         ConcaveSplitWorkspace* ws);

/// The horizontal focal length in pixels of an organized cloud from its points (median over
/// valid horizontal neighbours of a few rows), 0 when it cannot tell.
float EstimateFocalPx(const PointCloud& cloud_C);

}  // namespace pushgrasp::detail
