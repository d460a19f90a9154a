#pragma once
// The organized backend's outlier test: for each valid pixel, the mean distance to the k nearest of
// its 8 pixel neighbours, then PCL's global mean + stddev_mul * sigma threshold.
//
// One streaming pass over the cloud: rows are deinterleaved into a ring of three padded SoA rows,
// the distances of each pixel pair are computed once (4 directions per pixel: right, down,
// down-right, down-left) and shared by both pixels, and the 8 distances of a pixel are gathered
// from the current and previous rows of those 4 direction buffers.
#include <cstdint>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::detail {

struct PixelOutlierWorkspace {
  std::vector<float> rows;  // 3 (5x5 window: 5) padded rows of x, y, z (ring)
  std::vector<float> dist;  // 2 padded rows of the 4 direction distances (ring)
  std::vector<float> mean;  // one per pixel (w * h, then 8 of slack): +inf for a pixel not used
};

/// Mean of `mean` over the pixels with a finite statistic below the "no k neighbours" level, and
/// the threshold mu + stddev_mul * sigma.
struct OutlierStatistics {
  int num_valid = 0;  ///< pixels considered (keep set, or finite when keep is null)
  float threshold = 0.0f;
};

/// Fills ws->mean for every pixel: the mean distance to the k nearest of its 8 neighbours (divided
/// by its depth with `depth_normalized`), or +inf for a pixel not considered. A pixel is considered
/// when keep[i] is set, or when keep is null, when its point is finite. k in [1, 8]. A pixel is
/// an outlier when !(mean <= threshold).
OutlierStatistics ComputePixelOutlierMeans(const PointCloud& cloud, int k, double stddev_mul,
                                           bool depth_normalized, const std::uint8_t* keep,
                                           PixelOutlierWorkspace* ws);

/// The same statistic over a 5x5 window: the mean distance to the k nearest of the 24 pixel
/// neighbours (k in [1, 24]), not divided by the depth; +inf for a pixel not considered or
/// without k valid neighbours. Same threshold rule.
OutlierStatistics ComputeWidePixelOutlierMeans(const PointCloud& cloud, int k, double stddev_mul,
                                               const std::uint8_t* keep, PixelOutlierWorkspace* ws);

/// Clears `kept[i]` of the outliers among the pixels with kept[i] set; returns how many it cleared.
/// k in [1, 8]. With `depth_normalized`, distances are divided by the pixel's depth.
int RemovePixelOutliers(const PointCloud& cloud, int k, double stddev_mul, bool depth_normalized,
                        PixelOutlierWorkspace* ws, std::vector<std::uint8_t>* kept);

}  // namespace pushgrasp::detail
