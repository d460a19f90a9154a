// pushgrasp score: S1 of every backend asked for on a folder of scenes with ground-truth object
// labels, scored object by object (recall, precision, merges, fragments; pushgrasp/eval), as a
// table on stdout and a CSV.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "pushgrasp/core/perception/workspace.h"
#include "pushgrasp/eval/segmentation_score.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/config.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "pushgrasp/reference/pcl_segmenter.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;

// The first stone label of `sim render`'s labels.png (pushgrasp/sim/simulation.h, kLabelStoneBase;
// not included: this command does not need the simulation).
constexpr int kSimFirstStoneLabel = 100;

struct ScoreOptions {
  std::string data;
  std::vector<std::string> backends;
  std::string config;
  std::string intrinsics;
  std::string out;
  double iou = 0.5;
  int min_object_pixels = -1;  // -1: the config's cluster.min_points
};

// Where one scene's files are.
struct SceneFiles {
  std::string name;
  fs::path depth;   // .pcd / .ply cloud, or 16-bit depth image
  fs::path camera;  // camera file; empty for a cloud without one
  fs::path truth;   // 16-bit ground-truth label image
  bool simulated = false;
};

struct Scene {
  std::string name;
  PointCloud cloud_C;
  std::vector<std::uint16_t> truth;
  bool simulated = false;
};

bool EndsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A `sim render` folder: depth.png, intrinsics.yaml, labels.png.
std::optional<SceneFiles> SimScene(const fs::path& dir) {
  if (!fs::exists(dir / "depth.png")) return std::nullopt;
  if (!fs::exists(dir / "labels.png")) {
    throw IoError((dir / "labels.png").string() + ": no such file (the ground truth of " +
                  dir.string() + ")");
  }
  return SceneFiles{dir.filename().string(), dir / "depth.png", dir / "intrinsics.yaml",
                    dir / "labels.png", true};
}

// The scenes of `data`, by name: `<scene>.gt.png` beside `<scene>.pcd|.ply|.png` (a depth image
// takes `<scene>.yaml` or --intrinsics), and `sim render` folders (data itself or its subfolders).
std::vector<SceneFiles> FindScenes(const fs::path& data, const std::string& intrinsics) {
  if (!fs::is_directory(data)) throw IoError(data.string() + ": not a folder");
  if (auto s = SimScene(data)) return {*s};
  std::vector<SceneFiles> scenes;
  std::vector<fs::path> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(data)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& p : entries) {
    const std::string file = p.filename().string();
    if (fs::is_directory(p)) {
      if (auto s = SimScene(p)) scenes.push_back(*s);
      continue;
    }
    const bool cloud = EndsWith(file, ".pcd") || EndsWith(file, ".ply");
    const bool depth = EndsWith(file, ".png") && !EndsWith(file, ".gt.png");
    if (EndsWith(file, ".gt.png")) {
      const std::string stem = file.substr(0, file.size() - 7);
      if (!fs::exists(data / (stem + ".pcd")) && !fs::exists(data / (stem + ".ply")) &&
          !fs::exists(data / (stem + ".png"))) {
        throw IoError(p.string() + ": no depth for it (" + stem + ".pcd, .ply or .png)");
      }
      continue;
    }
    if (!cloud && !depth) continue;
    const std::string stem = p.stem().string();
    SceneFiles s{stem, p, {}, data / (stem + ".gt.png"), false};
    if (!fs::exists(s.truth)) {
      throw IoError(s.truth.string() + ": no such file (the ground truth of " + p.string() + ")");
    }
    if (depth) {
      s.camera = !intrinsics.empty() ? fs::path(intrinsics) : data / (stem + ".yaml");
      if (!fs::exists(s.camera)) {
        throw IoError(p.string() + ": a depth image needs a camera file (" + s.camera.string() +
                      " or --intrinsics)");
      }
    } else if (!intrinsics.empty()) {
      s.camera = intrinsics;
    }
    scenes.push_back(s);
  }
  if (scenes.empty()) {
    throw IoError(data.string() +
                  ": no scenes (<scene>.gt.png beside <scene>.pcd, .ply or .png, or `sim render` "
                  "folders)");
  }
  return scenes;
}

Scene LoadScene(const SceneFiles& f) {
  Scene s;
  s.name = f.name;
  s.simulated = f.simulated;
  std::optional<CameraInfo> camera;
  if (!f.camera.empty()) camera = ReadCameraInfo(f.camera);
  if (EndsWith(f.depth.string(), ".png")) {
    const DepthImage depth = ReadDepthImage(f.depth, camera->depth_scale);
    CameraIntrinsics k = camera->intrinsics;
    if (k.width == 0 && k.height == 0) k.width = depth.width, k.height = depth.height;
    DepthToCloud(depth, k, &s.cloud_C);
  } else {
    s.cloud_C = ReadPointCloud(f.depth);
  }
  if (!s.cloud_C.organized()) {
    throw IoError(f.depth.string() + ": an unorganized cloud has no pixels to score");
  }
  // Simulated frames are cropped to the default workspace region, as the pipeline does: the walls
  // of the bed are not objects.
  if (f.simulated && camera && camera->X_WC) {
    CropToWorkspace(*camera->X_WC, WorkspaceRegion{}, &s.cloud_C);
  }
  int w = 0, h = 0;
  s.truth = ReadPng16(f.truth, &w, &h);
  if (w != s.cloud_C.width || h != s.cloud_C.height) {
    throw IoError(f.truth.string() + ": " + std::to_string(w) + "x" + std::to_string(h) +
                  " labels, but the depth is " + std::to_string(s.cloud_C.width) + "x" +
                  std::to_string(s.cloud_C.height));
  }
  return s;
}

struct Row {
  std::string scene;
  std::string backend;
  eval::SegmentationScore score;
  double s1_ms = 0.0;
};

std::string Csv(const std::vector<Row>& rows) {
  std::ostringstream o;
  o << "scene,backend,objects,segments,found,recall,precision,merges,fragmented,false_pieces,"
       "false_background,false_mixed,mean_iou,s1_ms\n";
  char buf[320];
  for (const Row& r : rows) {
    const eval::SegmentationScore& s = r.score;
    std::snprintf(buf, sizeof buf, "%s,%s,%d,%d,%d,%.4f,%.4f,%d,%d,%d,%d,%d,%.4f,%.3f\n",
                  r.scene.c_str(), r.backend.c_str(), s.num_objects(), s.num_segments(), s.found,
                  s.recall(), s.precision(), s.merges, s.fragmented, s.false_pieces,
                  s.false_background, s.false_mixed, s.mean_iou, r.s1_ms);
    o << buf;
  }
  return o.str();
}

std::string_view KindName(eval::FalseSegmentKind k) {
  switch (k) {
    case eval::FalseSegmentKind::kNone:
      return "finds";
    case eval::FalseSegmentKind::kObjectPiece:
      return "piece";
    case eval::FalseSegmentKind::kBackground:
      return "background";
    case eval::FalseSegmentKind::kMixed:
      return "mixed";
  }
  return "?";
}

// One row per segment: where it lies, for finding where the false segments come from.
std::string SegmentsCsv(const std::vector<Row>& rows) {
  std::ostringstream o;
  o << "scene,backend,segment,pixels,kind,best_object,best_iou,main_object,main_object_share,"
       "background_share,merge\n";
  char buf[320];
  for (const Row& r : rows) {
    for (const eval::SegmentScore& g : r.score.segments) {
      std::snprintf(buf, sizeof buf, "%s,%s,%d,%d,%s,%d,%.4f,%d,%.4f,%.4f,%d\n", r.scene.c_str(),
                    r.backend.c_str(), g.label, g.pixels,
                    std::string(KindName(eval::ClassifyFalseSegment(g))).c_str(), g.best_object,
                    g.best_iou, g.main_object, g.main_object_share, g.background_share,
                    g.merge ? 1 : 0);
      o << buf;
    }
  }
  return o.str();
}

int RunScore(const ScoreOptions& opt) {
  const Config config =
      opt.config.empty() ? Config{} : ReadConfiguration([&] { return LoadConfig(opt.config); });
  config.segmentation.Validate();
  std::vector<std::string> backends = opt.backends;
  if (backends.empty()) backends = {"organized"};
  if (!opt.out.empty()) CheckOutputDir("--out", opt.out);
  eval::SegmentationScoreParams params;
  params.iou_threshold = opt.iou;
  params.min_object_pixels =
      opt.min_object_pixels >= 0 ? opt.min_object_pixels : config.segmentation.cluster.min_points;
  try {
    params.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }

  const std::vector<SceneFiles> files =
      ReadInput([&] { return FindScenes(opt.data, opt.intrinsics); });
  std::vector<std::unique_ptr<Segmenter>> segmenters;
  for (const std::string& b : backends) segmenters.push_back(MakeSegmenter(b, config.segmentation));

  std::vector<Row> rows;
  std::map<std::string, eval::SegmentationTotals> totals;
  std::map<std::string, std::vector<double>> times;
  SegmentationResult seg;
  std::printf("%-24s %-17s %7s %8s %5s %6s %9s %6s %9s %6s %6s %6s %8s\n", "scene", "backend",
              "objects", "segments", "found", "recall", "precision", "merges", "fragments",
              "pieces", "bg", "mixed", "S1 [ms]");
  for (const SceneFiles& f : files) {
    const Scene scene = ReadInput([&] { return LoadScene(f); });
    eval::SegmentationScoreParams p = params;
    if (scene.simulated) p.first_object_label = kSimFirstStoneLabel;
    for (std::size_t b = 0; b < backends.size(); ++b) {
      segmenters[b]->Segment(scene.cloud_C, std::nullopt, &seg);
      Row r{scene.name, backends[b], eval::ScoreSegmentation(scene.truth, seg.labels, p),
            seg.timing.total_ms};
      totals[backends[b]].Add(r.score);
      times[backends[b]].push_back(r.s1_ms);
      const eval::SegmentationScore& s = r.score;
      std::printf("%-24s %-17s %7d %8d %5d %6.3f %9.3f %6d %9d %6d %6d %6d %8.2f\n",
                  r.scene.c_str(), r.backend.c_str(), s.num_objects(), s.num_segments(), s.found,
                  s.recall(), s.precision(), s.merges, s.fragmented, s.false_pieces,
                  s.false_background, s.false_mixed, r.s1_ms);
      rows.push_back(std::move(r));
    }
  }
  std::printf("\n%-17s %6s %7s %8s %6s %9s %6s %9s %6s %6s %6s %10s %14s\n", "backend", "scenes",
              "objects", "segments", "recall", "precision", "merges", "fragments", "pieces", "bg",
              "mixed", "min recall", "median S1 [ms]");
  for (const std::string& b : backends) {
    const eval::SegmentationTotals& t = totals[b];
    std::vector<double>& ms = times[b];
    std::sort(ms.begin(), ms.end());
    const double median = ms.empty() ? 0.0 : ms[ms.size() / 2];
    std::printf("%-17s %6d %7d %8d %6.3f %9.3f %6d %9d %6d %6d %6d %10.3f %14.2f\n", b.c_str(),
                t.scenes, t.objects, t.segments, t.recall(), t.precision(), t.merges, t.fragmented,
                t.false_pieces, t.false_background, t.false_mixed, t.min_recall, median);
  }
  if (!opt.out.empty()) {
    fs::create_directories(opt.out);
    WriteTextFile(fs::path(opt.out) / "segmentation.csv", Csv(rows));
    WriteTextFile(fs::path(opt.out) / "segments.csv", SegmentsCsv(rows));
    std::printf("wrote %s and segments.csv\n", (fs::path(opt.out) / "segmentation.csv").c_str());
  }
  return kExitOk;
}

}  // namespace

void AddScoreCommand(CLI::App& app) {
  auto opt = std::make_shared<ScoreOptions>();
  CLI::App* cmd = app.add_subcommand(
      "score",
      "Score S1 against ground-truth objects on a folder of scenes: per scene and overall object\n"
      "recall and precision (an object is found by a segment with pixel IoU >= --iou), merges\n"
      "(segments over half of two or more objects) and fragmented objects, per backend.\n"
      "DATA holds <scene>.gt.png (16-bit labels, 0 = no object) beside <scene>.pcd, .ply or a\n"
      "16-bit depth <scene>.png (camera file <scene>.yaml or --intrinsics), or `pushgrasp sim\n"
      "render` folders (labels.png: stones are objects; cropped to the default workspace).\n"
      "Exit codes: 0 done, 1 unexpected failure, 2 bad command line or config, 3 missing,\n"
      "unreadable or mismatched input (a scene without ground truth, labels of another size).");
  cmd->add_option("DATA", opt->data, "folder of scenes")->required();
  cmd->add_option(
         "--backend", opt->backends,
         "S1 backend, may be given several times: organized (default; the concave split as the\n"
         "config says, off by default), organized-split, organized-nosplit, pcl, lccp")
      ->check(CLI::IsMember({"organized", "organized-split", "organized-nosplit", "pcl", "lccp"}));
  cmd->add_option("--config", opt->config, "YAML config (defaults: the paper's parameters)");
  cmd->add_option("--intrinsics", opt->intrinsics, "camera file for every depth image");
  cmd->add_option("--iou", opt->iou, "IoU at which a segment finds an object, in [0.5, 1]");
  cmd->add_option("--min-object-pixels", opt->min_object_pixels,
                  "leave out objects with fewer visible pixels (default: cluster.min_points)");
  cmd->add_option("--out", opt->out,
                  "write segmentation.csv (one row per scene and backend) and segments.csv\n"
                  "(one row per segment: where it lies) here");
  cmd->callback([opt] { RunCommand("score", [&] { return RunScore(*opt); }); });
}

}  // namespace pushgrasp::apps
