// pushgrasp bench: S1 + S2 of both backends on the same frames in one process (simulated frames of
// a scatter scene with ground-truth labels, or organized PCD files), with per-stage medians, the
// pcl/organized ratio, quality against the truth, allocations per frame and peak RSS; S3 with IK
// (core's SelectGrasp over the simulated robot's KinematicsReachability) for 50 hypotheses on the
// bed; optionally a scale study (cost against resolution, against the number of stones, and S3's
// cost against the number of hypotheses) plotted to PNG.

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "commands.h"
#include "pushgrasp/core/action/selection.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/core/perception/workspace.h"
#include "pushgrasp/io/config.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "pushgrasp/reference/pcl_segmenter.h"
#include "pushgrasp/robot/collection.h"
#include "pushgrasp/sim/grasp_samples.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/sim_camera.h"
#include "pushgrasp/sim/sim_robot.h"
#include "pushgrasp/sim/simulation.h"
#include "pushgrasp/viz/plot.h"
#include "testing/allocation_counter.h"
#include "testing/measure.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Median;
using testing::ReadPass;
using testing::ThreadCpuMs;

struct BenchOptions {
  std::string camera = "S_M";
  int frames = 10;
  int repeat = 5;
  int stones = 10;
  std::string scenario = "scatter";
  std::string config;
  std::vector<std::string> inputs;
  std::vector<std::string> data;      // folders of real frames
  std::vector<std::string> backends;  // for --data; empty = all
  std::string scale_dir;
  bool json = false;
  bool crop = false;
};

struct BenchFrame {
  PointCloud cloud_C;
  std::vector<std::uint16_t> labels;  // sim truth per pixel, empty for files
};

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// The bench's scenario with `stones` stones. Crowded scenes (more than 10) take smaller stones
// that may nearly touch: the bed then holds 50.
sim::ScenarioParams BenchScenario(const BenchOptions& o, int stones) {
  sim::ScenarioParams p = sim::ResolveScenario(o.scenario);
  p.stones.count = stones;
  p.stones.num_scanned = std::min(p.stones.num_scanned, stones);
  if (stones > 10) {
    p.scatter.min_gap_m = std::min(p.scatter.min_gap_m, 0.005);
    p.scatter.margin_m = std::min(p.scatter.margin_m, 0.02);
    p.stones.max_size_m = std::min(p.stones.max_size_m, 0.06);
  }
  return p;
}

std::vector<BenchFrame> RenderFrames(const BenchOptions& o, sim::CameraModelParams model,
                                     int stones) {
  sim::ScenarioParams p = BenchScenario(o, stones);
  sim::ScenarioReport report;
  sim::Simulation simulation(sim::BuildScenarioWorld(p, {}, &report));
  simulation.Settle(p);
  sim::SimCamera camera(simulation, std::move(model));
  std::vector<BenchFrame> frames(static_cast<std::size_t>(o.frames));
  for (int f = 0; f < o.frames; ++f) {
    const sim::SimFrame frame =
        camera.Capture(simulation, DeriveSeed(p.seed, 0xbe2c0 + static_cast<unsigned>(f)));
    PointCloud& cloud = frames[f].cloud_C;
    DepthToCloud(frame.depth, frame.intrinsics, &cloud);
    frames[f].labels = frame.labels;
    if (o.crop) {
      // As the pipeline does before S1; what the crop removes is not asked of either backend.
      std::vector<std::uint8_t> before(cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) before[i] = cloud.points[i].allFinite();
      CropToWorkspace(frame.X_WC, WorkspaceRegion{}, &cloud);
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (before[i] && !cloud.points[i].allFinite()) frames[f].labels[i] = 0;
      }
    }
  }
  return frames;
}

// Object-level quality: a segment matches a stone when their pixel IoU is >= 0.5 (so at most one
// each way). Stones with fewer than `min_pixels` labelled pixels are not counted.
struct Quality {
  int segments = 0, stones = 0, matched = 0;
  std::map<std::string, int> unmatched;  // segments matching no stone, by their main truth label
  double iou_sum = 0.0;
  double precision() const { return segments ? static_cast<double>(matched) / segments : 1.0; }
  /// Precision over the segments on the bed: those mostly on walls, table, container or robot
  /// (label "other", which the pipeline's workspace crop removes) left out.
  double bed_precision() const {
    const auto it = unmatched.find("other");
    const int n = segments - (it == unmatched.end() ? 0 : it->second);
    return n > 0 ? static_cast<double>(matched) / n : 1.0;
  }
  double recall() const { return stones ? static_cast<double>(matched) / stones : 1.0; }
};

void Score(const std::vector<std::uint16_t>& labels, const SegmentationResult& seg, int min_pixels,
           Quality* q) {
  std::map<int, int> stone_pixels;
  for (const std::uint16_t l : labels) {
    if (l >= sim::kLabelStoneBase) ++stone_pixels[l];
  }
  for (const auto& [label, n] : stone_pixels) q->stones += n >= min_pixels;
  q->segments += static_cast<int>(seg.segments.size());
  for (const Segment& s : seg.segments) {
    std::map<int, int> hits;
    for (const std::int32_t i : seg.SegmentIndices(s)) {
      const std::uint16_t l = labels[static_cast<std::size_t>(i)];
      if (l >= sim::kLabelStoneBase) ++hits[l];
    }
    double best = 0.0;
    int best_label = 0;
    for (const auto& [label, n] : hits) {
      const double iou = static_cast<double>(n) / (s.num_points() + stone_pixels[label] - n);
      if (iou > best) best = iou, best_label = label;
    }
    if (best >= 0.5 && stone_pixels[best_label] >= min_pixels) {
      ++q->matched;
      q->iou_sum += best;
      continue;
    }
    std::map<int, int> all;
    for (const std::int32_t i : seg.SegmentIndices(s)) ++all[labels[static_cast<std::size_t>(i)]];
    const int main = std::max_element(all.begin(), all.end(), [](const auto& a, const auto& b) {
                       return a.second < b.second;
                     })->first;
    ++q->unmatched[main >= sim::kLabelStoneBase ? "stone_part"
                   : main == sim::kLabelBed     ? "bed"
                   : main == sim::kLabelBoulder ? "boulder"
                   : main == sim::kLabelOther   ? "other"
                                                : "none"];
  }
}

struct BackendRun {
  std::vector<double> outlier_ms, plane_ms, cluster_ms;  // the segmenter's own (wall) timing
  std::vector<double> s1_ms, s2_ms, total_ms;            // thread CPU time
  std::vector<double> per_hypothesis_ms;                 // (S1 + S2) / hypotheses, per frame
  std::vector<double> allocations;
  int segments = 0, hypotheses = 0;
  Quality quality;
};

void RunOnce(Segmenter& segmenter, const BenchFrame& frame, const GraspParams& grasp,
             SegmentationResult* seg, GraspWorkspace* ws, GraspResult* grasps, BackendRun* run) {
  const long a0 = testing::AllocationCount();
  const double t0 = ThreadCpuMs();
  segmenter.Segment(frame.cloud_C, std::nullopt, seg);
  const double t1 = ThreadCpuMs();
  GenerateHypotheses(*seg, grasp, ws, grasps);
  const double t2 = ThreadCpuMs();
  const long a1 = testing::AllocationCount();
  run->outlier_ms.push_back(seg->timing.outlier_ms);
  run->plane_ms.push_back(seg->timing.plane_ms);
  run->cluster_ms.push_back(seg->timing.cluster_ms);
  run->s1_ms.push_back(t1 - t0);
  run->s2_ms.push_back(t2 - t1);
  run->total_ms.push_back(t2 - t0);
  run->allocations.push_back(static_cast<double>(a1 - a0));
  run->segments = static_cast<int>(seg->segments.size());
  run->hypotheses = static_cast<int>(grasps->hypotheses.size());
  if (!grasps->hypotheses.empty()) {
    run->per_hypothesis_ms.push_back((t2 - t0) / static_cast<double>(grasps->hypotheses.size()));
  }
}

// Both backends over the same frames, interleaved frame by frame: PCL once per frame, the
// organized backend `repeat` times, each followed by the floor (one ReadPass of the frame, thread
// CPU ms into `floor_ms`). One untimed warm-up pass first (steady state).
std::pair<BackendRun, BackendRun> RunBoth(const std::vector<BenchFrame>& frames,
                                          const Config& config, int repeat,
                                          std::vector<double>* floor_ms) {
  volatile float sink = 0.0f;
  PclSegmenter pcl(config.segmentation);
  OrganizedSegmenter organized(config.segmentation);
  SegmentationResult seg;
  GraspWorkspace ws;
  GraspResult grasps;
  BackendRun runs[2];
  BackendRun scratch;
  for (const BenchFrame& f : frames) {
    RunOnce(organized, f, config.grasp, &seg, &ws, &grasps, &scratch);
  }
  for (const BenchFrame& f : frames) {
    RunOnce(pcl, f, config.grasp, &seg, &ws, &grasps, &runs[0]);
    if (!f.labels.empty())
      Score(f.labels, seg, config.segmentation.cluster.min_points, &runs[0].quality);
    for (int r = 0; r < repeat; ++r) {
      RunOnce(organized, f, config.grasp, &seg, &ws, &grasps, &runs[1]);
      const double t0 = ThreadCpuMs();
      sink = sink + ReadPass(f.cloud_C);
      floor_ms->push_back(ThreadCpuMs() - t0);
    }
    if (!f.labels.empty())
      Score(f.labels, seg, config.segmentation.cluster.min_points, &runs[1].quality);
  }
  return {runs[0], runs[1]};
}

json Summary(const BackendRun& r) {
  json j{{"outlier_ms", Median(r.outlier_ms)},
         {"plane_ms", Median(r.plane_ms)},
         {"cluster_ms", Median(r.cluster_ms)},
         {"s1_cpu_ms", Median(r.s1_ms)},
         {"s2_cpu_ms", Median(r.s2_ms)},
         {"s1s2_cpu_ms", Median(r.total_ms)},
         {"per_hypothesis_ms", Median(r.per_hypothesis_ms)},
         {"allocations_per_frame", nullptr},
         {"max_allocations_per_frame", nullptr},
         {"segments", r.segments},
         {"hypotheses", r.hypotheses},
         {"samples", r.total_ms.size()}};
  if (testing::AllocationCountingAvailable()) {
    j["allocations_per_frame"] = Median(r.allocations);
    j["max_allocations_per_frame"] =
        r.allocations.empty() ? 0.0 : *std::max_element(r.allocations.begin(), r.allocations.end());
  }
  if (r.quality.stones > 0 || r.quality.segments > 0) {
    j["quality"] = {
        {"precision", r.quality.precision()},
        {"bed_precision", r.quality.bed_precision()},
        {"recall", r.quality.recall()},
        {"mean_iou_matched", r.quality.matched ? r.quality.iou_sum / r.quality.matched : 0.0},
        {"segments", r.quality.segments},
        {"stones", r.quality.stones},
        {"matched", r.quality.matched},
        {"unmatched_segments", r.quality.unmatched}};
  }
  return j;
}

// The organized PCD/PLY frames under `dir` (recursively, sorted); unorganized clouds are left
// out and named on stderr.
std::vector<std::pair<std::string, PointCloud>> ReadDataFolder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw IoError(dir + ": not a folder (--data)");
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".pcd" || ext == ".ply")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, PointCloud>> frames;
  for (const fs::path& f : files) {
    PointCloud cloud = ReadPointCloud(f);
    if (!cloud.organized()) {
      std::fprintf(stderr, "pushgrasp bench: %s: unorganized, left out\n", f.c_str());
      continue;
    }
    frames.emplace_back(fs::relative(f, dir).string(), std::move(cloud));
  }
  if (frames.empty()) throw IoError(dir + ": no organized .pcd or .ply frame in it (--data)");
  return frames;
}

// One backend on one real frame: the first call of a fresh segmenter (cold buffers), then
// `repeat` steady calls (thread CPU ms, allocations).
json RealFrameRun(const std::string& backend, const SegmentationParams& params,
                  const GraspParams& grasp, const PointCloud& cloud_C, int repeat) {
  std::unique_ptr<Segmenter> segmenter = MakeSegmenter(backend, params);
  SegmentationResult seg;
  GraspWorkspace ws;
  GraspResult grasps;
  BenchFrame frame;
  frame.cloud_C = cloud_C;
  BackendRun cold, steady;
  RunOnce(*segmenter, frame, grasp, &seg, &ws, &grasps, &cold);
  for (int r = 0; r < repeat; ++r) RunOnce(*segmenter, frame, grasp, &seg, &ws, &grasps, &steady);
  json j = Summary(steady);
  j["first_s1s2_cpu_ms"] = cold.total_ms.front();
  const double s = Median(steady.total_ms);
  j["first_over_steady"] = s > 0 ? cold.total_ms.front() / s : 0.0;
  return j;
}

// Every backend on every real frame of the --data folders: per frame, and per backend the median
// and the worst frame.
json BenchRealFrames(const BenchOptions& o, const Config& config) {
  std::vector<std::string> backends = o.backends;
  if (backends.empty()) {
    backends = {"organized", "organized-split", "organized-nosplit", "lccp", "pcl"};
  }
  json frames = json::array();
  std::map<std::string, std::vector<double>> s1s2, s1, s2, ratio, allocs;
  for (const std::string& dir : o.data) {
    for (const auto& [name, cloud] : ReadInput([&] { return ReadDataFolder(dir); })) {
      json f{{"folder", dir}, {"file", name}, {"width", cloud.width}, {"height", cloud.height}};
      for (const std::string& b : backends) {
        // PCL's own backends take seconds per VGA frame: one steady call is enough.
        const int repeat = b == "pcl" || b == "lccp" ? 1 : o.repeat;
        json r = RealFrameRun(b, config.segmentation, config.grasp, cloud, repeat);
        s1s2[b].push_back(r["s1s2_cpu_ms"].get<double>());
        s1[b].push_back(r["s1_cpu_ms"].get<double>());
        s2[b].push_back(r["s2_cpu_ms"].get<double>());
        ratio[b].push_back(r["first_over_steady"].get<double>());
        if (!r["allocations_per_frame"].is_null()) {
          allocs[b].push_back(r["max_allocations_per_frame"].get<double>());
        }
        f["backends"][b] = r;
      }
      frames.push_back(f);
    }
  }
  json summary = json::object();
  for (const std::string& b : backends) {
    const auto worst = [](const std::vector<double>& v) {
      return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    };
    summary[b] = {{"frames", s1s2[b].size()},
                  {"median_s1_cpu_ms", Median(s1[b])},
                  {"median_s2_cpu_ms", Median(s2[b])},
                  {"median_s1s2_cpu_ms", Median(s1s2[b])},
                  {"worst_s1s2_cpu_ms", worst(s1s2[b])},
                  {"median_first_over_steady", Median(ratio[b])},
                  {"worst_first_over_steady", worst(ratio[b])},
                  {"max_allocations_per_steady_frame",
                   allocs[b].empty() ? json(nullptr) : json(worst(allocs[b]))}};
  }
  return {{"frames", frames}, {"backends", summary}};
}

void PrintRealFrames(const json& j) {
  std::printf(
      "\nreal frames: S1 + S2 thread CPU ms, steady median of the repeats (first call of a "
      "fresh segmenter / steady)\n");
  std::printf("%-56s %-18s %8s %8s %8s %7s %7s\n", "frame", "backend", "S1", "S2", "S1+S2",
              "first/x", "allocs");
  for (const json& f : j["frames"]) {
    for (const auto& [b, r] : f["backends"].items()) {
      const std::string allocs = r["max_allocations_per_frame"].is_null()
                                     ? "-"
                                     : std::to_string(r["max_allocations_per_frame"].get<int>());
      std::printf("%-56s %-18s %8.2f %8.2f %8.2f %7.2f %7s\n", f["file"].get<std::string>().c_str(),
                  b.c_str(), r["s1_cpu_ms"].get<double>(), r["s2_cpu_ms"].get<double>(),
                  r["s1s2_cpu_ms"].get<double>(), r["first_over_steady"].get<double>(),
                  allocs.c_str());
    }
  }
  std::printf("\n%-18s %6s %10s %10s %12s %12s %12s %8s\n", "backend", "frames", "S1 median",
              "S2 median", "S1+S2 median", "S1+S2 worst", "first/x worst", "allocs");
  for (const auto& [b, s] : j["backends"].items()) {
    const std::string allocs =
        s["max_allocations_per_steady_frame"].is_null()
            ? "-"
            : std::to_string(s["max_allocations_per_steady_frame"].get<int>());
    std::printf("%-18s %6d %10.2f %10.2f %12.2f %12.2f %12.2f %8s\n", b.c_str(),
                s["frames"].get<int>(), s["median_s1_cpu_ms"].get<double>(),
                s["median_s2_cpu_ms"].get<double>(), s["median_s1s2_cpu_ms"].get<double>(),
                s["worst_s1s2_cpu_ms"].get<double>(), s["worst_first_over_steady"].get<double>(),
                allocs.c_str());
  }
}

json BenchCamera(const std::string& name, const std::vector<BenchFrame>& frames,
                 const Config& config, int repeat) {
  std::vector<double> floor_ms;
  const auto [pcl, organized] = RunBoth(frames, config, repeat, &floor_ms);
  json j;
  j["camera"] = name;
  j["width"] = frames.empty() ? 0 : frames[0].cloud_C.width;
  j["height"] = frames.empty() ? 0 : frames[0].cloud_C.height;
  j["frames"] = frames.size();
  j["pcl"] = Summary(pcl);
  j["organized"] = Summary(organized);
  const double o = Median(organized.total_ms), o1 = Median(organized.s1_ms);
  j["ratio_s1s2"] = o > 0 ? Median(pcl.total_ms) / o : 0.0;
  j["ratio_s1"] = o1 > 0 ? Median(pcl.s1_ms) / o1 : 0.0;
  j["floor_read_ms"] = Median(floor_ms);
  j["organized_over_floor"] = Median(floor_ms) > 0 ? o / Median(floor_ms) : 0.0;
  return j;
}

void PrintCamera(const json& j) {
  std::printf("\n%s %dx%d, %d frames\n", j["camera"].get<std::string>().c_str(),
              j["width"].get<int>(), j["height"].get<int>(), j["frames"].get<int>());
  std::printf("%-10s %8s %8s %8s | %8s %8s %8s %9s %7s %5s %5s %17s\n", "backend", "outlier",
              "plane", "cluster", "S1 cpu", "S2 cpu", "S1+S2", "per hyp", "allocs", "segs", "hyps",
              "P / P bed / R");
  for (const char* b : {"pcl", "organized"}) {
    const json& s = j[b];
    std::string pr = "-";
    if (s.contains("quality")) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.3f/%.3f/%.3f", s["quality"]["precision"].get<double>(),
                    s["quality"]["bed_precision"].get<double>(),
                    s["quality"]["recall"].get<double>());
      pr = buf;
    }
    const std::string allocs =
        s["allocations_per_frame"].is_null()
            ? "-"
            : std::to_string(std::lround(s["allocations_per_frame"].get<double>()));
    std::printf("%-10s %8.3f %8.3f %8.3f | %8.3f %8.3f %8.3f %9.4f %7s %5d %5d %17s\n", b,
                s["outlier_ms"].get<double>(), s["plane_ms"].get<double>(),
                s["cluster_ms"].get<double>(), s["s1_cpu_ms"].get<double>(),
                s["s2_cpu_ms"].get<double>(), s["s1s2_cpu_ms"].get<double>(),
                s["per_hypothesis_ms"].get<double>(), allocs.c_str(), s["segments"].get<int>(),
                s["hypotheses"].get<int>(), pr.c_str());
  }
  std::printf(
      "pcl/organized: S1 %.1fx, S1+S2 %.1fx  (stage columns: the segmenter's wall time; "
      "the rest thread CPU time; medians, ms)\n",
      j["ratio_s1"].get<double>(), j["ratio_s1s2"].get<double>());
  std::printf(
      "memory floor (one pass reading the cloud): %.3f ms; organized S1+S2 = %.1fx the "
      "floor\n",
      j["floor_read_ms"].get<double>(), j["organized_over_floor"].get<double>());
}

// S3 with IK: the robot at the origin in front of the bed of the bench's scene, arms in their safe
// pose; theta' = the first n of sim::BedGraspHypotheses (boxes of 3-8 cm anywhere on the bed),
// nothing failed yet. SelectGrasp runs `repeat` times per n after one untimed run; medians of
// thread CPU time.
class S3Bench {
 public:
  S3Bench(const BenchOptions& o, int max_hypotheses)
      : simulation_(Spec(o)),
        robot_(simulation_),
        reachability_(robot_.robot(), robot::SweepGraspParams{}, robot::BasePlacementParams{}),
        hypotheses_(sim::BedGraspHypotheses(simulation_.spec().params.bed, max_hypotheses)) {}

  json Run(int n, int repeat) const {
    const std::span<const FilteredHypothesis> theta(hypotheses_.data(),
                                                    static_cast<std::size_t>(n));
    GraspSelection sel = SelectGrasp(theta, {}, reachability_, SelectionParams{});
    std::vector<double> ms;
    for (int r = 0; r < repeat; ++r) {
      const double t0 = ThreadCpuMs();
      sel = SelectGrasp(theta, {}, reachability_, SelectionParams{});
      ms.push_back(ThreadCpuMs() - t0);
    }
    int here = 0, reloc = 0;
    for (const Candidate& c : sel.candidates) {
      here += c.reach.reachable;
      reloc += c.reach.needs_relocation;
    }
    return {{"hypotheses", n},   {"s3_cpu_ms", Median(ms)}, {"per_hypothesis_ms", Median(ms) / n},
            {"reachable", here}, {"relocation", reloc},     {"unreachable", n - here - reloc},
            {"samples", repeat}};
  }

 private:
  static sim::WorldSpec Spec(const BenchOptions& o) {
    sim::WorldSpec spec = sim::BuildScenarioWorld(BenchScenario(o, o.stones));
    sim::AddRobot(&spec);
    return spec;
  }
  sim::Simulation simulation_;
  sim::SimRobot robot_;
  robot::KinematicsReachability reachability_;
  std::vector<FilteredHypothesis> hypotheses_;
};

constexpr int kS3Hypotheses = 50;

void PrintS3(const json& j) {
  std::printf(
      "S3 with IK, %3d hypotheses: %8.3f ms  (%.3f ms per hypothesis; reachable %d, after "
      "a base move %d, unreachable %d; median thread CPU)\n",
      j["hypotheses"].get<int>(), j["s3_cpu_ms"].get<double>(),
      j["per_hypothesis_ms"].get<double>(), j["reachable"].get<int>(), j["relocation"].get<int>(),
      j["unreachable"].get<int>());
}

// Cost per frame against resolution (S_M noise, `stones` stones) and against the number of stones
// (S_M at 320x240), both backends; PNG plots and the numbers.
json ScaleStudy(const BenchOptions& o, const Config& config) {
  json j;
  const int sizes[][2] = {{160, 120}, {214, 160}, {320, 240}, {480, 360}, {640, 480}};
  viz::PlotSeries res_pcl{"PCL", viz::kRed, {}, {}}, res_org{"ORGANIZED", viz::kBlue, {}, {}};
  json res = json::array();
  for (const auto& s : sizes) {
    sim::CameraModelParams model = sim::CameraPreset("S_M");
    model.width = s[0];
    model.height = s[1];
    const auto frames = RenderFrames(o, model, o.stones);
    const json r = BenchCamera("S_M", frames, config, o.repeat);
    const double mpix = s[0] * s[1] / 1e6;
    res_pcl.x.push_back(mpix);
    res_pcl.y.push_back(r["pcl"]["s1s2_cpu_ms"].get<double>());
    res_org.x.push_back(mpix);
    res_org.y.push_back(r["organized"]["s1s2_cpu_ms"].get<double>());
    res.push_back(r);
    if (!o.json) PrintCamera(r);
  }
  j["resolution"] = res;
  viz::PlotSeries st_pcl{"PCL", viz::kRed, {}, {}}, st_org{"ORGANIZED", viz::kBlue, {}, {}};
  json st = json::array();
  for (const int n : {1, 2, 5, 10, 20, 30, 40, 50}) {
    const auto frames = RenderFrames(o, sim::CameraPreset("S_M"), n);
    json r = BenchCamera("S_M", frames, config, o.repeat);
    r["stones"] = n;
    st_pcl.x.push_back(n);
    st_pcl.y.push_back(r["pcl"]["s1s2_cpu_ms"].get<double>());
    st_org.x.push_back(n);
    st_org.y.push_back(r["organized"]["s1s2_cpu_ms"].get<double>());
    st.push_back(r);
    if (!o.json) {
      std::printf("\n%d stones:", n);
      PrintCamera(r);
    }
  }
  j["stones"] = st;
  const int counts[] = {1, 2, 5, 10, 20, 50, 100, 200};
  const S3Bench s3(o, counts[std::size(counts) - 1]);
  viz::PlotSeries s3_series{"S3 WITH IK", viz::kBlue, {}, {}};
  json s3j = json::array();
  if (!o.json) std::printf("\n");
  for (const int n : counts) {
    const json r = s3.Run(n, std::max(o.repeat, 5));
    s3_series.x.push_back(n);
    s3_series.y.push_back(r["s3_cpu_ms"].get<double>());
    s3j.push_back(r);
    if (!o.json) PrintS3(r);
  }
  j["s3"] = s3j;
  fs::create_directories(o.scale_dir);
  viz::PlotParams p;
  p.log_y = true;
  p.y_label = "CPU MS PER FRAME - LOG SCALE";
  p.title =
      "S1/S2 COST PER FRAME VS RESOLUTION - " + std::to_string(o.stones) + " STONES - S-M NOISE";
  p.x_label = "MEGAPIXELS";
  WritePngRgb(fs::path(o.scale_dir) / "scale_resolution.png",
              viz::RenderLinePlot({res_pcl, res_org}, p));
  p.title = "S1/S2 COST PER FRAME VS NUMBER OF STONES - S-M 320X240";
  p.x_label = "STONES";
  WritePngRgb(fs::path(o.scale_dir) / "scale_stones.png", viz::RenderLinePlot({st_pcl, st_org}, p));
  p.log_y = false;
  p.y_label = "CPU MS PER SELECTION";
  p.title = "S3 COST VS NUMBER OF HYPOTHESES - IK FOR EVERY HYPOTHESIS";
  p.x_label = "HYPOTHESES";
  WritePngRgb(fs::path(o.scale_dir) / "scale_s3.png", viz::RenderLinePlot({s3_series}, p));
  return j;
}

int RunBench(const BenchOptions& o) {
  const Config config =
      o.config.empty() ? Config{} : ReadConfiguration([&] { return LoadConfig(o.config); });
  config.segmentation.Validate();
  config.grasp.Validate();
  if (o.frames < 1 || o.repeat < 1) throw ConfigError("--frames and --repeat must be >= 1");
  for (const std::string& b : o.backends) {
    if (b != "organized" && b != "organized-split" && b != "organized-nosplit" && b != "pcl" &&
        b != "lccp")
      throw ConfigError("--backend: unknown backend '" + b + "'");
  }
  if (!o.backends.empty() && o.data.empty()) throw ConfigError("--backend needs --data");
  for (const std::string& d : o.data) {  // before the simulated frames take their time
    if (!fs::is_directory(d)) throw IoError(d + ": not a folder (--data)");
  }
  if (o.inputs.empty()) {  // --scenario and --stones are the command line's: checked first
    try {
      BenchScenario(o, o.stones).Validate();
    } catch (const sim::ScenarioError& e) {
      throw ConfigError(e.what());
    }
  }
  if (!o.scale_dir.empty()) CheckOutputDir("--scale-study", o.scale_dir);
  json report;
  report["command"] = "bench";
  json cameras = json::array();
  if (!o.inputs.empty()) {
    std::vector<BenchFrame> frames;
    for (const std::string& in : o.inputs) {
      BenchFrame f;
      f.cloud_C = ReadInput([&] { return ReadPointCloud(in); });
      if (!f.cloud_C.organized())
        throw std::invalid_argument(in + ": bench needs organized clouds");
      frames.push_back(std::move(f));
    }
    cameras.push_back(BenchCamera("files", frames, config, o.repeat));
  } else if (o.scale_dir.empty()) {
    std::vector<std::string> names;
    if (o.camera == "all") {
      names = sim::CameraPresetNames();
    } else {
      names = {o.camera};
    }
    for (const std::string& name : names) {
      const auto frames = RenderFrames(o, sim::CameraPreset(name), o.stones);
      cameras.push_back(BenchCamera(name, frames, config, o.repeat));
    }
  }
  for (const json& c : cameras) {
    if (!o.json) PrintCamera(c);
  }
  report["cameras"] = cameras;
  if (o.inputs.empty() && o.scale_dir.empty()) {
    report["s3"] = S3Bench(o, kS3Hypotheses).Run(kS3Hypotheses, std::max(o.repeat, 5));
    if (!o.json) {
      std::printf("\n");
      PrintS3(report["s3"]);
    }
  }
  if (!o.data.empty()) {
    report["real"] = BenchRealFrames(o, config);
    if (!o.json) PrintRealFrames(report["real"]);
  }
  if (!o.scale_dir.empty()) report["scale_study"] = ScaleStudy(o, config);
  report["peak_rss_mb"] = PeakRssMb();
  report["allocation_counting"] = testing::AllocationCountingAvailable();
  if (!testing::AllocationCountingAvailable()) {
    std::fprintf(stderr, "pushgrasp bench: allocation counting unavailable under sanitizers\n");
  }
  if (o.json) {
    std::cout << report.dump() << "\n";
  } else {
    std::printf("\npeak RSS of this process (sim, renderer and PCL included): %.1f MB\n",
                report["peak_rss_mb"].get<double>());
    if (!o.scale_dir.empty())
      std::printf("wrote %s/scale_{resolution,stones,s3}.png\n", o.scale_dir.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "S1 + S2 of the pcl and organized backends on the same frames in one process: per-stage\n"
      "medians, per-hypothesis time, the pcl/organized ratio, quality against ground truth\n"
      "(object precision/recall at IoU >= 0.5), allocations per frame and peak RSS; S3 with IK\n"
      "for 50 hypotheses on the bed in front of the simulated robot.\n"
      "Frames: simulated (a scatter scene of --stones stones) or organized PCD/PLY files.\n"
      "--data DIR adds real frames (every organized .pcd/.ply under DIR, e.g. data/real/pcl or\n"
      "the mOSD folder): each backend on each frame, the first call of a fresh segmenter and\n"
      "the steady median, with the median and the worst frame per backend (\"real\" in --json).");
  cmd->add_option("INPUT", opt->inputs, "organized PCD/PLY frames instead of simulated ones");
  cmd->add_option("--data", opt->data,
                  "folder of real frames (organized .pcd/.ply, searched recursively), may be given "
                  "several times; runs beside the simulated frames");
  cmd->add_option("--backend", opt->backends,
                  "with --data: backends to run, may be given several times (default all: "
                  "organized, organized-split, organized-nosplit, lccp, pcl)")
      ->check(CLI::IsMember({"organized", "organized-split", "organized-nosplit", "pcl", "lccp"}));
  cmd->add_option("--camera", opt->camera, "A, S_H, S_M, S_L or all")
      ->check(CLI::IsMember({"A", "S_H", "S_M", "S_L", "all"}));
  cmd->add_option("--frames", opt->frames, "frames per camera (noise realisations), default 10");
  cmd->add_option("--repeat", opt->repeat, "organized runs per frame (pcl: 1), default 5");
  cmd->add_option("--stones", opt->stones, "stones in the scene, default 10");
  cmd->add_option("--scenario", opt->scenario, "scenario preset or file, default scatter");
  cmd->add_option("--config", opt->config, "YAML config (defaults: the paper's parameters)");
  cmd->add_option(
      "--scale-study", opt->scale_dir,
      "also run the scale study (resolution, number of stones, S3 against the number of "
      "hypotheses) and write PNG plots "
      "into this folder");
  cmd->add_flag("--crop", opt->crop,
                "crop simulated frames to the default workspace region first (as the pipeline)");
  cmd->add_flag("--json", opt->json, "print the report as one JSON object on stdout");
  cmd->callback([opt] { RunCommand("bench", [&] { return RunBench(*opt); }); });
}

}  // namespace pushgrasp::apps
