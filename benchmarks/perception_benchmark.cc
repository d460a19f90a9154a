// S1/S2 per-frame cost, PCL reference vs. organized backend, on a seeded synthetic ten-stone scene
// at the paper's camera resolutions (640x480, 320x240, 214x160).
//
// Frames: the same ten objects (seed 1) seen with stereo-like noise (2 mm depth noise, 2 % flying
// pixels with a 5 cm Gaussian along the ray); frame f of a resolution has noise seed 100 + f.
//
// - BM_S1/<backend>/<width>: one Segment() call; the segmenter's own per-stage `timing` fields are
//   reported as counters (ms, averaged over the iterations).
// - BM_PclSor, BM_PclSac, BM_PclCluster: the PCL stages alone, as the PCL backend calls them.
// - BM_S2/<width>: GenerateHypotheses on the organized backend's segments.
// - BM_TemporalFilter/<width>: one frame's PushFrame + FilterHypotheses with kappa = 10 frames
// held.
// - BM_OrganizedOutliers/<width>: the organized outlier statistic alone (one streaming pass).
// - BM_S1KnownPlane/<width>: organized S1 with the plane given (no RANSAC): outliers, ground
//   classification, runs and connected components, segments.
// - BM_FitPlaneLeastSquares/<width>: the refit on the ground points of the frame.
// - BM_ConvexHull, BM_MinAreaRectangle, BM_FitSegmentBox /<width>: S2's steps on the largest
//   segment of frame 0.
// - BM_Ratio/<width>: both backends, S1 then S2, on the same frames in one process, interleaved so
//   both see the same machine load. Per backend, the median over the iterations of the thread CPU
//   time of S1 and of S1+S2 is reported (pcl_s1_ms, organized_s1_ms, ...), and `ratio_s1`,
//   `ratio` (S1+S2) = pcl median / organized median. Iterations are fixed per resolution; with
//   --benchmark_repetitions=N each repetition computes its own medians and ratios, and the
//   _median aggregate is the median of those. Quality against the ground truth of frame 0, not
//   timed: `<backend>_matched` objects (of 10) matched by a segment with pixel IoU >= 0.8, and
//   `<backend>_mean_iou`.

#include <benchmark/benchmark.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <time.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "perception/pixel_outliers.h"
#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/reference/pcl_segmenter.h"
#include "testing/measure.h"
#include "testing/segmentation_score.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

constexpr int kNumFrames = 10;
using testing::Median;
using testing::ReadPass;
using testing::ThreadCpuMs;

int HeightFor(int width) { return width == 640 ? 480 : width == 320 ? 240 : 160; }

struct Frames {
  std::vector<testing::SyntheticScene> scenes;    // kNumFrames noise realisations, same objects
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud;  // frame 0 in PCL's type, organized
  pcl::IndicesPtr sor_kept;                       // frame 0 after SOR
  pcl::IndicesPtr above_plane;                    // frame 0 after SOR and ground removal
};

const Frames& FramesFor(int width) {
  static std::map<int, Frames> cache;
  auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  Frames f;
  testing::SyntheticSceneParams p;
  p.width = width;
  p.height = HeightFor(width);
  p.noise_sigma_m = 0.002;
  p.flying_fraction = 0.02;
  p.flying_sigma_m = 0.05;
  p.objects = testing::MakeSyntheticScene(p).objects;
  for (int i = 0; i < kNumFrames; ++i) {
    p.seed = 100 + static_cast<std::uint64_t>(i);
    f.scenes.push_back(testing::MakeSyntheticScene(p));
  }

  const PointCloud& cloud = f.scenes[0].cloud_C;
  f.pcl_cloud.reset(new pcl::PointCloud<pcl::PointXYZ>);
  f.pcl_cloud->resize(cloud.size());
  f.pcl_cloud->width = static_cast<std::uint32_t>(cloud.width);
  f.pcl_cloud->height = static_cast<std::uint32_t>(cloud.height);
  f.pcl_cloud->is_dense = false;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    (*f.pcl_cloud)[i].getVector3fMap() = cloud.points[i];
  }

  const SegmentationParams params;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(f.pcl_cloud);
  sor.setMeanK(params.outlier.mean_k);
  sor.setStddevMulThresh(params.outlier.stddev_mul);
  f.sor_kept.reset(new pcl::Indices);
  sor.filter(*f.sor_kept);
  std::erase_if(*f.sor_kept, [&](pcl::index_t i) { return !cloud.points[i].allFinite(); });

  PclSegmenter segmenter(params);
  SegmentationResult r;
  segmenter.Segment(cloud, std::nullopt, &r);
  f.above_plane.reset(new pcl::Indices);
  for (const pcl::index_t i : *f.sor_kept) {
    if (r.plane_C.SignedDistance(cloud.points[i]) > params.plane.ground_margin_m) {
      f.above_plane->push_back(i);
    }
  }
  return cache.emplace(width, std::move(f)).first->second;
}

void Resolutions(benchmark::internal::Benchmark* b) {
  b->ArgName("width")->Arg(640)->Arg(320)->Arg(214)->Unit(benchmark::kMillisecond);
}

template <typename SegmenterT>
void BM_S1(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  SegmenterT segmenter{SegmentationParams{}};
  SegmentationResult r;
  SegmentationTiming sum;
  for (auto _ : state) {
    segmenter.Segment(f.scenes[0].cloud_C, std::nullopt, &r);
    benchmark::DoNotOptimize(r.segments.data());
    sum.outlier_ms += r.timing.outlier_ms;
    sum.plane_ms += r.timing.plane_ms;
    sum.cluster_ms += r.timing.cluster_ms;
    sum.total_ms += r.timing.total_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["outlier_ms"] = sum.outlier_ms / n;
  state.counters["plane_ms"] = sum.plane_ms / n;
  state.counters["cluster_ms"] = sum.cluster_ms / n;
  state.counters["total_ms"] = sum.total_ms / n;
  state.counters["segments"] = static_cast<double>(r.segments.size());
}
BENCHMARK(BM_S1<PclSegmenter>)->Name("BM_S1/pcl")->Apply(Resolutions);
BENCHMARK(BM_S1<OrganizedSegmenter>)->Name("BM_S1/organized")->Apply(Resolutions);

void BM_PclSor(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  const SegmentationParams params;
  pcl::Indices kept;
  for (auto _ : state) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(f.pcl_cloud);
    sor.setMeanK(params.outlier.mean_k);
    sor.setStddevMulThresh(params.outlier.stddev_mul);
    sor.filter(kept);
    benchmark::DoNotOptimize(kept.data());
  }
  state.counters["kept"] = static_cast<double>(kept.size());
}
BENCHMARK(BM_PclSor)->Apply(Resolutions);

void BM_PclSac(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  const SegmentationParams params;
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  for (auto _ : state) {
    pcl::SACSegmentation<pcl::PointXYZ> sac;
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(params.plane.distance_threshold_m);
    sac.setMaxIterations(params.plane.max_iterations);
    sac.setInputCloud(f.pcl_cloud);
    sac.setIndices(f.sor_kept);
    sac.segment(inliers, coefficients);
    benchmark::DoNotOptimize(inliers.indices.data());
  }
  state.counters["inliers"] = static_cast<double>(inliers.indices.size());
}
BENCHMARK(BM_PclSac)->Apply(Resolutions);

void BM_PclCluster(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  const SegmentationParams params;
  std::vector<pcl::PointIndices> clusters;
  for (auto _ : state) {
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>(false)));
    ec.setClusterTolerance(params.cluster.tolerance_m);
    ec.setMinClusterSize(params.cluster.min_points);
    ec.setMaxClusterSize(params.cluster.max_points);
    ec.setInputCloud(f.pcl_cloud);
    ec.setIndices(f.above_plane);
    clusters.clear();
    ec.extract(clusters);
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters.size());
}
BENCHMARK(BM_PclCluster)->Apply(Resolutions);

void BM_OrganizedOutliers(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  const OutlierParams p;
  detail::PixelOutlierWorkspace ws;
  for (auto _ : state) {
    const auto stats = detail::ComputePixelOutlierMeans(
        f.scenes[0].cloud_C, p.pixel_neighbours_k, p.stddev_mul, p.depth_normalized, nullptr, &ws);
    benchmark::DoNotOptimize(stats);
  }
}
BENCHMARK(BM_OrganizedOutliers)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_S1KnownPlane(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  OrganizedSegmenter segmenter;
  SegmentationResult r;
  const Plane plane = f.scenes[0].plane_C;
  for (auto _ : state) {
    segmenter.Segment(f.scenes[0].cloud_C, plane, &r);
    benchmark::DoNotOptimize(r.segments.data());
  }
  state.counters["segments"] = static_cast<double>(r.segments.size());
}
BENCHMARK(BM_S1KnownPlane)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_Floor(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  const bool copy = state.range(1) != 0;
  std::vector<Eigen::Vector3f> dst(f.scenes[0].cloud_C.size());
  std::size_t frame = 0;
  for (auto _ : state) {
    const PointCloud& cloud = f.scenes[frame].cloud_C;
    if (copy) {
      std::memcpy(static_cast<void*>(dst.data()), cloud.points.data(),
                  cloud.size() * sizeof(Eigen::Vector3f));
      benchmark::DoNotOptimize(dst.data());
      benchmark::ClobberMemory();
    } else {
      benchmark::DoNotOptimize(ReadPass(cloud));
    }
    frame = (frame + 1) % f.scenes.size();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(f.scenes[0].cloud_C.size() * 12));
}
BENCHMARK(BM_Floor)
    ->ArgNames({"width", "copy"})
    ->ArgsProduct({{640, 320, 214}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

void BM_FitPlaneLeastSquares(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  const testing::SyntheticScene& scene = f.scenes[0];
  std::vector<Eigen::Vector3f> ground;
  for (std::size_t i = 0; i < scene.labels.size(); ++i) {
    if (scene.labels[i] == 0 && scene.cloud_C.points[i].allFinite()) {
      ground.push_back(scene.cloud_C.points[i]);
    }
  }
  for (auto _ : state) benchmark::DoNotOptimize(FitPlaneLeastSquares(ground));
  state.counters["points"] = static_cast<double>(ground.size());
}
BENCHMARK(BM_FitPlaneLeastSquares)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

// The largest segment of frame 0 (organized backend), in the plane frame.
std::vector<Eigen::Vector3f> LargestSegment(const Frames& f) {
  OrganizedSegmenter segmenter;
  SegmentationResult seg;
  segmenter.Segment(f.scenes[0].cloud_C, std::nullopt, &seg);
  const Segment* best = &seg.segments.at(0);
  for (const Segment& s : seg.segments) {
    if (s.num_points() > best->num_points()) best = &s;
  }
  const auto pts = seg.SegmentPoints(*best);
  return {pts.begin(), pts.end()};
}

void BM_ConvexHull(benchmark::State& state) {
  const std::vector<Eigen::Vector3f> seg =
      LargestSegment(FramesFor(static_cast<int>(state.range(0))));
  std::vector<Eigen::Vector2f> projected, hull;
  for (auto _ : state) {
    projected.clear();
    for (const auto& p : seg) projected.push_back(p.head<2>());
    ConvexHull(projected, &hull);
    benchmark::DoNotOptimize(hull.data());
  }
  state.counters["points"] = static_cast<double>(seg.size());
  state.counters["hull"] = static_cast<double>(hull.size());
}
BENCHMARK(BM_ConvexHull)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_MinAreaRectangle(benchmark::State& state) {
  const std::vector<Eigen::Vector3f> seg =
      LargestSegment(FramesFor(static_cast<int>(state.range(0))));
  std::vector<Eigen::Vector2f> projected, hull;
  for (const auto& p : seg) projected.push_back(p.head<2>());
  ConvexHull(projected, &hull);
  for (auto _ : state) benchmark::DoNotOptimize(MinAreaRectangle(hull));
  state.counters["hull"] = static_cast<double>(hull.size());
}
BENCHMARK(BM_MinAreaRectangle)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_FitSegmentBox(benchmark::State& state) {
  const std::vector<Eigen::Vector3f> seg =
      LargestSegment(FramesFor(static_cast<int>(state.range(0))));
  const GraspParams params;
  GraspWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(FitSegmentBox(1, seg, params, &ws));
  state.counters["points"] = static_cast<double>(seg.size());
}
BENCHMARK(BM_FitSegmentBox)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_S2(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  OrganizedSegmenter segmenter;
  SegmentationResult seg;
  segmenter.Segment(f.scenes[0].cloud_C, std::nullopt, &seg);
  const GraspParams params;
  GraspWorkspace ws;
  GraspResult grasps;
  for (auto _ : state) {
    GenerateHypotheses(seg, params, &ws, &grasps);
    benchmark::DoNotOptimize(grasps.hypotheses.data());
  }
  state.counters["segments"] = static_cast<double>(seg.segments.size());
  state.counters["hypotheses"] = static_cast<double>(grasps.hypotheses.size());
  state.counters["s_per_hypothesis"] = benchmark::Counter(
      static_cast<double>(std::max<std::size_t>(grasps.hypotheses.size(), 1)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_S2)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_TemporalFilter(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  OrganizedSegmenter segmenter;
  SegmentationResult seg;
  const GraspParams grasp_params;
  GraspWorkspace ws;
  std::vector<GraspResult> frames(kNumFrames);
  for (int i = 0; i < kNumFrames; ++i) {
    segmenter.Segment(f.scenes[i].cloud_C, std::nullopt, &seg);
    GenerateHypotheses(seg, grasp_params, &ws, &frames[i]);
  }
  const TemporalFilterParams params;
  TemporalFilterState filter;
  for (const GraspResult& g : frames) PushFrame(g.hypotheses, params, &filter);
  std::vector<FilteredHypothesis> out;
  std::size_t next = 0;
  for (auto _ : state) {
    PushFrame(frames[next].hypotheses, params, &filter);
    FilterHypotheses(params, &filter, &out);
    benchmark::DoNotOptimize(out.data());
    next = (next + 1) % frames.size();
  }
  std::size_t held = 0;
  for (const auto& frame : filter.frames) held += frame.size();
  state.counters["theta"] = static_cast<double>(held);
  state.counters["theta_prime"] = static_cast<double>(out.size());
}
BENCHMARK(BM_TemporalFilter)->Apply(Resolutions)->Unit(benchmark::kMicrosecond);

void BM_Ratio(benchmark::State& state) {
  const Frames& f = FramesFor(static_cast<int>(state.range(0)));
  PclSegmenter pcl;
  OrganizedSegmenter organized;
  const GraspParams grasp_params;
  GraspWorkspace ws;
  SegmentationResult seg;
  GraspResult grasps;
  std::vector<double> s1[2], s1s2[2], floor;
  double segments[2] = {0.0, 0.0}, hypotheses[2] = {0.0, 0.0};
  Segmenter* backends[2] = {&pcl, &organized};
  std::size_t frame = 0;
  for (auto _ : state) {
    const PointCloud& cloud = f.scenes[frame].cloud_C;
    for (int b = 0; b < 2; ++b) {
      const double t0 = ThreadCpuMs();
      backends[b]->Segment(cloud, std::nullopt, &seg);
      const double t1 = ThreadCpuMs();
      GenerateHypotheses(seg, grasp_params, &ws, &grasps);
      const double t2 = ThreadCpuMs();
      benchmark::DoNotOptimize(grasps.hypotheses.data());
      s1[b].push_back(t1 - t0);
      s1s2[b].push_back(t2 - t0);
      segments[b] = static_cast<double>(seg.segments.size());
      hypotheses[b] = static_cast<double>(grasps.hypotheses.size());
    }
    const double t0 = ThreadCpuMs();
    benchmark::DoNotOptimize(ReadPass(cloud));
    floor.push_back(ThreadCpuMs() - t0);
    frame = (frame + 1) % f.scenes.size();
  }
  const double pcl_s1 = Median(s1[0]), org_s1 = Median(s1[1]);
  const double pcl_s1s2 = Median(s1s2[0]), org_s1s2 = Median(s1s2[1]);
  state.counters["pcl_s1_ms"] = pcl_s1;
  state.counters["organized_s1_ms"] = org_s1;
  state.counters["pcl_s1s2_ms"] = pcl_s1s2;
  state.counters["organized_s1s2_ms"] = org_s1s2;
  state.counters["ratio_s1"] = org_s1 > 0.0 ? pcl_s1 / org_s1 : 0.0;
  state.counters["ratio"] = org_s1s2 > 0.0 ? pcl_s1s2 / org_s1s2 : 0.0;
  const double floor_ms = Median(floor);
  state.counters["floor_read_ms"] = floor_ms;
  state.counters["organized_over_floor"] = floor_ms > 0.0 ? org_s1s2 / floor_ms : 0.0;
  state.counters["pcl_segments"] = segments[0];
  state.counters["organized_segments"] = segments[1];
  state.counters["pcl_hypotheses"] = hypotheses[0];
  state.counters["organized_hypotheses"] = hypotheses[1];
  const testing::SyntheticScene& scene = f.scenes[0];
  const int num_objects = static_cast<int>(scene.objects.size());
  for (int b = 0; b < 2; ++b) {
    backends[b]->Segment(scene.cloud_C, std::nullopt, &seg);
    const testing::SegmentationScore score =
        testing::ScoreSegmentation(scene.labels, num_objects, seg, 0.8);
    const std::string prefix = b == 0 ? "pcl_" : "organized_";
    state.counters[prefix + "matched"] = score.matched;
    state.counters[prefix + "mean_iou"] = score.mean_iou;
  }
}
BENCHMARK(BM_Ratio)->ArgName("width")->Arg(640)->Iterations(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ratio)->ArgName("width")->Arg(320)->Iterations(15)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ratio)->ArgName("width")->Arg(214)->Iterations(25)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pushgrasp
