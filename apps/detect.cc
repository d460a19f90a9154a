// pushgrasp detect: S1 + S2 (and the temporal filter over several frames) on real or simulated
// depth data, with a JSON report and pictures.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/config.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "pushgrasp/io/text_file.h"
#include "pushgrasp/reference/pcl_segmenter.h"
#include "pushgrasp/viz/overview.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct DetectOptions {
  std::vector<std::string> inputs;
  std::string intrinsics;
  std::string config;
  std::string backend = "organized";
  std::string out;
  std::string plane;
  bool json = false;
};

// One input frame as a cloud in the camera frame, with the camera it came from.
struct Frame {
  PointCloud cloud_C;
  std::optional<CameraIntrinsics> intrinsics;
  std::optional<Eigen::Isometry3d> X_WC;
  std::string source;
};

bool HasExtension(const fs::path& p, std::initializer_list<const char*> exts) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* x : exts) {
    if (e == x) return true;
  }
  return false;
}

Frame LoadFrame(const fs::path& input, const std::string& intrinsics_path) {
  Frame f;
  fs::path depth_path = input;
  fs::path camera_path = intrinsics_path;
  if (fs::is_directory(input)) {  // a `sim render` folder
    depth_path = input / "depth.png";
    if (camera_path.empty()) camera_path = input / "intrinsics.yaml";
  }
  f.source = depth_path.string();
  if (!fs::exists(depth_path)) throw IoError(depth_path.string() + ": no such file");
  const bool cloud = HasExtension(depth_path, {".pcd", ".ply"});
  if (!cloud && !HasExtension(depth_path, {".png", ".tif", ".tiff"})) {
    throw IoError(depth_path.string() + ": unknown input type (expected .pcd, .png, .tif, .tiff)");
  }
  if (!cloud && camera_path.empty()) {  // RunDetect checks this first
    throw IoError(depth_path.string() + ": a depth image needs a camera file");
  }
  std::optional<CameraInfo> camera;
  if (!camera_path.empty()) camera = ReadCameraInfo(camera_path);
  if (camera) f.X_WC = camera->X_WC;
  if (cloud) {
    f.cloud_C = ReadPointCloud(depth_path);
    if (camera && camera->intrinsics.width > 0) {
      const CameraIntrinsics& k = camera->intrinsics;
      if (f.cloud_C.organized() && (k.width != f.cloud_C.width || k.height != f.cloud_C.height)) {
        throw IoError(camera_path.string() + ": intrinsics for " + std::to_string(k.width) + "x" +
                      std::to_string(k.height) + " images, but " + depth_path.string() + " is " +
                      std::to_string(f.cloud_C.width) + "x" + std::to_string(f.cloud_C.height));
      }
      f.intrinsics = k;
    }
    if (!f.intrinsics) f.intrinsics = FitIntrinsics(f.cloud_C);
    return f;
  }
  const DepthImage depth = ReadDepthImage(depth_path, camera->depth_scale);
  CameraIntrinsics k = camera->intrinsics;
  if (k.width == 0 && k.height == 0) {  // grabber XML: the size comes from the image
    k.width = depth.width;
    k.height = depth.height;
  }
  DepthToCloud(depth, k, &f.cloud_C);
  f.intrinsics = k;
  return f;
}

std::optional<Plane> ParsePlane(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::istringstream in(text);
  double v[4];
  char sep;
  for (int i = 0; i < 4; ++i) {
    if (!(in >> v[i]) || (i < 3 && !(in >> sep && sep == ','))) {
      throw ConfigError("--plane: expected 'nx,ny,nz,d', got " + QuoteForMessage(text));
    }
  }
  const Eigen::Vector3d n(v[0], v[1], v[2]);
  if (!(n.norm() > 1e-9) || !std::isfinite(v[3])) {
    throw ConfigError("--plane: the normal must be non-zero and finite");
  }
  Plane p;
  p.normal = (n / n.norm()).cast<float>();
  p.d = static_cast<float>(v[3] / n.norm());
  return p;
}

json Vec(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

json Report(const Frame& frame, std::string_view backend, const SegmentationResult& seg,
            const GraspResult& grasps, const std::vector<FilteredHypothesis>& filtered,
            int num_frames, double filter_ms) {
  // Output frame F: the world when the camera pose is known, the camera otherwise.
  const Eigen::Isometry3f X_FC =
      frame.X_WC ? frame.X_WC->cast<float>() : Eigen::Isometry3f::Identity();
  json j;
  j["source"] = frame.source;
  j["frame"] = frame.X_WC ? "world" : "camera";
  j["backend"] = backend;
  j["status"] = ToString(seg.status);
  j["width"] = frame.cloud_C.width;
  j["height"] = frame.cloud_C.height;
  j["num_valid_points"] = seg.num_valid_points;
  j["num_outliers"] = seg.num_outliers;
  j["num_ground_points"] = seg.num_ground_points;
  const Plane plane_F = TransformPlane(X_FC, seg.plane_C);
  j["plane"] = {{"normal", Vec(plane_F.normal)}, {"d", plane_F.d}, {"given", seg.plane_given}};
  json segments = json::array();
  for (std::size_t i = 0; i < seg.segments.size(); ++i) {
    const Segment& s = seg.segments[i];
    const SegmentBox& b = grasps.boxes[i];
    segments.push_back({{"id", s.id},
                        {"num_points", s.num_points()},
                        {"centroid", Vec(X_FC * s.centroid_C)},
                        {"max_height", s.max_height_m},
                        {"box",
                         {{"center", Vec(X_FC * (seg.X_CP * b.trimmed.center_P()))},
                          {"size", Vec(b.trimmed.size())},
                          {"yaw", b.trimmed.footprint.yaw}}},
                        {"verdict", ToString(b.verdict)}});
  }
  j["segments"] = segments;
  auto hypothesis = [&](const GraspHypothesis& g) {
    const Eigen::Isometry3f X_FG = X_FC * g.X_FG;
    const Eigen::Quaternionf q(X_FG.linear());
    return json{{"segment", g.segment_id},
                {"position", Vec(X_FG.translation())},
                {"quaternion", {q.w(), q.x(), q.y(), q.z()}},
                {"opening", g.opening_m}};
  };
  json hyps = json::array();
  for (const GraspHypothesis& g : grasps.hypotheses) hyps.push_back(hypothesis(g));
  j["hypotheses"] = hyps;
  if (num_frames > 1) {
    json f = json::array();
    for (const FilteredHypothesis& h : filtered) {
      json e = hypothesis(h.hypothesis);
      e["support"] = h.support;
      e["frame_age"] = h.frame_age;
      f.push_back(e);
    }
    j["filtered_hypotheses"] = f;
    j["num_frames"] = num_frames;
  }
  j["timing_ms"] = {{"outlier_removal", seg.timing.outlier_ms},
                    {"plane", seg.timing.plane_ms},
                    {"clustering", seg.timing.cluster_ms},
                    {"segmentation", seg.timing.total_ms},
                    {"hypotheses", grasps.timing.total_ms},
                    {"filter", filter_ms},
                    {"total", seg.timing.total_ms + grasps.timing.total_ms + filter_ms}};
  return j;
}

void PrintSummary(const json& j) {
  std::printf("%s: %s backend, %dx%d, %d valid points, status %s\n",
              j["source"].get<std::string>().c_str(), j["backend"].get<std::string>().c_str(),
              j["width"].get<int>(), j["height"].get<int>(), j["num_valid_points"].get<int>(),
              j["status"].get<std::string>().c_str());
  std::printf("%4s %8s  %-26s %-22s %s\n", "seg", "points", "centroid [m]", "box l x w x h [mm]",
              "verdict");
  for (const json& s : j["segments"]) {
    const auto c = s["centroid"].get<std::vector<double>>();
    const auto z = s["box"]["size"].get<std::vector<double>>();
    std::printf("%4d %8d  %7.3f %7.3f %7.3f    %5.0f x %4.0f x %4.0f    %s\n", s["id"].get<int>(),
                s["num_points"].get<int>(), c[0], c[1], c[2], z[0] * 1e3, z[1] * 1e3, z[2] * 1e3,
                s["verdict"].get<std::string>().c_str());
  }
  std::printf("%zu grasp hypotheses", j["hypotheses"].size());
  if (j.contains("filtered_hypotheses")) {
    std::printf(", %zu after the temporal filter over %d frames", j["filtered_hypotheses"].size(),
                j["num_frames"].get<int>());
  }
  const json& t = j["timing_ms"];
  std::printf(
      "\ntiming [ms]: outliers %.2f, plane %.2f, clustering %.2f, hypotheses %.2f, total %.2f\n",
      t["outlier_removal"].get<double>(), t["plane"].get<double>(), t["clustering"].get<double>(),
      t["hypotheses"].get<double>(), t["total"].get<double>());
}

int RunDetect(const DetectOptions& opt) {
  const Config config =
      opt.config.empty() ? Config{} : ReadConfiguration([&] { return LoadConfig(opt.config); });
  config.segmentation.Validate();
  config.grasp.Validate();
  config.filter.Validate();
  const std::optional<Plane> plane_arg = ParsePlane(opt.plane);
  if (opt.backend != "organized" && opt.backend != "organized-split" &&
      opt.backend != "organized-nosplit" && opt.backend != "pcl" && opt.backend != "lccp") {
    throw ConfigError(
        "--backend must be 'organized', 'organized-split', 'organized-nosplit', 'pcl' or 'lccp', "
        "got " +
        QuoteForMessage(opt.backend));
  }
  for (const std::string& input : opt.inputs) {
    std::error_code ec;
    if (opt.intrinsics.empty() && !fs::is_directory(input, ec) &&
        HasExtension(input, {".png", ".tif", ".tiff"})) {
      throw ConfigError(input + ": a depth image needs --intrinsics FILE (YAML or grabber XML)");
    }
  }
  if (!opt.out.empty()) CheckOutputDir("--out", opt.out);

  std::unique_ptr<Segmenter> segmenter;
  std::string active_backend;
  SegmentationResult seg;
  GraspWorkspace ws;
  GraspResult grasps;
  TemporalFilterState filter_state;
  std::vector<FilteredHypothesis> filtered;
  double filter_ms = 0.0;
  Frame frame;
  for (const std::string& input : opt.inputs) {
    frame = ReadInput([&] { return LoadFrame(input, opt.intrinsics); });
    const std::string backend(ChooseBackend(opt.backend, frame.cloud_C));
    if (backend != active_backend) {
      segmenter = MakeSegmenter(backend, config.segmentation);
      active_backend = backend;
    }
    std::optional<Plane> plane_C;
    if (plane_arg) {
      plane_C =
          frame.X_WC ? TransformPlane(frame.X_WC->inverse().cast<float>(), *plane_arg) : *plane_arg;
    }
    segmenter->Segment(frame.cloud_C, plane_C, &seg);
    if (seg.status == SegmentationStatus::kNoValidPoints) {
      std::fprintf(stderr, "pushgrasp detect: %s holds no valid depth\n", frame.source.c_str());
      return kExitEmptyInput;
    }
    GenerateHypotheses(seg, config.grasp, &ws, &grasps);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<GraspHypothesis> in_frame_F;
    const Eigen::Isometry3f X_FC =
        frame.X_WC ? frame.X_WC->cast<float>() : Eigen::Isometry3f::Identity();
    for (const auto& g : grasps.hypotheses) in_frame_F.push_back(TransformHypothesis(X_FC, g));
    PushFrame(in_frame_F, config.filter, &filter_state);
    FilterHypotheses(config.filter, &filter_state, &filtered);
    for (auto& f : filtered) f.hypothesis = TransformHypothesis(X_FC.inverse(), f.hypothesis);
    filter_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  const json report = Report(frame, active_backend, seg, grasps, filtered,
                             static_cast<int>(opt.inputs.size()), filter_ms);

  if (!opt.out.empty()) {
    // Everything is made before the first file is written, so a failure leaves no partial set.
    const fs::path out = opt.out;
    viz::OverviewInput in;
    in.cloud_C = &frame.cloud_C;
    in.intrinsics = frame.intrinsics ? &*frame.intrinsics : nullptr;
    in.segmentation = &seg;
    in.grasps = &grasps;
    if (opt.inputs.size() > 1) in.filtered = filtered;
    std::optional<RgbImage> overview;
    if (frame.cloud_C.organized() && !in.intrinsics) {
      std::fprintf(stderr, "pushgrasp detect: no intrinsics for %s, overview.png not written\n",
                   frame.source.c_str());
    } else {
      overview = viz::RenderOverview(in);
    }
    fs::create_directories(out);
    if (frame.cloud_C.organized()) {
      WritePng16(out / "segments.png", frame.cloud_C.width, frame.cloud_C.height, seg.labels);
    }
    if (overview) WritePngRgb(out / "overview.png", *overview);
    WriteTextFile(out / "detection.json", report.dump(2) + "\n");
  }
  if (opt.json) {
    std::cout << report.dump() << "\n";
  } else {
    PrintSummary(report);
    if (!opt.out.empty()) std::printf("wrote %s\n", opt.out.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddDetectCommand(CLI::App& app) {
  auto opt = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detect",
      "Segment depth frames (S1) and generate grasp hypotheses (S2).\n"
      "INPUT is a PCD or PLY cloud, a 16-bit depth PNG/TIFF in millimetres (with --intrinsics), or "
      "a\n"
      "`pushgrasp sim render` folder. Several INPUTs form a stream: the temporal filter runs over\n"
      "them and the report adds `filtered_hypotheses`.\n"
      "Exit codes: 0 done (even if nothing was found), 1 unexpected failure, 2 bad command line\n"
      "or config (an unusable --out too), 3 unreadable or malformed input, 4 input without any\n"
      "valid depth.");
  cmd->add_option("INPUT", opt->inputs, "depth frame(s): .pcd, .ply, .png, .tif/.tiff or a folder")
      ->required();
  cmd->add_option("--intrinsics", opt->intrinsics,
                  "camera file: YAML (fx, fy, cx, cy, width, height, depth_scale, X_WC) or PCL "
                  "grabber XML; optional for organized PCD (intrinsics are then fitted)");
  cmd->add_option("--config", opt->config, "YAML config (defaults: the paper's parameters)");
  cmd->add_option("--backend", opt->backend,
                  "S1 backend: organized (default; the concave split as the config says, off by "
                  "default), organized-split / organized-nosplit (with / without it), pcl or "
                  "lccp; unorganized clouds use pcl unless lccp is asked for")
      ->check(CLI::IsMember({"organized", "organized-split", "organized-nosplit", "pcl", "lccp"}));
  cmd->add_option("--out", opt->out,
                  "write detection.json, segments.png (label image) and overview.png here");
  cmd->add_option("--plane", opt->plane,
                  "known support plane 'nx,ny,nz,d' (world frame if the camera file gives X_WC, "
                  "camera frame otherwise); skips the plane estimate");
  cmd->add_flag("--json", opt->json, "print the report as one JSON object on stdout");
  cmd->callback([opt] { RunCommand("detect", [&] { return RunDetect(*opt); }); });
}

}  // namespace pushgrasp::apps
