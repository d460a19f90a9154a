// pushgrasp sim render: one frame of a simulated scenario, in the formats `detect` reads.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "pushgrasp/core/random.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "pushgrasp/sim/sim_camera.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string scenario = "pile";
  std::string camera = "S_M";
  std::optional<std::uint64_t> seed;  // unset: the scenario's
  std::string out;
  std::vector<double> eye;     // camera position in W; empty: the head camera
  std::vector<double> target;  // point the camera looks at; empty: the bed centre
  bool quiet = false;
};

// Near depth red, far blue (a short rainbow), invalid black.
RgbImage DepthPreview(const DepthImage& d) {
  RgbImage img{d.width, d.height, std::vector<std::uint8_t>(d.depth_m.size() * 3, 0)};
  std::vector<float> valid;
  for (float z : d.depth_m)
    if (IsValidDepth(z)) valid.push_back(z);
  if (valid.empty()) return img;
  std::sort(valid.begin(), valid.end());
  const float lo = valid[valid.size() / 100], hi = valid[valid.size() * 99 / 100];
  for (std::size_t i = 0; i < d.depth_m.size(); ++i) {
    if (!IsValidDepth(d.depth_m[i])) continue;
    const float t = std::clamp((d.depth_m[i] - lo) / std::max(hi - lo, 1e-6f), 0.0f, 1.0f);
    const float h = 4.0f * t;  // red → yellow → green → cyan → blue
    const float r = std::clamp(2.0f - h, 0.0f, 1.0f),
                g = std::clamp(h < 2 ? h : 4.0f - h, 0.0f, 1.0f),
                b = std::clamp(h - 2.0f, 0.0f, 1.0f);
    img.rgb[3 * i] = static_cast<std::uint8_t>(std::lround(255 * r));
    img.rgb[3 * i + 1] = static_cast<std::uint8_t>(std::lround(255 * g));
    img.rgb[3 * i + 2] = static_cast<std::uint8_t>(std::lround(255 * b));
  }
  return img;
}

std::string TruthYaml(const sim::ScenarioParams& p, const sim::GroundTruth& gt,
                      const std::vector<std::string>& dropped) {
  std::ostringstream y;
  y.precision(9);
  y << "# ground truth for scoring only\nscenario: " << p.name << "\ntype: " << ToString(p.type)
    << "\nseed: " << p.seed << "\ntime_s: " << gt.time_s << "\nstones:\n";
  for (const auto& s : gt.stones) {
    const Eigen::Quaterniond q(s.X_WS.linear());
    const Eigen::Vector3d& t = s.X_WS.translation();
    y << "  - {name: " << s.name << ", label: " << sim::kLabelStoneBase + s.index
      << ", size_m: " << s.size_m << ", translation: [" << t.x() << ", " << t.y() << ", " << t.z()
      << "], quaternion: [" << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z()
      << "], in_workspace: " << (s.in_workspace ? "true" : "false")
      << ", in_container: " << (s.in_container ? "true" : "false") << "}\n";
  }
  y << "touching:" << (gt.touching.empty() ? " []\n" : "\n");
  for (auto [i, j] : gt.touching) y << "  - [" << i << ", " << j << "]\n";
  y << "dropped:" << (dropped.empty() ? " []\n" : "\n");
  for (const auto& d : dropped) y << "  - \"" << d << "\"\n";
  return y.str();
}

int RunRender(const RenderOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  sim::ScenarioParams p;
  try {
    p = sim::ResolveScenario(o.scenario);
  } catch (const sim::ScenarioError& e) {
    throw ConfigError(e.what());
  }
  if (o.seed) p.seed = *o.seed;
  CheckOutputDir("--out", o.out);
  sim::CameraModelParams model;
  try {
    model = sim::CameraPreset(o.camera);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  sim::ScenarioReport report;
  sim::WorldSpec spec;
  try {
    spec = sim::BuildScenarioWorld(p, {}, &report);
  } catch (const sim::ScenarioError& e) {  // the scenario's VPG case or meshes
    throw ConfigError(e.what());
  }
  sim::Simulation simulation(spec);
  for (const auto& d : report.dropped) std::fprintf(stderr, "dropped VPG object: %s\n", d.c_str());
  const sim::SettleReport settle = simulation.Settle(p);
  Eigen::Isometry3d X_WC = sim::HeadCameraPose();
  if (!o.eye.empty() || !o.target.empty()) {
    const sim::BedParams& bed = simulation.spec().params.bed;
    const Eigen::Vector3d eye =
        o.eye.empty() ? X_WC.translation() : Eigen::Vector3d(o.eye[0], o.eye[1], o.eye[2]);
    const Eigen::Vector3d target =
        o.target.empty() ? Eigen::Vector3d(bed.center_x_m, bed.center_y_m, bed.surface_z_m)
                         : Eigen::Vector3d(o.target[0], o.target[1], o.target[2]);
    try {
      X_WC = sim::LookAt(eye, target);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--eye/--target: ") + e.what());
    }
  }
  sim::SimCamera camera(simulation, model, X_WC);
  const sim::SimFrame frame = camera.Capture(simulation, DeriveSeed(p.seed, 0xca3e7a));

  const fs::path out(o.out);
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path tmp =
      parent / ("." + out.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    WriteDepthPng(tmp / "depth.png", frame.depth);
    CameraInfo info;
    info.intrinsics = frame.intrinsics;
    info.depth_scale = 0.001;
    info.X_WC = frame.X_WC;
    WriteCameraInfoYaml(tmp / "intrinsics.yaml", info);
    WritePng16(tmp / "labels.png", frame.intrinsics.width, frame.intrinsics.height, frame.labels);
    PointCloud cloud;
    DepthToCloud(frame.depth, frame.intrinsics, &cloud);
    WritePcd(tmp / "cloud.pcd", cloud);
    WritePngRgb(tmp / "preview.png", DepthPreview(frame.depth));
    sim::ScenarioParams resolved = p;
    for (std::string* f : {&resolved.vpg.file, &resolved.vpg.mesh_dir})
      if (!f->empty()) *f = fs::absolute(*f).lexically_normal().string();
    WriteTextFile(tmp / "scenario.yaml", sim::ScenarioToYaml(resolved));
    WriteTextFile(tmp / "truth.yaml", TruthYaml(p, simulation.Truth(), report.dropped));
    if (fs::exists(out) && !fs::is_empty(out)) {
      for (const auto& e : fs::directory_iterator(tmp))
        fs::rename(e.path(), out / e.path().filename());
      fs::remove(tmp);
    } else {
      if (fs::exists(out)) fs::remove(out);
      fs::rename(tmp, out);
    }
  } catch (...) {
    fs::remove_all(tmp);
    throw;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet) {
    std::printf("sim render: %s (%s, seed %llu), %d stones, camera %s %dx%d -> %s\n",
                p.name.c_str(), ToString(p.type).c_str(), static_cast<unsigned long long>(p.seed),
                simulation.num_stones(), model.name.c_str(), model.width, model.height,
                out.string().c_str());
    std::printf(
        "  settled %.2f s simulated (%s, max speed %.4f m/s), render %.1f ms, noise %.1f ms, "
        "total %.2f s\n",
        settle.sim_time_s, settle.at_rest ? "at rest" : "NOT at rest", settle.max_speed_mps,
        frame.render_ms, frame.noise_ms, wall);
  }
  return kExitOk;
}

}  // namespace

void AddSimCommand(CLI::App& app) {
  CLI::App* sim =
      app.add_subcommand("sim", "Simulated world: render scenarios with the paper's cameras");
  sim->require_subcommand(1);
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* render = sim->add_subcommand(
      "render",
      "Build and settle a scenario, render one depth frame from the head camera, and write "
      "depth.png (16-bit mm, 0 = invalid), intrinsics.yaml (with X_WC), labels.png (16-bit: 0 "
      "none, "
      "1 bed, 2 boulder, 3 other, 100+i stone i), cloud.pcd (camera frame), preview.png, "
      "scenario.yaml (the resolved scenario) and truth.yaml (ground truth for scoring) into --out. "
      "`pushgrasp detect DIR` reads the result.");
  std::string presets;
  for (const auto& n : sim::ScenarioPresetNames()) presets += (presets.empty() ? "" : ", ") + n;
  render
      ->add_option("--scenario", opt->scenario,
                   "preset (" + presets + "), a scenario .yaml file, or vpg:FILE")
      ->capture_default_str();
  render->add_option("--camera", opt->camera, "camera model: A, S_H, S_M or S_L")
      ->capture_default_str();
  render->add_option("--seed", opt->seed, "seed, >= 0 (default: the scenario's)")
      ->check(kNonNegativeSeed);
  render->add_option("--out", opt->out, "output folder (written atomically)")->required();
  render
      ->add_option("--eye", opt->eye,
                   "camera position x,y,z in the world frame [m] (default 0.1,0,1.6)")
      ->expected(3)
      ->delimiter(',');
  render
      ->add_option("--target", opt->target,
                   "point the camera looks at, x,y,z [m] (default: bed centre)")
      ->expected(3)
      ->delimiter(',');
  render->add_flag("--quiet", opt->quiet, "no summary on stdout");
  render->callback([opt] { RunCommand("sim render", [&] { return RunRender(*opt); }); });
  AddSimSkillCommand(*sim);
  AddSimGraspSurveyCommand(*sim);
}

}  // namespace pushgrasp::apps
