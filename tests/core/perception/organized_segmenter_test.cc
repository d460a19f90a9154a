#include "pushgrasp/core/perception/organized_segmenter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "perception/pixel_outliers.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

testing::SyntheticScene Scene(int width, int height, std::uint64_t seed) {
  testing::SyntheticSceneParams p;
  p.width = width;
  p.height = height;
  p.seed = seed;
  return testing::MakeSyntheticScene(p);
}

// For each segment, the object label covering most of its pixels and the pixel IoU with the part
// of that object a perfect S1 can see: its pixels standing above the ground margin. The outlier
// test also removes the rim of each object (half its window lies on the ground), which at 320x240
// costs a 3 cm stone a third of its pixels, hence the IoU >= 0.5 criterion of the issue.
struct Match {
  int object = 0;
  double iou = 0.0;
};
std::vector<Match> MatchSegments(const SegmentationResult& r, const testing::SyntheticScene& s) {
  const float margin = static_cast<float>(PlaneParams{}.ground_margin_m);
  std::map<int, int> object_pixels;
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    const Eigen::Vector3f& p = s.cloud_C.points[i];
    if (s.labels[i] > 0 && std::isfinite(p.z()) && s.plane_C.SignedDistance(p) > margin) {
      ++object_pixels[s.labels[i]];
    }
  }
  std::vector<Match> matches;
  for (const Segment& seg : r.segments) {
    std::map<int, int> hits;
    for (std::int32_t i : r.SegmentIndices(seg)) ++hits[s.labels[i]];
    int best = 0, best_hits = 0;
    for (auto [label, n] : hits) {
      if (label > 0 && n > best_hits) best = label, best_hits = n;
    }
    const double uni = seg.num_points() + (best ? object_pixels[best] : 0) - best_hits;
    matches.push_back({best, uni > 0 ? best_hits / uni : 0.0});
  }
  return matches;
}

class OrganizedSegmenterScenes : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

TEST_P(OrganizedSegmenterScenes, OneSegmentPerObject) {
  const auto [w, h, seed] = GetParam();
  const auto scene = Scene(w, h, static_cast<std::uint64_t>(seed));
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(scene.cloud_C, std::nullopt, &result);
  ASSERT_EQ(result.status, SegmentationStatus::kOk);
  EXPECT_EQ(result.segments.size(), scene.objects.size());
  EXPECT_GT(result.num_outliers, 0);
  EXPECT_LT(std::acos(std::min(1.0f, result.plane_C.normal.dot(scene.plane_C.normal))), 0.01f);
  EXPECT_NEAR(result.plane_C.d, scene.plane_C.d, 0.003f);
  std::vector<int> seen(scene.objects.size() + 1, 0);
  for (const Match& m : MatchSegments(result, scene)) {
    ASSERT_GT(m.object, 0);
    EXPECT_GE(m.iou, 0.5) << "object " << m.object;
    ++seen[m.object];
  }
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_EQ(seen[k], 1) << "object " << k;
  // Labels agree with the index lists.
  ASSERT_EQ(result.labels.size(), scene.cloud_C.size());
  for (const Segment& s : result.segments) {
    for (std::int32_t i : result.SegmentIndices(s)) ASSERT_EQ(result.labels[i], s.id);
  }
}

INSTANTIATE_TEST_SUITE_P(Resolutions, OrganizedSegmenterScenes,
                         ::testing::Values(std::tuple{640, 480, 1}, std::tuple{640, 480, 2},
                                           std::tuple{320, 240, 3}, std::tuple{320, 240, 4},
                                           std::tuple{214, 160, 5}));

// The pixel-level algorithm the optimised one must reproduce: outlier mask (the 3x3 or, for frames
// below outlier.wide_window_below_pixels, the 5x5 statistic), ground test against
// the given plane, union-find over every pixel and its neighbours within r rows and columns, size
// limits; clusters numbered by their first pixel in raster order, labels 1-based.
std::vector<std::uint16_t> ReferenceLabels(const PointCloud& cloud, const Plane& plane,
                                           const SegmentationParams& params) {
  const int w = cloud.width, h = cloud.height;
  const std::size_t n = cloud.size();
  std::vector<std::uint8_t> kept(n);
  for (std::size_t i = 0; i < n; ++i) kept[i] = cloud.points[i].allFinite();
  detail::PixelOutlierWorkspace ws;
  const OutlierParams& o = params.outlier;
  if (n < static_cast<std::size_t>(o.wide_window_below_pixels)) {  // small frames: 5x5 window
    const auto stats = detail::ComputeWidePixelOutlierMeans(cloud, o.wide_window_k, o.stddev_mul,
                                                            kept.data(), &ws);
    for (std::size_t i = 0; i < n; ++i) kept[i] = kept[i] && ws.mean[i] <= stats.threshold;
  } else {
    detail::RemovePixelOutliers(cloud, o.pixel_neighbours_k, o.stddev_mul, o.depth_normalized, &ws,
                                &kept);
  }
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (kept[i] && plane.SignedDistance(cloud.points[i]) > params.plane.ground_margin_m) {
      parent[i] = static_cast<int>(i);
    }
  }
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const int r = params.cluster.neighbour_radius_px;
  const float tol2 = static_cast<float>(params.cluster.tolerance_m * params.cluster.tolerance_m);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (parent[i] < 0) continue;
      for (int dv = 0; dv <= r && v + dv < h; ++dv) {
        for (int du = dv == 0 ? 1 : -r; du <= r; ++du) {
          if (u + du < 0 || u + du >= w) continue;
          const int j = (v + dv) * w + u + du;
          if (parent[j] < 0 || (cloud.points[j] - cloud.points[i]).squaredNorm() >= tol2) continue;
          const int a = find(i), b = find(j);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  }
  std::map<int, int> size, id;
  for (std::size_t i = 0; i < n; ++i) {
    if (parent[i] >= 0) ++size[find(static_cast<int>(i))];
  }
  int next = 0;
  for (const auto& [root, count] : size) {
    if (count >= params.cluster.min_points && count <= params.cluster.max_points) id[root] = ++next;
  }
  std::vector<std::uint16_t> labels(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (parent[i] < 0) continue;
    const auto it = id.find(find(static_cast<int>(i)));
    if (it != id.end()) labels[i] = static_cast<std::uint16_t>(it->second);
  }
  return labels;
}

// Run-based components, vector kernels and fused passes give exactly the pixel algorithm's labels
// (the plane is given, so RANSAC plays no part), with holes, noise and wider neighbourhoods.
class OrganizedSegmenterReference
    : public ::testing::TestWithParam<std::tuple<int, int, int, double>> {};

TEST_P(OrganizedSegmenterReference, SameLabelsAsPixelAlgorithm) {
  const auto [w, h, radius, tolerance] = GetParam();
  testing::SyntheticSceneParams sp;
  sp.width = w;
  sp.height = h;
  sp.noise_sigma_m = 0.002;
  sp.flying_fraction = 0.02;
  sp.seed = 21;
  testing::SyntheticScene scene = testing::MakeSyntheticScene(sp);
  for (std::size_t i = 0; i < scene.cloud_C.size(); i += 37) {  // scattered holes
    scene.cloud_C.points[i] = Eigen::Vector3f::Constant(NAN);
  }
  SegmentationParams params;
  params.cluster.neighbour_radius_px = radius;
  params.cluster.tolerance_m = tolerance;
  OrganizedSegmenter segmenter(params);
  SegmentationResult result;
  segmenter.Segment(scene.cloud_C, scene.plane_C, &result);
  const auto expected = ReferenceLabels(scene.cloud_C, scene.plane_C, params);
  ASSERT_EQ(result.labels.size(), expected.size());
  int differ = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) differ += result.labels[i] != expected[i];
  EXPECT_EQ(differ, 0);
  EXPECT_GE(result.segments.size(), scene.objects.size());
  for (const Segment& s : result.segments) {
    const auto idx = result.SegmentIndices(s);
    EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, OrganizedSegmenterReference,
    ::testing::Values(std::tuple{640, 480, 1, 0.01}, std::tuple{320, 240, 1, 0.01},
                      std::tuple{214, 160, 1, 0.01}, std::tuple{320, 240, 2, 0.01},
                      std::tuple{321, 239, 3, 0.02}, std::tuple{214, 160, 4, 0.005}));

// Frames below outlier.wide_window_below_pixels take the 5x5 statistic, the others the 3x3 one.
TEST(OrganizedSegmenterTest, SmallFramesTakeTheWideWindow) {
  for (const auto& [w, h] : {std::pair{214, 160}, std::pair{320, 240}}) {
    testing::SyntheticSceneParams sp;
    sp.width = w;
    sp.height = h;
    sp.noise_sigma_m = 0.002;
    sp.flying_fraction = 0.02;
    const testing::SyntheticScene scene = testing::MakeSyntheticScene(sp);
    const SegmentationParams params;
    detail::PixelOutlierWorkspace ws;
    const bool wide = w * h < params.outlier.wide_window_below_pixels;
    EXPECT_EQ(wide, w == 214);
    const detail::OutlierStatistics stats =
        wide ? detail::ComputeWidePixelOutlierMeans(scene.cloud_C, params.outlier.wide_window_k,
                                                    params.outlier.stddev_mul, nullptr, &ws)
             : detail::ComputePixelOutlierMeans(scene.cloud_C, params.outlier.pixel_neighbours_k,
                                                params.outlier.stddev_mul,
                                                params.outlier.depth_normalized, nullptr, &ws);
    int outliers = 0;
    for (std::size_t i = 0; i < scene.cloud_C.size(); ++i) {
      outliers += scene.cloud_C.points[i].allFinite() && !(ws.mean[i] <= stats.threshold);
    }
    OrganizedSegmenter segmenter(params);
    SegmentationResult result;
    segmenter.Segment(scene.cloud_C, scene.plane_C, &result);
    EXPECT_EQ(result.num_outliers, outliers) << w << "x" << h;
    // And 0 turns the wide window off.
    SegmentationParams narrow;
    narrow.outlier.wide_window_below_pixels = 0;
    OrganizedSegmenter(narrow).Segment(scene.cloud_C, scene.plane_C, &result);
    if (wide) {
      EXPECT_NE(result.num_outliers, outliers);
    }
  }
}

TEST(OrganizedSegmenterTest, MinimumAreaTreatsAStoneAlikeAtAnyDepthAndResolution) {
  // A 3 cm stone and a 1 cm pebble (1 cm^2 from above, below the 1.5 cm^2 limit), seen at 0.6 m
  // at 640x480 and at 1.2 m at 320x240: the pebble covers about 90 pixels in the first frame and
  // 6 in the second. A point count keeps it in one and drops it in the other; the area limit
  // drops it in both and keeps the stone in both.
  using Obj = testing::SyntheticObject;
  for (const bool area : {false, true}) {
    int pebbles_kept = 0;
    for (const auto& [width, distance] : {std::pair{640, 0.6}, std::pair{320, 1.2}}) {
      testing::SyntheticSceneParams sp;
      sp.width = width;
      sp.height = width * 3 / 4;
      sp.distance_m = distance;
      sp.flying_fraction = 0.0;
      sp.objects = {Obj{Obj::Kind::kEllipsoid, {-0.05f, 0.0f}, 0.0f, {0.04f, 0.04f, 0.03f}},
                    Obj{Obj::Kind::kBox, {0.05f, 0.0f}, 0.0f, {0.01f, 0.01f, 0.025f}}};
      const testing::SyntheticScene scene = testing::MakeSyntheticScene(sp);
      SegmentationParams params;
      params.cluster.min_area_m2 = area ? 1.5e-4 : 0.0;
      // On a bare plane the outlier statistic is narrow enough to strip a small stone's slopes
      // at 320x240; this test is about the size limit alone.
      params.outlier.enabled = false;
      OrganizedSegmenter segmenter(params);
      SegmentationResult r;
      segmenter.Segment(scene.cloud_C, std::nullopt, &r);
      ASSERT_EQ(r.status, SegmentationStatus::kOk);
      std::map<int, int> objects_per_segment;  // label of the object under each segment
      bool stone = false, pebble = false;
      for (const Segment& s : r.segments) {
        std::map<int, int> votes;
        for (const std::int32_t i : r.SegmentIndices(s)) {
          ++votes[scene.labels[i]];
          EXPECT_EQ(r.labels[i], s.id);
        }
        const int label = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                            return a.second < b.second;
                          })->first;
        stone |= label == 1;
        pebble |= label == 2;
      }
      EXPECT_TRUE(stone) << width << " px at " << distance << " m, " << r.segments.size()
                         << " segments, " << r.num_valid_points << " valid";
      if (area) {
        EXPECT_FALSE(pebble) << width << " px at " << distance << " m";
      }
      pebbles_kept += pebble;
    }
    if (!area) {
      EXPECT_EQ(pebbles_kept, 1);  // kept at 0.6 m only
    }
  }
}

TEST(OrganizedSegmenterTest, MinCoreShareDropsThinStripsAndKeepsStones) {
  // A strip 12 cm long, 5 mm wide, 1.5 cm high (a rim seen edge-on) beside a 5 cm stone, at 0.8 m:
  // probes 6 mm away along rows and columns (4 pixels here) leave the strip no core pixel, the
  // stone about a third of its pixels (a 4 cm stone a quarter: the test is harsh on small
  // stones, hence off by default).
  using Obj = testing::SyntheticObject;
  testing::SyntheticSceneParams sp;
  sp.flying_fraction = 0.0;
  sp.objects = {Obj{Obj::Kind::kEllipsoid, {-0.06f, 0.0f}, 0.0f, {0.05f, 0.05f, 0.03f}},
                Obj{Obj::Kind::kBox, {0.06f, 0.0f}, 0.3f, {0.12f, 0.005f, 0.015f}}};
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(sp);
  for (const double share : {0.0, 0.15}) {
    SegmentationParams params;
    params.cluster.min_core_share = share;
    params.cluster.core_radius_m = 0.006;
    OrganizedSegmenter segmenter(params);
    SegmentationResult r;
    segmenter.Segment(scene.cloud_C, std::nullopt, &r);
    ASSERT_EQ(r.status, SegmentationStatus::kOk);
    bool stone = false, strip = false;
    for (const Segment& s : r.segments) {
      int votes[3] = {0, 0, 0};
      for (const std::int32_t i : r.SegmentIndices(s)) {
        ++votes[std::min<int>(scene.labels[i], 2)];
        EXPECT_EQ(r.labels[i], s.id);
      }
      stone |= votes[1] > votes[0] + votes[2];
      strip |= votes[2] > votes[0] + votes[1];
    }
    EXPECT_TRUE(stone) << "min_core_share " << share;
    EXPECT_EQ(strip, share == 0.0) << "min_core_share " << share;
  }
}

TEST(OrganizedSegmenterTest, KnownPlaneSkipsEstimation) {
  const auto scene = Scene(320, 240, 8);
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(scene.cloud_C, scene.plane_C, &result);
  EXPECT_TRUE(result.plane_given);
  EXPECT_EQ(result.plane_C.d, scene.plane_C.d);
  EXPECT_EQ(result.segments.size(), scene.objects.size());
}

TEST(OrganizedSegmenterTest, SameInputSameOutput) {
  const auto scene = Scene(320, 240, 9);
  OrganizedSegmenter a, b;
  SegmentationResult ra, rb;
  a.Segment(scene.cloud_C, std::nullopt, &ra);
  b.Segment(scene.cloud_C, std::nullopt, &rb);
  a.Segment(scene.cloud_C, std::nullopt, &ra);  // reused buffers give the same result
  EXPECT_EQ(ra.labels, rb.labels);
  EXPECT_EQ(ra.indices, rb.indices);
  EXPECT_EQ(ra.plane_C.d, rb.plane_C.d);
}

TEST(OrganizedSegmenterTest, AllNanFrameIsAStatusNotAnError) {
  PointCloud cloud{64, 48, std::vector<Eigen::Vector3f>(64 * 48, Eigen::Vector3f::Constant(NAN))};
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(cloud, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kNoValidPoints);
  EXPECT_TRUE(result.segments.empty());
  EXPECT_EQ(result.num_valid_points, 0);
}

TEST(OrganizedSegmenterTest, EmptyCloudIsNoValidPoints) {
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(PointCloud{}, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kNoValidPoints);
}

TEST(OrganizedSegmenterTest, TooFewPointsForAPlane) {
  PointCloud cloud{8, 8, std::vector<Eigen::Vector3f>(64, Eigen::Vector3f::Constant(NAN))};
  cloud.points[9] = {0, 0, 1};
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(cloud, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kNoPlane);
}

TEST(OrganizedSegmenterTest, EmptyPlaneHasNoSegments) {
  testing::SyntheticSceneParams p;
  p.width = 320;
  p.height = 240;
  p.num_objects = 0;
  const auto scene = testing::MakeSyntheticScene(p);
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(scene.cloud_C, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kOk);
  EXPECT_TRUE(result.segments.empty());
}

TEST(OrganizedSegmenterTest, RejectsBadInput) {
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  PointCloud flat{10, 1, std::vector<Eigen::Vector3f>(10, Eigen::Vector3f(0, 0, 1))};
  EXPECT_THROW(segmenter.Segment(flat, std::nullopt, &result), std::invalid_argument);
  PointCloud inconsistent{10, 10, std::vector<Eigen::Vector3f>(99)};
  EXPECT_THROW(segmenter.Segment(inconsistent, std::nullopt, &result), std::invalid_argument);
  SegmentationParams bad;
  bad.cluster.min_points = 0;
  EXPECT_THROW(OrganizedSegmenter{bad}, std::invalid_argument);
}

TEST(OrganizedSegmenterTest, FramesWithoutAPlaneOrValidPointsStillGetTheirLabels) {
  // `detect --out` wrote no segments.png for such a frame ("cannot write 0 values").
  PointCloud cloud;
  cloud.width = 320;
  cloud.height = 240;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.assign(320 * 240, Eigen::Vector3f::Constant(nan));
  OrganizedSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(cloud, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kNoValidPoints);
  EXPECT_EQ(result.labels, std::vector<std::uint16_t>(320 * 240, 0));
  cloud.points[100] = {0.0f, 0.0f, 1.0f};
  cloud.points[5000] = {0.1f, 0.0f, 1.0f};
  cloud.points[9000] = {0.0f, 0.1f, 1.2f};
  segmenter.Segment(cloud, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kNoPlane);
  EXPECT_EQ(result.labels, std::vector<std::uint16_t>(320 * 240, 0));
}

}  // namespace
}  // namespace pushgrasp
