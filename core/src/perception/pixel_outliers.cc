#include "pixel_outliers.h"

#include <algorithm>
#include <cmath>

namespace pushgrasp::detail {
namespace {

// Invalid pixels and the border sit this far away: never among the k nearest while k valid
// neighbours exist, and a pixel without k valid neighbours gets a huge mean (an outlier).
constexpr float kFar = 1e9f;

inline void Sort2(float& a, float& b) {
  const float lo = std::min(a, b);
  b = std::max(a, b);
  a = lo;
}

// Mean distance to the K nearest of the 8 neighbours for one padded row (optimal 19-comparator
// sorting network; branch-free, so the loop over u vectorizes).
template <int K>
void RowMeans(const float* __restrict x, const float* __restrict y, const float* __restrict z,
              int stride, int w, bool normalized, float* __restrict out) {
  const int off[8] = {-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1};
  for (int u = 0; u < w; ++u) {
    float d[8];
    for (int j = 0; j < 8; ++j) {
      const float dx = x[u + off[j]] - x[u];
      const float dy = y[u + off[j]] - y[u];
      const float dz = z[u + off[j]] - z[u];
      d[j] = dx * dx + dy * dy + dz * dz;
    }
    Sort2(d[0], d[2]), Sort2(d[1], d[3]), Sort2(d[4], d[6]), Sort2(d[5], d[7]);
    Sort2(d[0], d[4]), Sort2(d[1], d[5]), Sort2(d[2], d[6]), Sort2(d[3], d[7]);
    Sort2(d[0], d[1]), Sort2(d[2], d[3]), Sort2(d[4], d[5]), Sort2(d[6], d[7]);
    Sort2(d[2], d[4]), Sort2(d[3], d[5]);
    Sort2(d[1], d[4]), Sort2(d[3], d[6]);
    Sort2(d[1], d[2]), Sort2(d[3], d[4]), Sort2(d[5], d[6]);
    float s = 0.0f;
    for (int j = 0; j < K; ++j) s += std::sqrt(d[j]);
    const float scale = normalized ? 1.0f / (K * z[u]) : 1.0f / K;
    out[u] = s * scale;
  }
}

using RowFn = void (*)(const float*, const float*, const float*, int, int, bool, float*);
constexpr RowFn kRows[8] = {RowMeans<1>, RowMeans<2>, RowMeans<3>, RowMeans<4>,
                            RowMeans<5>, RowMeans<6>, RowMeans<7>, RowMeans<8>};

}  // namespace

int RemovePixelOutliers(const PointCloud& cloud, int k, double stddev_mul, bool depth_normalized,
                        PixelOutlierWorkspace* ws, std::vector<std::uint8_t>* kept) {
  const int w = cloud.width;
  const int h = cloud.height;
  const int stride = w + 2;
  const std::size_t padded = static_cast<std::size_t>(stride) * (h + 2);
  ws->x.assign(padded, kFar);
  ws->y.assign(padded, kFar);
  ws->z.assign(padded, kFar);
  ws->mean.resize(padded);
  const std::uint8_t* keep = kept->data();
  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v + 1) * stride + 1;
    const Eigen::Vector3f* p = cloud.points.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      if (!keep[static_cast<std::size_t>(v) * w + u]) continue;
      ws->x[row + u] = p[u].x();
      ws->y[row + u] = p[u].y();
      ws->z[row + u] = p[u].z();
    }
  }
  const RowFn row_fn = kRows[std::clamp(k, 1, 8) - 1];
  double sum = 0.0, sq_sum = 0.0;
  int n = 0;
  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v + 1) * stride + 1;
    float* mean = ws->mean.data() + row;
    row_fn(ws->x.data() + row, ws->y.data() + row, ws->z.data() + row, stride, w, depth_normalized,
           mean);
    const std::uint8_t* kr = keep + static_cast<std::size_t>(v) * w;
    float row_sum = 0.0f, row_sq = 0.0f;
    int row_n = 0;
    for (int u = 0; u < w; ++u) {
      // Pixels without k valid neighbours are outliers whatever the statistics say.
      const bool use = kr[u] && mean[u] < 1e6f;
      row_sum += use ? mean[u] : 0.0f;
      row_sq += use ? mean[u] * mean[u] : 0.0f;
      row_n += use;
    }
    sum += row_sum;
    sq_sum += row_sq;
    n += row_n;
  }
  const double mu = n > 0 ? sum / n : 0.0;
  const double var = n > 1 ? (sq_sum - sum * sum / n) / (n - 1) : 0.0;
  const float threshold = static_cast<float>(mu + stddev_mul * std::sqrt(std::max(var, 0.0)));
  int outliers = 0;
  for (int v = 0; v < h; ++v) {
    const float* mean = ws->mean.data() + static_cast<std::size_t>(v + 1) * stride + 1;
    std::uint8_t* kr = kept->data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const bool out = kr[u] && !(mean[u] <= threshold);
      outliers += out;
      kr[u] = kr[u] && !out;
    }
  }
  return outliers;
}

}  // namespace pushgrasp::detail
