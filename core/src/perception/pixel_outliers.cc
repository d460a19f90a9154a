#include "pixel_outliers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "simd.h"

namespace pushgrasp::detail {
namespace {

// Invalid pixels and the border sit this far away: never among the k nearest while k valid
// neighbours exist, and a pixel without k valid neighbours gets a mean above kNoNeighbours.
constexpr float kFar = 1e9f;
constexpr float kNoNeighbours = 1e6f;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Compare-exchange, lane-wise: a <- min, b <- max.
inline void Sort2(V8& a, V8& b) {
  const V8 x = a, y = b;
  a = y < x ? y : x;
  b = y < x ? x : y;
}

// Row v of the cloud into a padded SoA row (pad and pixels not considered at kFar); returns how
// many pixels it considered.
PUSHGRASP_CLONES
int LoadRow(const Eigen::Vector3f* p, const std::uint8_t* keep, int w, float* x, float* y,
            float* z) {
  x[0] = y[0] = z[0] = kFar;
  x[w + 1] = y[w + 1] = z[w + 1] = kFar;
  const V8 far = Splat(kFar);
  I8 count = {};
  int u = 0;
  for (; HasAvx2() && u + kLanes <= w; u += kLanes) {
    V8 px, py, pz;
    Deinterleave(p + u, &px, &py, &pz);
    const I8 ok = keep ? LoadMask(keep + u) : Finite(px) & Finite(py) & Finite(pz);
    Store(x + u + 1, ok ? px : far);
    Store(y + u + 1, ok ? py : far);
    Store(z + u + 1, ok ? pz : far);
    count -= ok;
  }
  int n = 0;
  for (int j = 0; j < kLanes; ++j) n += count[j];
  for (; u < w; ++u) {
    const float px = p[u].x(), py = p[u].y(), pz = p[u].z();
    const bool ok =
        keep ? keep[u] != 0 : (std::isfinite(px) && std::isfinite(py) && std::isfinite(pz));
    x[u + 1] = ok ? px : kFar;
    y[u + 1] = ok ? py : kFar;
    z[u + 1] = ok ? pz : kFar;
    n += ok;
  }
  return n;
}

// out[i] = |b[i + shift] - a[i]| for i in [lo, hi).
PUSHGRASP_CLONES
void Distances(const float* __restrict ax, const float* __restrict ay, const float* __restrict az,
               const float* __restrict bx, const float* __restrict by, const float* __restrict bz,
               int shift, int lo, int hi, float* __restrict out) {
  for (int i = lo; i < hi; ++i) {
    const float dx = bx[i + shift] - ax[i];
    const float dy = by[i + shift] - ay[i];
    const float dz = bz[i + shift] - az[i];
    out[i] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
}

// The direction rows of this row (c) and of the previous one (p), padded: pixel u is at u + 1.
struct DirectionRows {
  const float* right;
  const float* down;
  const float* down_right;
  const float* down_left;
};

// The 8 neighbour distances of the pixels at padded index i..i+7.
inline void Gather(const DirectionRows& c, const DirectionRows& p, int i, V8 d[8]) {
  d[0] = Load(c.right + i);
  d[1] = Load(c.right + i - 1);
  d[2] = Load(c.down + i);
  d[3] = Load(p.down + i);
  d[4] = Load(c.down_right + i);
  d[5] = Load(p.down_right + i - 1);
  d[6] = Load(c.down_left + i);
  d[7] = Load(p.down_left + i + 1);
}

// The mean, or +inf for a pixel not considered or without k valid neighbours.
inline V8 Finish(V8 s, int k, bool normalized, V8 z) {
  const V8 m = s * (Splat(1.0f) / (Splat(static_cast<float>(k)) * (normalized ? z : Splat(1.0f))));
  return (z != Splat(kFar)) & (m < Splat(kNoNeighbours)) ? m : Splat(kInf);
}

// k = 4: the 4 smallest of 8 (two sorted halves, a bitonic merge), summed in ascending order.
// Writes whole blocks of 8 pixels: out must have room for w rounded up to a multiple of 8.
PUSHGRASP_CLONES
void RowMeans4(DirectionRows c, DirectionRows p, const float* z, int w, bool normalized,
               float* out) {
  for (int u = 0; u < w; u += kLanes) {
    const int i = u + 1;
    V8 d[8];
    Gather(c, p, i, d);
    Sort2(d[0], d[1]), Sort2(d[2], d[3]), Sort2(d[4], d[5]), Sort2(d[6], d[7]);
    Sort2(d[0], d[2]), Sort2(d[1], d[3]), Sort2(d[4], d[6]), Sort2(d[5], d[7]);
    Sort2(d[1], d[2]), Sort2(d[5], d[6]);
    V8 m[4];
    for (int j = 0; j < 4; ++j) m[j] = d[7 - j] < d[j] ? d[7 - j] : d[j];
    Sort2(m[0], m[2]), Sort2(m[1], m[3]);
    Sort2(m[0], m[1]), Sort2(m[2], m[3]);
    const V8 s = Splat(0.0f) + m[0] + m[1] + m[2] + m[3];
    Store(out + u, Finish(s, 4, normalized, Load(z + i)));
  }
}

// The scalar twin of Sort2, for the statistic one pixel at a time (RowMeansScalar).
inline void Sort2(float& a, float& b) {  // minss / maxss, no branch
  const float lo = std::min(a, b);
  b = std::max(a, b);
  a = lo;
}

// Sorts 8 values, lanes or floats (the optimal 19-comparator network).
template <typename T>
inline void Sort8(T* d) {
  Sort2(d[0], d[2]), Sort2(d[1], d[3]), Sort2(d[4], d[6]), Sort2(d[5], d[7]);
  Sort2(d[0], d[4]), Sort2(d[1], d[5]), Sort2(d[2], d[6]), Sort2(d[3], d[7]);
  Sort2(d[0], d[1]), Sort2(d[2], d[3]), Sort2(d[4], d[5]), Sort2(d[6], d[7]);
  Sort2(d[2], d[4]), Sort2(d[3], d[5]);
  Sort2(d[1], d[4]), Sort2(d[3], d[6]);
  Sort2(d[1], d[2]), Sort2(d[3], d[4]), Sort2(d[5], d[6]);
}

// Any k: all 8 sorted (optimal 19-comparator network), the k smallest summed in ascending order.
PUSHGRASP_CLONES
void RowMeansK(DirectionRows c, DirectionRows p, const float* z, int w, int k, bool normalized,
               float* out) {
  for (int u = 0; u < w; u += kLanes) {
    const int i = u + 1;
    V8 d[8];
    Gather(c, p, i, d);
    Sort8(d);
    V8 s = Splat(0.0f);
    for (int j = 0; j < k; ++j) s += d[j];
    Store(out + u, Finish(s, k, normalized, Load(z + i)));
  }
}

// The same statistic one pixel at a time, for CPUs without AVX2 (there the 8-lane code of the
// default clone is lowered to slow scalar sequences). Same operations, same floats.
void RowMeansScalar(const DirectionRows& c, const DirectionRows& p, const float* z, int w, int k,
                    bool normalized, float* out) {
  for (int u = 0; u < w; ++u) {
    const int i = u + 1;
    float d[8] = {c.right[i],      c.right[i - 1],      c.down[i],      p.down[i],
                  c.down_right[i], p.down_right[i - 1], c.down_left[i], p.down_left[i + 1]};
    Sort8(d);
    float s = 0.0f;
    for (int j = 0; j < k; ++j) s += d[j];
    const float m = s * (1.0f / (static_cast<float>(k) * (normalized ? z[i] : 1.0f)));
    out[u] = (z[i] != kFar) & (m < kNoNeighbours) ? m : kInf;
  }
}

// Sum, sum of squares and count of the finite values of a row, in 8 lanes.
PUSHGRASP_CLONES
void RowStatistics(const float* m, int w, double* sum, double* sq_sum, int* n) {
  V8 s = Splat(0.0f), q = Splat(0.0f);
  I8 c = {};
  int u = 0;
  for (; HasAvx2() && u + kLanes <= w; u += kLanes) {
    const V8 x = Load(m + u);
    const auto use = x < Splat(kInf);
    s += use ? x : Splat(0.0f);
    q += use ? x * x : Splat(0.0f);
    c -= use;
  }
  for (; u < w; ++u) {
    const bool use = m[u] < kInf;
    s[0] += use ? m[u] : 0.0f;
    q[0] += use ? m[u] * m[u] : 0.0f;
    c[0] += use;
  }
  for (int j = 0; j < kLanes; ++j) {
    *sum += s[j];
    *sq_sum += q[j];
    *n += c[j];
  }
}

inline V8 Sqrt(V8 x) {
  V8 r;
  for (int j = 0; j < kLanes; ++j) r[j] = std::sqrt(x[j]);
  return r;
}

// The 24 squared distances of 8 pixels (padded index i of row `c`; x[0..4] are rows v-2..v+2,
// each padded by 2 far pixels on both sides) to their 5x5 window.
inline void WindowDistances(const float* const (&x)[5], const float* const (&y)[5],
                            const float* const (&z)[5], int i, V8 d[24]) {
  const V8 px = Load(x[2] + i), py = Load(y[2] + i), pz = Load(z[2] + i);
  int j = 0;
  for (int dv = 0; dv < 5; ++dv) {
    for (int du = -2; du <= 2; ++du) {
      if (dv == 2 && du == 0) continue;
      const V8 dx = Load(x[dv] + i + du) - px;
      const V8 dy = Load(y[dv] + i + du) - py;
      const V8 dz = Load(z[dv] + i + du) - pz;
      d[j++] = dx * dx + dy * dy + dz * dz;
    }
  }
}

// a (sorted) <- the 8 smallest of sorted a and sorted b, sorted: their bitonic merge.
inline void Merge8(V8* a, const V8* b) {
  for (int j = 0; j < 8; ++j) a[j] = b[7 - j] < a[j] ? b[7 - j] : a[j];
  for (int gap = 4; gap >= 1; gap /= 2) {
    for (int j = 0; j < 8; ++j) {
      if ((j & gap) == 0) Sort2(a[j], a[j + gap]);
    }
  }
}

// The 5x5 window's statistic: the mean of the square roots of the k smallest squared distances,
// summed in ascending order, not depth-normalized. k = 8: three sorted groups of 8 merged; other
// k: insertion into a sorted list. Writes whole blocks of 8 pixels: out must have room for w
// rounded up to a multiple of 8.
PUSHGRASP_CLONES
void RowMeansWide(const float* const (&x)[5], const float* const (&y)[5],
                  const float* const (&z)[5], int w, int k, float* out) {
  for (int u = 0; u < w; u += kLanes) {
    const int i = u + 2;
    V8 d[24];
    WindowDistances(x, y, z, i, d);
    V8 s = Splat(0.0f);
    if (k == 8) {
      Sort8(d), Sort8(d + 8), Sort8(d + 16);
      Merge8(d, d + 8);
      Merge8(d, d + 16);
      for (int j = 0; j < 8; ++j) s += Sqrt(d[j]);
    } else {
      V8 m[24];
      for (int j = 0; j < k; ++j) m[j] = Splat(kInf);
      for (V8 c : d) {
        for (int j = 0; j < k; ++j) Sort2(m[j], c);
      }
      for (int j = 0; j < k; ++j) s += Sqrt(m[j]);
    }
    Store(out + u, Finish(s, k, false, Load(z[2] + i)));
  }
}

}  // namespace

OutlierStatistics ComputePixelOutlierMeans(const PointCloud& cloud, int k, double stddev_mul,
                                           bool depth_normalized, const std::uint8_t* keep,
                                           PixelOutlierWorkspace* ws) {
  const int w = cloud.width;
  const int h = cloud.height;
  // Padded rows, long enough for whole blocks of 8 pixels (the lanes past the row are ignored).
  const std::size_t stride = (static_cast<std::size_t>(w) + 2 + 2 * kLanes) / kLanes * kLanes;
  k = std::clamp(k, 1, 8);
  ws->rows.resize(2 * 3 * stride);
  ws->dist.resize(2 * 4 * stride);
  ws->mean.resize(static_cast<std::size_t>(w) * h + kLanes);
  auto row = [&](int v, int coord) { return ws->rows.data() + ((v & 1) * 3 + coord) * stride; };
  auto dirs = [&](int v) { return ws->dist.data() + (v & 1) * 4 * stride; };
  auto read = [&](const float* d) {
    return DirectionRows{d, d + stride, d + 2 * stride, d + 3 * stride};
  };
  // Row -1: every pair with a pixel outside the image is far.
  std::fill(ws->dist.begin() + static_cast<std::ptrdiff_t>(4 * stride), ws->dist.end(), kFar);
  OutlierStatistics stats;
  if (h > 0) {
    stats.num_valid += LoadRow(cloud.points.data(), keep, w, row(0, 0), row(0, 1), row(0, 2));
  }
  double sum = 0.0, sq_sum = 0.0;
  int n = 0;
  for (int v = 0; v < h; ++v) {
    float* cx = row(v, 0);
    float* cy = row(v, 1);
    float* cz = row(v, 2);
    float* nx = row(v + 1, 0);
    float* ny = row(v + 1, 1);
    float* nz = row(v + 1, 2);
    if (v + 1 < h) {
      const std::size_t off = static_cast<std::size_t>(v + 1) * w;
      stats.num_valid +=
          LoadRow(cloud.points.data() + off, keep ? keep + off : nullptr, w, nx, ny, nz);
    } else {
      std::fill(nx, nx + 3 * stride, kFar);
    }
    float* d = dirs(v);
    const int last = w + 1;
    Distances(cx, cy, cz, cx, cy, cz, 1, 0, last, d);
    Distances(cx, cy, cz, nx, ny, nz, 0, 1, last, d + stride);
    Distances(cx, cy, cz, nx, ny, nz, 1, 0, last, d + 2 * stride);
    Distances(cx, cy, cz, nx, ny, nz, -1, 1, last + 1, d + 3 * stride);
    const DirectionRows c = read(d);
    const DirectionRows p = read(dirs(v - 1));
    float* out = ws->mean.data() + static_cast<std::size_t>(v) * w;
    if (!HasAvx2()) {
      RowMeansScalar(c, p, cz, w, k, depth_normalized, out);
    } else if (k == 4) {
      RowMeans4(c, p, cz, w, depth_normalized, out);
    } else {
      RowMeansK(c, p, cz, w, k, depth_normalized, out);
    }
    RowStatistics(out, w, &sum, &sq_sum, &n);
  }
  const double mu = n > 0 ? sum / n : 0.0;
  const double var = n > 1 ? (sq_sum - sum * sum / n) / (n - 1) : 0.0;
  stats.threshold = static_cast<float>(mu + stddev_mul * std::sqrt(std::max(var, 0.0)));
  return stats;
}

OutlierStatistics ComputeWidePixelOutlierMeans(const PointCloud& cloud, int k, double stddev_mul,
                                               const std::uint8_t* keep,
                                               PixelOutlierWorkspace* ws) {
  const int w = cloud.width;
  const int h = cloud.height;
  // Rows padded by 2 far pixels on the left and at least 2 + a block of 8 on the right.
  const std::size_t stride = (static_cast<std::size_t>(w) + 4 + 2 * kLanes) / kLanes * kLanes;
  k = std::clamp(k, 1, 24);
  ws->rows.assign(16 * stride, kFar);  // 5 rows of x, y, z and one far row
  const float* far_row = ws->rows.data() + 15 * stride;
  ws->mean.resize(static_cast<std::size_t>(w) * h + kLanes);
  // Ring of 5 rows: row v at slot v mod 5; coordinate c of a slot.
  auto row = [&](int v, int c) { return ws->rows.data() + ((v % 5) * 3 + c) * stride; };
  OutlierStatistics stats;
  auto load = [&](int v) {  // row v into its slot (all far outside the image)
    float* x = row(v, 0);
    float* y = row(v, 1);
    float* z = row(v, 2);
    if (v >= h) {
      std::fill(x, x + 3 * stride, kFar);
      return;
    }
    const std::size_t off = static_cast<std::size_t>(v) * w;
    // LoadRow pads by one pixel on each side: pixel u lands at index u + 2.
    stats.num_valid +=
        LoadRow(cloud.points.data() + off, keep ? keep + off : nullptr, w, x + 1, y + 1, z + 1);
  };
  for (int v = 0; v < std::min(h, 2); ++v) load(v);
  double sum = 0.0, sq_sum = 0.0;
  int n = 0;
  for (int v = 0; v < h; ++v) {
    load(v + 2);
    const float* x[5];
    const float* y[5];
    const float* z[5];
    for (int dv = 0; dv < 5; ++dv) {
      const int r = v + dv - 2;
      // Rows above the image read the far row; those below were loaded far.
      x[dv] = r < 0 ? far_row : row(r, 0);
      y[dv] = r < 0 ? far_row : row(r, 1);
      z[dv] = r < 0 ? far_row : row(r, 2);
    }
    float* out = ws->mean.data() + static_cast<std::size_t>(v) * w;
    RowMeansWide(x, y, z, w, k, out);
    RowStatistics(out, w, &sum, &sq_sum, &n);
  }
  const double mu = n > 0 ? sum / n : 0.0;
  const double var = n > 1 ? (sq_sum - sum * sum / n) / (n - 1) : 0.0;
  stats.threshold = static_cast<float>(mu + stddev_mul * std::sqrt(std::max(var, 0.0)));
  return stats;
}

int RemovePixelOutliers(const PointCloud& cloud, int k, double stddev_mul, bool depth_normalized,
                        PixelOutlierWorkspace* ws, std::vector<std::uint8_t>* kept) {
  const OutlierStatistics stats =
      ComputePixelOutlierMeans(cloud, k, stddev_mul, depth_normalized, kept->data(), ws);
  int outliers = 0;
  const float* mean = ws->mean.data();
  std::uint8_t* kr = kept->data();
  for (std::size_t i = 0; i < kept->size(); ++i) {
    const bool out = kr[i] && !(mean[i] <= stats.threshold);
    outliers += out;
    kr[i] = kr[i] && !out;
  }
  return outliers;
}

}  // namespace pushgrasp::detail
