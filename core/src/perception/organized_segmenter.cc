#include "pushgrasp/core/perception/organized_segmenter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "../check.h"
#include "pixel_outliers.h"

namespace pushgrasp {

struct OrganizedSegmenter::Workspace {
  detail::PixelOutlierWorkspace outliers;
  std::vector<std::uint8_t> kept;     // valid and not an outlier
  std::vector<std::int32_t> samples;  // RANSAC subsample (pixel indices)
  std::vector<std::int32_t> parent;   // union-find over pixels; -1 = not an object pixel
  std::vector<std::int32_t> count;    // pixels per root
  std::vector<std::int32_t> cluster;  // cluster index per root, -1 = dropped
  std::vector<std::int32_t> offset;   // counting-sort offsets per cluster
  std::vector<std::int32_t> grouped;  // pixel indices grouped by cluster
  std::vector<Eigen::Vector3f> inliers;
  std::mt19937_64 rng;
};

namespace {

std::int32_t Find(std::vector<std::int32_t>& parent, std::int32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void Unite(std::vector<std::int32_t>& parent, std::int32_t a, std::int32_t b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a == b) return;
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

std::optional<Plane> RansacPlane(const PointCloud& cloud, const std::vector<std::int32_t>& samples,
                                 const PlaneParams& params, std::mt19937_64& rng,
                                 std::vector<Eigen::Vector3f>& inliers) {
  const std::size_t n = samples.size();
  if (n < 3) return std::nullopt;
  const float threshold = static_cast<float>(params.distance_threshold_m);
  std::optional<Plane> best;
  std::size_t best_count = 0;
  for (int it = 0; it < params.max_iterations; ++it) {
    const std::size_t a = rng() % n;
    const std::size_t b = rng() % n;
    const std::size_t c = rng() % n;
    if (a == b || b == c || a == c) continue;
    const auto plane =
        PlaneFrom3(cloud.points[samples[a]], cloud.points[samples[b]], cloud.points[samples[c]]);
    if (!plane) continue;
    std::size_t count = 0;
    for (const std::int32_t s : samples) {
      count += std::abs(plane->SignedDistance(cloud.points[s])) <= threshold;
    }
    if (count > best_count) {
      best_count = count;
      best = plane;
    }
  }
  if (!best || best_count < 3) return std::nullopt;
  inliers.clear();
  for (const std::int32_t s : samples) {
    if (std::abs(best->SignedDistance(cloud.points[s])) <= threshold) {
      inliers.push_back(cloud.points[s]);
    }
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
  cloud_C.Validate();
  if (cloud_C.size() > 0 && !cloud_C.organized()) {
    throw std::invalid_argument(
        "the organized backend needs an organized cloud (height > 1); use the pcl backend");
  }
  result->Clear();
  Workspace& ws = *ws_;
  const std::size_t n = cloud_C.size();
  ws.kept.resize(n);
  int valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud_C.points[i];
    const bool ok = std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
    ws.kept[i] = ok;
    valid += ok;
  }
  result->num_valid_points = valid;
  if (valid == 0) {
    result->timing.total_ms = detail::MsSince(t0);
    return;
  }
  if (params_.outlier.enabled) {
    result->num_outliers = detail::RemovePixelOutliers(
        cloud_C, params_.outlier.pixel_neighbours_k, params_.outlier.stddev_mul,
        params_.outlier.depth_normalized, &ws.outliers, &ws.kept);
  }
  const auto t1 = Clock::now();
  result->timing.outlier_ms = detail::MsSince(t0);

  std::optional<Plane> plane = known_plane_C;
  result->plane_given = known_plane_C.has_value();
  if (!plane) {
    const int w = cloud_C.width;
    const int s = params_.plane.subsample_stride;
    ws.samples.clear();
    for (int v = s / 2; v < cloud_C.height; v += s) {
      for (int u = s / 2; u < w; u += s) {
        const std::int32_t i = v * w + u;
        if (ws.kept[i]) ws.samples.push_back(i);
      }
    }
    ws.rng.seed(params_.plane.seed);
    plane = RansacPlane(cloud_C, ws.samples, params_.plane, ws.rng, ws.inliers);
  }
  if (!plane) {
    result->status = SegmentationStatus::kNoPlane;
    result->timing.plane_ms = detail::MsSince(t1);
    result->timing.total_ms = detail::MsSince(t0);
    return;
  }
  result->status = SegmentationStatus::kOk;
  result->plane_C = *plane;
  result->X_CP = PlaneFrame(*plane);
  const float margin = static_cast<float>(params_.plane.ground_margin_m);
  ws.parent.resize(n);
  int ground = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool object = ws.kept[i] && plane->SignedDistance(cloud_C.points[i]) > margin;
    ground += ws.kept[i] && !object;
    ws.parent[i] = object ? static_cast<std::int32_t>(i) : -1;
  }
  result->num_ground_points = ground;
  const auto t2 = Clock::now();
  result->timing.plane_ms = detail::MsSince(t1);

  const int w = cloud_C.width;
  const int h = cloud_C.height;
  const int r = params_.cluster.neighbour_radius_px;
  const float tol2 = static_cast<float>(params_.cluster.tolerance_m * params_.cluster.tolerance_m);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::int32_t i = v * w + u;
      if (ws.parent[i] < 0) continue;
      const Eigen::Vector3f& p = cloud_C.points[i];
      for (int dv = 0; dv <= r && v + dv < h; ++dv) {
        for (int du = dv == 0 ? 1 : -r; du <= r; ++du) {
          const int uu = u + du;
          if (uu < 0 || uu >= w) continue;
          const std::int32_t j = (v + dv) * w + uu;
          if (ws.parent[j] < 0) continue;
          if ((cloud_C.points[j] - p).squaredNorm() < tol2) Unite(ws.parent, i, j);
        }
      }
    }
  }
  ws.count.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (ws.parent[i] < 0) continue;
    ws.parent[i] = Find(ws.parent, static_cast<std::int32_t>(i));
    ++ws.count[ws.parent[i]];
  }
  ws.cluster.assign(n, -1);
  ws.offset.clear();
  int num_clusters = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (ws.parent[i] != static_cast<std::int32_t>(i)) continue;
    const int c = ws.count[i];
    if (c < params_.cluster.min_points || c > params_.cluster.max_points) continue;
    ws.cluster[i] = num_clusters++;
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
  for (std::size_t i = 0; i < n; ++i) {
    if (ws.parent[i] < 0) continue;
    const int c = ws.cluster[ws.parent[i]];
    if (c < 0) continue;
    ws.grouped[fill[c]++] = static_cast<std::int32_t>(i);
    result->labels[i] = static_cast<std::uint16_t>(std::min(c + 1, 65535));
  }
  for (int c = 0; c < num_clusters; ++c) {
    const int begin = ws.offset[c];
    const int end = c + 1 < num_clusters ? ws.offset[c + 1] : total;
    AppendSegment(cloud_C, {ws.grouped.data() + begin, static_cast<std::size_t>(end - begin)},
                  result);
  }
  result->timing.cluster_ms = detail::MsSince(t2);
  result->timing.total_ms = detail::MsSince(t0);
}

}  // namespace pushgrasp
