#include "pushgrasp/core/perception/organized_segmenter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "../check.h"
#include "concave_split.h"
#include "pixel_outliers.h"
#include "simd.h"

namespace pushgrasp {
namespace {

using detail::I8;

// A run: pixels [begin, end) of one row, all object pixels, each within the cluster tolerance of
// the next (so one connected piece).
struct Run {
  std::int32_t begin = 0;
  std::int32_t end = 0;
};

}  // namespace

struct OrganizedSegmenter::Workspace {
  detail::PixelOutlierWorkspace outliers;
  std::vector<float> sx, sy, sz;         // RANSAC subsample, SoA
  std::vector<Eigen::Vector3f> inliers;  // of the best RANSAC plane, for the refit
  std::vector<std::uint8_t> object;      // one row: kept and above the ground margin
  std::vector<Run> runs;                 // all rows, in raster order
  std::vector<std::int32_t> row_runs;    // row v's runs are [row_runs[v], row_runs[v + 1])
  std::vector<std::int32_t> parent;      // union-find over runs
  std::vector<std::int32_t> count;       // pixels per root run
  std::vector<std::int32_t> cluster;     // cluster index per root run, -1 = dropped
  std::vector<std::int32_t> offset;      // counting-sort offsets per cluster
  std::vector<std::int32_t> grouped;     // pixel indices grouped by cluster
  std::vector<std::int32_t> segment_of;  // after the concave split: segment index per label
  std::vector<std::int32_t> core;        // core pixels per segment (min_core_share)
  detail::ConcaveSplitWorkspace split;
  std::mt19937_64 rng;
};

namespace {

// RANSAC stops once an all-inlier sample has been drawn with this probability, as PCL's does.
constexpr double kRansacProbability = 0.99;

std::int32_t Find(std::vector<std::int32_t>& parent, std::int32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Unites the sets of a and b under the smaller root.
void Unite(std::vector<std::int32_t>& parent, std::int32_t a, std::int32_t b) {
  if (a < b) {
    parent[b] = a;
  } else {
    parent[a] = b;
  }
}

std::optional<Plane> PlaneFrom3(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                const Eigen::Vector3f& c) {
  const Eigen::Vector3f n = (b - a).cross(c - a);
  const float norm = n.norm();
  if (!(norm > 1e-12f)) return std::nullopt;
  Plane plane;
  plane.normal = n / norm;
  plane.d = -plane.normal.dot(a);
  return plane;
}

// Points of [lo, hi) within `threshold` of the plane.
PUSHGRASP_CLONES
int CountWithin(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                int lo, int hi, float a, float b, float c, float d, float threshold) {
  int count = 0;
  for (int i = lo; i < hi; ++i) {
    count += std::abs(a * x[i] + b * y[i] + c * z[i] + d) <= threshold;
  }
  return count;
}

// RANSAC on the subsample with PCL's adaptive stopping; each hypothesis is scored in blocks and
// abandoned once it cannot beat the best so far. Then a least-squares refit on the inliers.
std::optional<Plane> RansacPlane(const std::vector<float>& sx, const std::vector<float>& sy,
                                 const std::vector<float>& sz, const PlaneParams& params,
                                 std::mt19937_64& rng, std::vector<Eigen::Vector3f>& inliers) {
  const int n = static_cast<int>(sx.size());
  if (n < 3) return std::nullopt;
  const float threshold = static_cast<float>(params.distance_threshold_m);
  const float* x = sx.data();
  const float* y = sy.data();
  const float* z = sz.data();
  auto point = [&](int i) { return Eigen::Vector3f(x[i], y[i], z[i]); };
  std::optional<Plane> best;
  int best_count = 0;
  double needed = params.max_iterations;
  constexpr int kBlock = 512;
  for (int it = 0; it < params.max_iterations && it < needed; ++it) {
    const auto a = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
    const auto b = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
    const auto c = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
    if (a == b || b == c || a == c) continue;
    const auto plane = PlaneFrom3(point(a), point(b), point(c));
    if (!plane) continue;
    const Eigen::Vector3f& nv = plane->normal;
    int count = 0;
    for (int lo = 0; lo < n && count + (n - lo) > best_count; lo += kBlock) {
      count += CountWithin(x, y, z, lo, std::min(n, lo + kBlock), nv.x(), nv.y(), nv.z(), plane->d,
                           threshold);
    }
    if (count > best_count) {
      best_count = count;
      best = plane;
      constexpr double kEps = std::numeric_limits<double>::epsilon();
      const double inlier_ratio = static_cast<double>(count) / n;
      const double p_bad = std::clamp(1.0 - std::pow(inlier_ratio, 3), kEps, 1.0 - kEps);
      needed = std::log(1.0 - kRansacProbability) / std::log(p_bad);
    }
  }
  if (!best || best_count < 3) return std::nullopt;
  inliers.clear();
  for (int i = 0; i < n; ++i) {
    if (std::abs(best->SignedDistance(point(i))) <= threshold) inliers.push_back(point(i));
  }
  auto refit = FitPlaneLeastSquares(inliers);
  if (!refit) {
    refit = best;
    if (refit->d < 0) {
      refit->normal = -refit->normal;
      refit->d = -refit->d;
    }
  }
  return refit;
}

// object[u] = pixel kept and more than `margin` above the plane; returns the kept count, adds the
// object count to *objects.
PUSHGRASP_CLONES
int ClassifyRow(const Eigen::Vector3f* p, const float* mean, int w, float threshold, float a,
                float b, float c, float d, float margin, std::uint8_t* object, int* objects) {
  using detail::Splat;
  using detail::V8;
  I8 kept8 = {}, above8 = {};
  int u = 0;
  for (; detail::HasAvx2() && u + detail::kLanes <= w; u += detail::kLanes) {
    V8 x, y, z;
    detail::Deinterleave(p + u, &x, &y, &z);
    const I8 k = detail::Load(mean + u) <= Splat(threshold);
    const I8 o = k & (Splat(a) * x + Splat(b) * y + Splat(c) * z + Splat(d) > Splat(margin));
    detail::StoreMask(object + u, o);
    kept8 -= k;
    above8 -= o;
  }
  int kept = 0, above = 0;
  for (int j = 0; j < detail::kLanes; ++j) kept += kept8[j], above += above8[j];
  for (; u < w; ++u) {
    const bool k = mean[u] <= threshold;
    const bool o = k && a * p[u].x() + b * p[u].y() + c * p[u].z() + d > margin;
    object[u] = o;
    kept += k;
    above += o;
  }
  *objects += above;
  return kept;
}

inline float SquaredDistance(const PointCloud& cloud, std::int32_t i, std::int32_t j) {
  return (cloud.points[static_cast<std::size_t>(j)] - cloud.points[static_cast<std::size_t>(i)])
      .squaredNorm();
}

// Whether a pixel of run a and a pixel of run b at most r columns apart are closer than the
// tolerance; `row_gap` is b's row minus a's, in pixels (index difference).
bool RunsTouch(const PointCloud& cloud, const Run& a, const Run& b, int row_gap, int r,
               float tol2) {
  const std::int32_t b0 = b.begin - row_gap, b1 = b.end - row_gap;  // b shifted into a's row
  const std::int32_t lo = std::max(a.begin, b0 - r), hi = std::min(a.end, b1 + r);
  for (std::int32_t i = lo; i < hi; ++i) {
    const std::int32_t j0 = std::max(b0, i - r), j1 = std::min(b1, i + r + 1);
    for (std::int32_t j = j0; j < j1; ++j) {
      if (SquaredDistance(cloud, i, j + row_gap) < tol2) return true;
    }
  }
  return false;
}

}  // namespace

OrganizedSegmenter::OrganizedSegmenter(const SegmentationParams& params)
    : params_(params), ws_(std::make_unique<Workspace>()) {
  params_.Validate();
}
OrganizedSegmenter::~OrganizedSegmenter() = default;
OrganizedSegmenter::OrganizedSegmenter(OrganizedSegmenter&&) noexcept = default;
OrganizedSegmenter& OrganizedSegmenter::operator=(OrganizedSegmenter&&) noexcept = default;

void OrganizedSegmenter::Segment(const PointCloud& cloud_C,
                                 const std::optional<Plane>& known_plane_C,
                                 SegmentationResult* result) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // PointCloud::Validate builds its message eagerly (an allocation); call it only to throw.
  if (cloud_C.width < 0 || cloud_C.height < 0 ||
      static_cast<std::size_t>(cloud_C.width) * static_cast<std::size_t>(cloud_C.height) !=
          cloud_C.size()) {
    cloud_C.Validate();
  }
  if (cloud_C.size() > 0 && !cloud_C.organized()) {
    throw std::invalid_argument(
        "the organized backend needs an organized cloud (height > 1); use the pcl backend");
  }
  result->Clear();
  Workspace& ws = *ws_;
  const std::size_t n = cloud_C.size();
  const int w = cloud_C.width;
  const int h = cloud_C.height;
  // One statistic per pixel; a pixel is kept (valid and not an outlier) iff mean <= threshold.
  std::vector<float>& mean = ws.outliers.mean;
  float threshold = 0.0f;
  int valid = 0;
  if (params_.outlier.enabled) {
    const OutlierParams& o = params_.outlier;
    const detail::OutlierStatistics stats =
        n < static_cast<std::size_t>(o.wide_window_below_pixels)
            ? detail::ComputeWidePixelOutlierMeans(cloud_C, o.wide_window_k, o.stddev_mul, nullptr,
                                                   &ws.outliers)
            : detail::ComputePixelOutlierMeans(cloud_C, o.pixel_neighbours_k, o.stddev_mul,
                                               o.depth_normalized, nullptr, &ws.outliers);
    valid = stats.num_valid;
    threshold = stats.threshold;
  } else {
    mean.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const bool ok = cloud_C.points[i].allFinite();
      mean[i] = ok ? 0.0f : std::numeric_limits<float>::infinity();
      valid += ok;
    }
  }
  result->num_valid_points = valid;
  const auto t1 = Clock::now();
  result->timing.outlier_ms = detail::MsSince(t0);
  if (valid == 0) {
    result->labels.assign(n, 0);
    result->timing.total_ms = detail::MsSince(t0);
    return;
  }

  std::optional<Plane> plane = known_plane_C;
  result->plane_given = known_plane_C.has_value();
  if (!plane) {
    const int s = params_.plane.subsample_stride;
    ws.sx.clear();
    ws.sy.clear();
    ws.sz.clear();
    for (int v = s / 2; v < h; v += s) {
      for (int u = s / 2; u < w; u += s) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        if (!(mean[i] <= threshold)) continue;
        const Eigen::Vector3f& p = cloud_C.points[i];
        ws.sx.push_back(p.x());
        ws.sy.push_back(p.y());
        ws.sz.push_back(p.z());
      }
    }
    ws.rng.seed(params_.plane.seed);
    plane = RansacPlane(ws.sx, ws.sy, ws.sz, params_.plane, ws.rng, ws.inliers);
  }
  if (!plane) {
    result->status = SegmentationStatus::kNoPlane;
    result->labels.assign(n, 0);
    result->num_outliers = valid - static_cast<int>(std::count_if(
                                       mean.begin(), mean.begin() + static_cast<std::ptrdiff_t>(n),
                                       [&](float m) { return m <= threshold; }));
    result->timing.plane_ms = detail::MsSince(t1);
    result->timing.total_ms = detail::MsSince(t0);
    return;
  }
  result->status = SegmentationStatus::kOk;
  result->plane_C = *plane;
  result->X_CP = PlaneFrame(*plane);

  // One pass: outlier threshold, ground classification and the runs of object pixels.
  const float margin = static_cast<float>(params_.plane.ground_margin_m);
  const float tol2 = static_cast<float>(params_.cluster.tolerance_m * params_.cluster.tolerance_m);
  ws.object.resize(static_cast<std::size_t>(w));
  ws.runs.clear();
  ws.row_runs.resize(static_cast<std::size_t>(h) + 1);
  int kept = 0, objects = 0;
  const Eigen::Vector3f& nrm = plane->normal;
  for (int v = 0; v < h; ++v) {
    const std::int32_t row = v * w;
    ws.row_runs[v] = static_cast<std::int32_t>(ws.runs.size());
    kept += ClassifyRow(cloud_C.points.data() + row, mean.data() + row, w, threshold, nrm.x(),
                        nrm.y(), nrm.z(), plane->d, margin, ws.object.data(), &objects);
    const std::uint8_t* object = ws.object.data();
    for (int u = 0; u < w;) {
      std::uint64_t eight = 0;
      if (u + 8 <= w) std::memcpy(&eight, object + u, 8);
      if (u + 8 <= w && eight == 0) {
        u += 8;
        continue;
      }
      if (!object[u]) {
        ++u;
        continue;
      }
      Run run{row + u, row + u + 1};
      for (++u; u < w && object[u] && SquaredDistance(cloud_C, run.end - 1, run.end) < tol2; ++u) {
        ++run.end;
      }
      ws.runs.push_back(run);
    }
  }
  ws.row_runs[h] = static_cast<std::int32_t>(ws.runs.size());
  result->num_outliers = valid - kept;
  result->num_ground_points = kept - objects;
  const auto t2 = Clock::now();
  result->timing.plane_ms = detail::MsSince(t1);

  // Connected components over runs: runs up to r rows apart (and in the same row) touch when a
  // pair of their pixels at most r columns apart is closer than the tolerance.
  const int r = params_.cluster.neighbour_radius_px;
  const auto num_runs = static_cast<std::int32_t>(ws.runs.size());
  ws.parent.resize(static_cast<std::size_t>(num_runs));
  for (std::int32_t k = 0; k < num_runs; ++k) ws.parent[k] = k;
  for (int v = 0; v < h; ++v) {
    const std::int32_t a_end = ws.row_runs[v + 1];
    for (int dv = 0; dv <= r && v + dv < h; ++dv) {
      const std::int32_t gap = dv * w;
      std::int32_t b = dv == 0 ? ws.row_runs[v] : ws.row_runs[v + dv];
      const std::int32_t b_end = ws.row_runs[v + dv + 1];
      for (std::int32_t a = ws.row_runs[v]; a < a_end; ++a) {
        const Run& ra = ws.runs[a];
        if (dv == 0) b = a + 1;
        // Skip b runs that end more than r columns left of a.
        while (b < b_end && ws.runs[b].end - gap + r <= ra.begin) ++b;
        for (std::int32_t bb = b; bb < b_end && ws.runs[bb].begin - gap < ra.end + r; ++bb) {
          const std::int32_t root_a = Find(ws.parent, a), root_b = Find(ws.parent, bb);
          if (root_a == root_b) continue;
          if (RunsTouch(cloud_C, ra, ws.runs[bb], gap, r, tol2)) Unite(ws.parent, root_a, root_b);
        }
      }
    }
  }
  ws.count.assign(static_cast<std::size_t>(num_runs), 0);
  for (std::int32_t k = 0; k < num_runs; ++k) {
    ws.parent[k] = Find(ws.parent, k);
    ws.count[ws.parent[k]] += ws.runs[k].end - ws.runs[k].begin;
  }
  ws.cluster.assign(static_cast<std::size_t>(num_runs), -1);
  ws.offset.clear();
  int num_clusters = 0;
  for (std::int32_t k = 0; k < num_runs; ++k) {
    if (ws.parent[k] != k) continue;
    const int c = ws.count[k];
    if (c < params_.cluster.min_points || c > params_.cluster.max_points) continue;
    ws.cluster[k] = num_clusters++;
    ws.offset.push_back(c);
  }
  int total = 0;
  for (int& o : ws.offset) {
    const int c = o;
    o = total;
    total += c;
  }
  ws.grouped.resize(static_cast<std::size_t>(total));
  result->labels.assign(n, 0);
  std::vector<std::int32_t>& fill = ws.count;
  std::copy(ws.offset.begin(), ws.offset.end(), fill.begin());
  for (std::int32_t k = 0; k < num_runs; ++k) {
    const int c = ws.cluster[ws.parent[k]];
    if (c < 0) continue;
    const Run& run = ws.runs[k];
    const auto id = static_cast<std::uint16_t>(std::min(c + 1, 65535));
    for (std::int32_t i = run.begin; i < run.end; ++i) {
      ws.grouped[fill[c]++] = i;
      result->labels[i] = id;
    }
  }
  if (params_.convexity.enabled && num_clusters > 0) {
    const int num_labels = detail::SplitConcaveClusters(cloud_C, params_.convexity, result->labels,
                                                        num_clusters, &ws.split);
    if (num_labels > num_clusters) {
      // Regroup the pixels by their new label: segments numbered by their first pixel in raster
      // order, pieces outside the size limits dropped.
      ws.count.assign(static_cast<std::size_t>(num_labels) + 1, 0);
      for (std::size_t i = 0; i < n; ++i) ++ws.count[result->labels[i]];
      ws.segment_of.assign(static_cast<std::size_t>(num_labels) + 1, -1);
      ws.offset.clear();
      total = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint16_t l = result->labels[i];
        if (!l || ws.segment_of[l] != -1) continue;
        const int c = ws.count[l];
        if (c < params_.cluster.min_points || c > params_.cluster.max_points) {
          ws.segment_of[l] = -2;
          continue;
        }
        ws.segment_of[l] = static_cast<std::int32_t>(ws.offset.size());
        ws.offset.push_back(total);
        total += c;
      }
      num_clusters = static_cast<int>(ws.offset.size());
      ws.grouped.resize(static_cast<std::size_t>(total));
      std::copy(ws.offset.begin(), ws.offset.end(), fill.begin());
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint16_t l = result->labels[i];
        if (!l) continue;
        const std::int32_t c = ws.segment_of[l];
        if (c < 0) {
          result->labels[i] = 0;
          continue;
        }
        ws.grouped[fill[c]++] = static_cast<std::int32_t>(i);
        result->labels[i] = static_cast<std::uint16_t>(std::min(c + 1, 65535));
      }
    }
  }
  // The minimum area: segments too small in m^2 are dropped and the rest renumbered in order.
  const float f = params_.cluster.min_area_m2 > 0.0 && num_clusters > 0
                      ? detail::EstimateFocalPx(cloud_C)
                      : 0.0f;
  // Core pixels per segment, while label c + 1 still means segment c.
  const bool thin_test = params_.cluster.min_core_share > 0.0 && num_clusters > 0;
  const float f_core = thin_test ? (f > 0.0f ? f : detail::EstimateFocalPx(cloud_C)) : 0.0f;
  if (thin_test) {
    ws.core.assign(static_cast<std::size_t>(num_clusters), 0);
    const auto radius = static_cast<float>(params_.cluster.core_radius_m) * f_core;
    const std::uint16_t* L = result->labels.data();
    for (int c = 0; c < num_clusters; ++c) {
      const int begin = ws.offset[c];
      const int end = c + 1 < num_clusters ? ws.offset[c + 1] : total;
      const auto l = static_cast<std::uint16_t>(std::min(c + 1, 65535));
      int core = 0;
      for (int k = begin; k < end; ++k) {
        const std::int32_t i = ws.grouped[k];
        const float z = cloud_C.points[static_cast<std::size_t>(i)].z();
        const int rp = std::max(1, static_cast<int>(radius / z + 0.5f));
        const int u = i % w, v = i / w;
        core += u >= rp && u + rp < w && v >= rp && v + rp < h && L[i - rp] == l &&
                L[i + rp] == l && L[i - rp * w] == l && L[i + rp * w] == l;
      }
      ws.core[c] = core;
    }
  }
  int kept_segments = 0;
  for (int c = 0; c < num_clusters; ++c) {
    const int begin = ws.offset[c];
    const int end = c + 1 < num_clusters ? ws.offset[c + 1] : total;
    const std::span<const std::int32_t> pixels(ws.grouped.data() + begin,
                                               static_cast<std::size_t>(end - begin));
    if (thin_test && ws.core[c] < params_.cluster.min_core_share * (end - begin)) {
      for (const std::int32_t i : pixels) result->labels[i] = 0;
      continue;
    }
    if (f > 0.0f) {
      double z2 = 0.0;
      for (const std::int32_t i : pixels) {
        const double z = cloud_C.points[static_cast<std::size_t>(i)].z();
        z2 += z * z;
      }
      if (z2 / (static_cast<double>(f) * f) < params_.cluster.min_area_m2) {
        for (const std::int32_t i : pixels) result->labels[i] = 0;
        continue;
      }
    }
    ++kept_segments;
    if (kept_segments != c + 1) {
      const auto id = static_cast<std::uint16_t>(std::min(kept_segments, 65535));
      for (const std::int32_t i : pixels) result->labels[i] = id;
    }
    AppendSegment(cloud_C, pixels, result);
  }
  result->timing.cluster_ms = detail::MsSince(t2);
  result->timing.total_ms = detail::MsSince(t0);
}

}  // namespace pushgrasp
