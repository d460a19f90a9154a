#pragma once
// The organized backend's outlier test: for each valid pixel, the mean distance to the k nearest of
// its 8 pixel neighbours, then PCL's global mean + stddev_mul * sigma threshold.
#include <cstdint>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::detail {

struct PixelOutlierWorkspace {
  std::vector<float> x, y, z;  // padded planes, (w + 2) * (h + 2); invalid pixels far away
  std::vector<float> mean;     // per pixel, padded row layout
};

/// Clears `kept[i]` of the outliers among the pixels with kept[i] set; returns how many it cleared.
/// k in [1, 8]. With `depth_normalized`, distances are divided by the pixel's depth.
int RemovePixelOutliers(const PointCloud& cloud, int k, double stddev_mul, bool depth_normalized,
                        PixelOutlierWorkspace* ws, std::vector<std::uint8_t>* kept);

}  // namespace pushgrasp::detail
