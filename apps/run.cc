// pushgrasp run: one simulated stone-collection trial, closed loop (paper Fig. 2), with a run
// folder: config.yaml, log.jsonl (a trial line first, then perception, decision and outcome lines),
// steps/NNN.png with the frame each decision saw (NNN.depth.png, .camera.yaml, .labels.png),
// summary.json, and with --view replay.html (apps/view.cc).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "commands.h"
#include "pushgrasp/core/random.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/config.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/reference/pcl_segmenter.h"
#include "pushgrasp/robot/collection.h"
#include "pushgrasp/robot/teach_in.h"
#include "pushgrasp/sim/faults.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/robot_profile.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/sim_robot.h"
#include "pushgrasp/sim/stone_watch.h"
#include "pushgrasp/viz/draw.h"
#include "pushgrasp/viz/overview.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RunOptions {
  std::string scenario = "pile";
  std::optional<std::uint64_t> seed;  // unset: the scenario's
  std::string camera = "S_M";
  std::string config;
  std::string backend = "organized";
  bool no_push = false;
  bool no_sleep = false;           // resting stones keep simulating (sim::SleepParams off)
  std::optional<int> max_actions;  // unset: the config's pipeline.max_actions
  std::string out;
  bool quiet = false;
  bool view = false;     // write the replay page (replay.html) at the end
  std::string teach_in;  // empty: the compiled-in sweep
  std::string faults;    // empty: none; a preset name or a YAML file (sim/faults.h)
  std::string robot;     // empty: the built-in profile (sim/robot_profile.h)
};

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json VecF(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }
json Vec2(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
// Positions in the log are rounded to 0.1 mm: the replay reads them, and full doubles would make
// the decision lines several times longer for nothing.
double Round4(double x) { return std::round(x * 1e4) / 1e4; }
json Mm(const Eigen::Vector3d& v) { return {Round4(v.x()), Round4(v.y()), Round4(v.z())}; }
json Mm2(const Eigen::Vector2d& v) { return {Round4(v.x()), Round4(v.y())}; }
json Pose(const robot::Pose2d& p) {
  return {{"x_m", p.x_m}, {"y_m", p.y_m}, {"yaw_rad", p.yaw_rad}};
}
json Quaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.w(), q.x(), q.y(), q.z()};
}

// Adds the process CPU time of its scope to *sum (the profile in summary.json).
class CpuScope {
 public:
  explicit CpuScope(double* sum) : sum_(sum), t0_(sim::ProcessCpuSeconds()) {}
  ~CpuScope() { *sum_ += sim::ProcessCpuSeconds() - t0_; }
  CpuScope(const CpuScope&) = delete;
  CpuScope& operator=(const CpuScope&) = delete;

 private:
  double* sum_;
  double t0_;
};

// Writes the log and the pictures as the loop goes, and the progress line.
class RunRecorder final : public robot::CollectionObserver {
 public:
  RunRecorder(const fs::path& dir, sim::Simulation& sim, const sim::SimRobot& robot,
              int num_scan_views, bool quiet)
      : num_views_(num_scan_views),
        dir_(dir),
        sim_(sim),
        robot_(robot),
        quiet_(quiet),
        watch_(sim.spec().params.bed.surface_z_m),
        log_(dir / "log.jsonl"),
        t0_(std::chrono::steady_clock::now()) {
    if (!log_) throw IoError((dir / "log.jsonl").string() + ": cannot open for writing");
    fs::create_directories(dir / "steps");
  }

  void OnFrame(const robot::CameraFrame& frame, const PointCloud& cloud,
               const SegmentationResult& seg, const GraspResult& grasps) override {
    const CpuScope cpu(&cpu_s_);
    frame_ = &frame;
    cloud_ = &cloud;
    seg_ = &seg;
    grasps_ = &grasps;
    ++frames_;
    // Per segment: its box verdict, point count, and the trimmed box's size and centre in W.
    json boxes = json::array();
    const Eigen::Isometry3d X_WP = frame.X_WC * seg.X_CP.cast<double>();
    for (const Segment& s : seg.segments) {
      json b = {{"segment", s.id}, {"points", s.num_points()}, {"verdict", "too_few_points"}};
      for (const SegmentBox& box : grasps.boxes) {
        if (box.segment_id != s.id) continue;
        const Eigen::Vector3f size = box.trimmed.size();
        b["verdict"] = ToString(box.verdict);
        b["size_m"] = {size.x(), size.y(), size.z()};
        b["centre_W"] = Vec(X_WP * box.trimmed.center_P().cast<double>());
      }
      boxes.push_back(std::move(b));
    }
    Write({{"type", "perception"},
           {"frame", frames_},
           {"sim_time_s", sim_.time()},
           {"status", ToString(seg.status)},
           {"segments", seg.segments.size()},
           {"hypotheses", grasps.hypotheses.size()},
           {"boxes", std::move(boxes)},
           {"timing_ms",
            {{"outlier_removal", seg.timing.outlier_ms},
             {"plane", seg.timing.plane_ms},
             {"clustering", seg.timing.cluster_ms},
             {"hypotheses", grasps.timing.total_ms}}}});
  }

  // Scoring only: every kWatchSteps physics steps, the stones lost since the last look.
  void OnStep(const sim::Simulation& sim) {
    if (++steps_ % kWatchSteps) return;
    const CpuScope cpu(&cpu_s_);
    const sim::GroundTruth truth = sim.Truth(sim::Simulation::TruthDetail::kPlaces);
    for (const sim::StoneTruth& s : truth.stones) {  // how high each stone rose in this action
      const std::size_t i = static_cast<std::size_t>(s.index);
      if (i >= start_z_.size()) continue;
      max_rise_[i] = std::max(max_rise_[i], s.X_WS.translation().z() - start_z_[i]);
    }
    for (const sim::StoneLoss& l : watch_.Update(truth, robot_.StonesInContainer())) {
      json j = {{"stone", l.stone},   {"from", sim::ToString(l.from)}, {"action", action_},
                {"left_s", l.left_s}, {"sim_time_s", l.lost_s},        {"position_W", Vec(l.p_W)}};
      lost_.push_back(j);
      j["type"] = "stone_lost";
      Write(j);
    }
  }
  /// Writes one line of its own (the trial's header).
  void Line(const json& j) { Write(j); }
  /// The stones lost so far (ground truth), one object per stone.
  const json& Lost() const { return lost_; }

  // An injected fault (from the simulator, never seen by the pipeline).
  void OnFault(const sim::FaultEvent& f) {
    faults_[f.fault] = faults_.value(f.fault, 0) + 1;
    Write({{"type", "fault"},
           {"injected", true},
           {"fault", f.fault},
           {"detail", f.detail},
           {"action", action_},
           {"sim_time_s", f.sim_time_s}});
  }
  /// Injected faults by class, counts.
  const json& Faults() const { return faults_; }

  void OnDecision(int index, const Decision& d, const PipelineState& state,
                  double planning_ms) override {
    const CpuScope cpu(&cpu_s_);
    action_ = index;
    view_ = state.current_view;
    json j = {{"type", "decision"},
              {"action", index},
              {"view", view_},
              {"decision", ToString(d.type)},
              {"reason", d.reason},
              {"theta_prime", d.selection.candidates.size()},
              {"theta_exec", d.selection.num_executable},
              {"planning_ms", planning_ms},
              {"sim_time_s", sim_.time()}};
    json verdicts = json::object();  // the newest frame's segments by box verdict
    for (const BoxVerdict v : state.verdicts) {
      const std::string key(ToString(v));
      verdicts[key] = verdicts.value(key, 0) + 1;
    }
    j["segments"] = verdicts;
    // For the replay (`pushgrasp view`): the frame the decision saw (steps/NNN.*), the base pose,
    // the segments' boxes in W, theta' with each hypothesis's status, the failure memory and the
    // too-heavy marks, and (scoring only) where the stones truly were.
    j["frame"] = frames_;
    j["base"] = Pose(robot_.robot().base->Odometry());
    j["boxes_W"] = BoxesW();
    json candidates = json::array();
    for (const Candidate& c : d.selection.candidates) {
      const GraspHypothesis& g = c.hypothesis.hypothesis;
      const Eigen::Isometry3d X_WG = g.X_FG.cast<double>();
      candidates.push_back({{"position_W", Mm(X_WG.translation())},
                            {"closing_W", Vec(Eigen::Vector3d(X_WG.linear().col(0)))},
                            {"approach_W", Vec(Eigen::Vector3d(X_WG.linear().col(2)))},
                            {"opening_m", g.opening_m},
                            {"height_m", g.box.height},
                            {"segment", g.segment_id},
                            {"support", c.hypothesis.support},
                            {"status", ToString(c.status)},
                            {"needs_relocation", c.reach.needs_relocation},
                            {"flipped", c.flipped}});
    }
    j["candidates"] = std::move(candidates);
    j["chosen"] = d.selection.chosen;
    json failed = json::array(), heavy = json::array();
    for (const Eigen::Vector3d& p : state.failed_W) failed.push_back(Mm(p));
    for (const Eigen::Vector3d& p : state.too_heavy_W) heavy.push_back(Mm(p));
    j["failed_W"] = std::move(failed);
    j["too_heavy_W"] = std::move(heavy);
    json site = json::array();  // the memory of the site the decision was made with
    for (const SiteMark& m : state.site.marks) {
      json mark = {{"kind", ToString(m.kind)}, {"p_W", Mm(m.p_W)}, {"view", m.view}};
      if (m.footprint_W) {
        const FloorRect& f = *m.footprint_W;
        mark["footprint_W"] = {{"centre_W", Mm2(f.centre_W)},
                               {"yaw_rad", Round4(f.yaw_rad)},
                               {"half_extent_m", Mm2(f.half_extent_m)}};
      }
      site.push_back(std::move(mark));
    }
    j["site"] = std::move(site);
    json truth = json::array();
    const sim::GroundTruth now = sim_.Truth();
    start_z_.assign(now.stones.size(), 0.0);
    max_rise_.assign(now.stones.size(), 0.0);
    for (const sim::StoneTruth& s : now.stones) {
      start_z_[static_cast<std::size_t>(s.index)] = s.X_WS.translation().z();
      truth.push_back({{"stone", s.index},
                       {"position_W", Mm(s.X_WS.translation())},
                       {"quaternion_W", Quaternion(s.X_WS.linear())},
                       {"top_above_bed_m", Round4(s.top_above_bed_m)},
                       {"in_workspace", s.in_workspace},
                       {"in_container", s.in_container}});
    }
    j["truth_stones"] = std::move(truth);
    json touching = json::array();
    for (const auto& [a, b] : now.touching) touching.push_back({a, b});
    j["truth_touching"] = std::move(touching);
    j["timing_ms"] = {{"filter", d.timing.filter_ms},
                      {"action_selection", d.timing.action_selection_ms},
                      {"grasp_selection", d.timing.grasp_selection_ms},
                      {"push_generation", d.timing.push_generation_ms}};
    if (d.type == ActionType::kGrasp || d.type == ActionType::kPush) {
      action_selection_.Add(d.timing.filter_ms + d.timing.action_selection_ms);
    }
    if (d.type == ActionType::kGrasp) grasp_selection_.Add(d.timing.grasp_selection_ms);
    if (d.type == ActionType::kPush) push_generation_.Add(d.timing.push_generation_ms);
    if (d.type == ActionType::kGrasp) {
      j["grasp"] = {{"position", Vec(d.grasp.X_FG.translation().cast<double>())},
                    {"closing_W", VecF(d.grasp.X_FG.linear().col(0))},
                    {"opening_m", d.grasp.opening_m},
                    {"box_m", VecF(d.grasp.box.size())},
                    {"segment", d.grasp.segment_id}};
    } else if (d.type == ActionType::kPush) {
      j["push"] = {{"kind", ToString(d.push.kind)},
                   {"start", Vec(d.push.start_W)},
                   {"end", Vec(d.push.end_W)},
                   {"through", Vec(d.push.through_W)},
                   {"segment", d.push.segment_id}};
    } else if (d.type == ActionType::kStop) {
      j["stop"] = ToString(d.stop);
    }
    Write(j);
    if (cloud_ && frame_) {
      viz::OverviewInput in;
      in.cloud_C = cloud_;
      in.intrinsics = &frame_->intrinsics;
      in.segmentation = seg_;
      in.grasps = grasps_;
      in.decision = &d;
      in.X_WC = frame_->X_WC;
      char name[32];
      std::snprintf(name, sizeof name, "%03d", index);
      const fs::path stem = dir_ / "steps" / name;
      RgbImage overview = viz::RenderOverview(in);
      // Which view of the scan the frame is from, in the top left corner.
      const std::string label = ViewLabel("VIEW ", "BEHIND VIEW ");
      viz::DrawText(overview, 5, 5, label, viz::kBlack, 2);
      viz::DrawText(overview, 4, 4, label, viz::kWhite, 2);
      WritePngRgb(stem.string() + ".png", overview);
      // The frame the decision saw, for `pushgrasp detect NNN.depth.png --intrinsics
      // NNN.camera.yaml`.
      WriteDepthPng(stem.string() + ".depth.png", frame_->depth);
      CameraInfo info;
      info.intrinsics = frame_->intrinsics;
      info.X_WC = frame_->X_WC;
      WriteCameraInfoYaml(stem.string() + ".camera.yaml", info);
      // Which segment each pixel of that frame belongs to (0: none), for the replay's colours.
      std::vector<std::uint16_t> labels(static_cast<std::size_t>(cloud_->size()), 0);
      for (const Segment& s : seg_->segments) {
        for (const std::int32_t i : seg_->SegmentIndices(s)) {
          labels[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(std::min(s.id, 65535));
        }
      }
      if (cloud_->organized()) {
        WritePng16(stem.string() + ".labels.png", cloud_->width, cloud_->height, labels);
      }
    }
    collected_ = state.counts.samples;
    Progress(index);
  }

  void OnGrasp(int index, const robot::GraspSkillResult& g, const robot::TransportResult* t,
               GraspReport report) override {
    const CpuScope cpu(&cpu_s_);
    json line = {{"type", "outcome"},
                 {"action", index},
                 {"skill", "grasp"},
                 {"grasp", robot::ToString(g.outcome)},
                 {"transport", t ? std::string(robot::ToString(t->outcome)) : std::string("none")},
                 {"load_N", g.load_N},
                 {"finger_sum_rad", g.finger_angle_sum_rad},
                 {"empty_closed_sum_rad", robot_.robot().hand->EmptyClosedAngleSum()},
                 {"collected", report == GraspReport::kCollected},
                 {"sim_time_s", sim_.time()},
                 {"truth", Truth()}};
    if (t && t->outcome == robot::TransportOutcome::kDropped) {
      line["dropped_after_s"] = t->dropped_at_s;
    }
    Write(line);
    collected_ += report == GraspReport::kCollected;
    Progress(index + 1);
  }

  void OnPush(int index, const robot::PushResult& p, PushReport report) override {
    const CpuScope cpu(&cpu_s_);
    Write({{"type", "outcome"},
           {"action", index},
           {"skill", "push"},
           {"push", robot::ToString(p.outcome)},
           {"pushed_m", p.pushed_m},
           {"max_force_N", p.max_force_N},
           {"base", {{"x_m", p.base.x_m}, {"y_m", p.base.y_m}, {"yaw_rad", p.base.yaw_rad}}},
           {"too_heavy", report == PushReport::kTooHeavy},
           {"sim_time_s", sim_.time()},
           {"truth", Truth()}});
    Progress(index + 1);
  }

  void Finish() {
    if (!quiet_) std::fprintf(stderr, "\n");
  }
  /// Mean milliseconds per action of S3 (theta' and theta_exec), per grasp of S4's choice and
  /// per push of S5's planning.
  /// Process CPU seconds spent recording: the log, the pictures, the truth watch.
  double cpu_s() const { return cpu_s_; }
  json DecisionMs() const {
    return {{"action_selection", action_selection_.Value()},
            {"grasp_selection", grasp_selection_.Value()},
            {"push_generation", push_generation_.Value()}};
  }

 private:
  // The newest frame's segment boxes (the trimmed ones S2 judged) as their 8 corners in W:
  // corner k is (+-length/2, +-width/2 along the footprint's axes, 0 or height), bit 0 length,
  // bit 1 width, bit 2 height.
  json BoxesW() const {
    json out = json::array();
    if (!frame_ || !seg_ || !grasps_) return out;
    const Eigen::Isometry3d X_WP = frame_->X_WC * seg_->X_CP.cast<double>();
    for (const SegmentBox& b : grasps_->boxes) {
      if (b.verdict == BoxVerdict::kTooFewPoints) continue;
      const Rectangle2& r = b.trimmed.footprint;
      const Eigen::Vector2d c = r.center.cast<double>();
      const Eigen::Vector2d a(std::cos(r.yaw), std::sin(r.yaw)), w(-a.y(), a.x());
      json corners = json::array();
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector2d xy =
            c + ((k & 1) ? 0.5 : -0.5) * r.length * a + ((k & 2) ? 0.5 : -0.5) * r.width * w;
        corners.push_back(
            Mm(X_WP * Eigen::Vector3d(xy.x(), xy.y(), (k & 4) ? b.trimmed.height : 0.0)));
      }
      out.push_back({{"segment", b.segment_id},
                     {"verdict", ToString(b.verdict)},
                     {"size_m", VecF(b.trimmed.size())},
                     {"corners_W", std::move(corners)}});
    }
    return out;
  }
  // Scoring only, never seen by the pipeline: where the stones are after an action.
  json Truth() const {
    const sim::GroundTruth truth = sim_.Truth(sim::Simulation::TruthDetail::kPlaces);
    int on_bed = 0;
    for (const sim::StoneTruth& s : truth.stones) on_bed += s.in_workspace;
    const int in_container = static_cast<int>(robot_.StonesInContainer().size());
    const int total = static_cast<int>(sim_.spec().stones.size());
    // Per stone: where it is now and how high it rose above its place at the decision during the
    // action (sampled every kWatchSteps steps), for the failure analysis (eval/failures.h).
    json stones = json::array();
    for (const sim::StoneTruth& s : truth.stones) {
      const std::size_t i = static_cast<std::size_t>(s.index);
      stones.push_back({{"stone", s.index},
                        {"position_W", Mm(s.X_WS.translation())},
                        {"max_rise_m", i < max_rise_.size() ? Round4(max_rise_[i]) : 0.0},
                        {"in_workspace", s.in_workspace},
                        {"in_container", s.in_container}});
    }
    return {{"stones_on_bed", on_bed},
            {"stones_in_container", in_container},
            {"stones_elsewhere", total - on_bed - in_container},
            {"stones", std::move(stones)}};
  }
  void Write(const json& j) {
    log_ << j.dump() << "\n";
    log_.flush();
    if (!log_) throw IoError((dir_ / "log.jsonl").string() + ": write failed");
  }
  void Progress(int actions) {
    if (quiet_) return;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr,
                 "\r%s | action %d | collected %d | frames %d | sim %.1f s | wall %.1f s   ",
                 ViewLabel("view ", "behind view ").c_str(), actions, collected_, frames_,
                 sim_.time(), wall);
  }
  // "view 2/3" for a view of the scan; the views behind the bed (after the scan's num_views_,
  // on demand) are numbered as the views they look behind.
  std::string ViewLabel(const std::string& scan, const std::string& behind) const {
    const bool back = view_ >= num_views_;
    return (back ? behind : scan) + std::to_string((back ? view_ - num_views_ : view_) + 1) + "/" +
           std::to_string(num_views_);
  }

  static constexpr long kWatchSteps = 10;  // 20 ms at the 2 ms step

  int num_views_;
  int view_ = 0;  // the view of the newest decision
  fs::path dir_;
  sim::Simulation& sim_;
  const sim::SimRobot& robot_;
  bool quiet_;
  sim::StoneWatch watch_;
  long steps_ = 0;
  int action_ = -1;                         // the decision being carried out; -1 before the first
  std::vector<double> start_z_, max_rise_;  // per stone, since the last decision
  json lost_ = json::array();
  json faults_ = json::object();
  std::ofstream log_;
  std::chrono::steady_clock::time_point t0_;
  const robot::CameraFrame* frame_ = nullptr;
  const PointCloud* cloud_ = nullptr;
  const SegmentationResult* seg_ = nullptr;
  const GraspResult* grasps_ = nullptr;
  struct Average {
    double sum = 0.0;
    int n = 0;
    void Add(double v) { sum += v, ++n; }
    double Value() const { return n ? sum / n : 0.0; }
  };
  Average action_selection_, grasp_selection_, push_generation_;
  int frames_ = 0;
  int collected_ = 0;
  double cpu_s_ = 0.0;
};

// Where the trial's CPU time went (process CPU, all threads; seconds): the physics steps (with
// their counters), the depth renders, the recorder (log, pictures, truth watch), and the rest
// (the pipeline's perception and decisions, the skills' control loops, the scenario build).
json Profile(const sim::Simulation& simulation, const sim::SimRobot& robot,
             const RunRecorder& recorder, double cpu0) {
  const sim::StepStats& st = simulation.step_stats();
  const double steps = static_cast<double>(std::max(1L, st.steps));
  const double total = sim::ProcessCpuSeconds() - cpu0;
  const double render = robot.capture_stats().cpu_s;
  return {{"cpu_s", total},
          {"physics_cpu_s", st.cpu_s},
          {"render_cpu_s", render},
          {"record_cpu_s", recorder.cpu_s()},
          {"other_cpu_s", total - st.cpu_s - render - recorder.cpu_s()},
          {"frames_rendered", robot.capture_stats().frames},
          {"steps", st.steps},
          {"contacts_per_step", static_cast<double>(st.contacts) / steps},
          {"max_contacts", st.max_contacts},
          {"constraint_rows_per_step", static_cast<double>(st.constraint_rows) / steps},
          {"solver_iterations_per_step", static_cast<double>(st.solver_iterations) / steps},
          {"stones_asleep_per_step", static_cast<double>(st.sleeping_stone_steps) / steps},
          {"wakes", st.wakes}};
}

// Scoring only: the boulder's axis-aligned box in W (its vertices at its pose).
json BoulderJson(const sim::BodySpec& b) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : b.vertices) box.extend(b.X_WB * v);
  if (box.isEmpty()) box.extend(b.X_WB.translation());
  return {{"min_W", Mm(box.min())}, {"max_W", Mm(box.max())}};
}

std::string Indent(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) out += "  " + line + "\n";
  return out;
}

int RunTrial(const RunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = sim::ProcessCpuSeconds();
  sim::ScenarioParams scenario;
  try {
    scenario = sim::ResolveScenario(o.scenario);
  } catch (const sim::ScenarioError& e) {
    throw ConfigError(e.what());
  }
  if (o.seed) scenario.seed = *o.seed;
  Config config =
      o.config.empty() ? Config{} : ReadConfiguration([&] { return LoadConfig(o.config); });
  if (o.max_actions) {  // the CLI overrides the config
    if (*o.max_actions < 1) throw ConfigError("--max-actions must be >= 1");
    config.pipeline.max_actions = *o.max_actions;
  }
  if (o.no_push) config.pipeline.allow_push = false;
  const bool push = config.pipeline.allow_push;
  const robot::SweepTrajectory sweep = LoadTeachIn(o.teach_in);
  sim::RobotProfile profile;
  try {
    profile = sim::ResolveRobotProfile(o.robot);
    sim::RequireSimulatedHardware(profile);
  } catch (const sim::RobotProfileError& e) {
    throw ConfigError(std::string("--robot: ") + e.what());
  }
  sim::FaultParams faults;
  if (!o.faults.empty()) {
    try {
      faults = sim::ResolveFaults(o.faults);
    } catch (const sim::FaultsError& e) {
      throw ConfigError(std::string("--faults: ") + e.what());
    }
  }

  const fs::path dir =
      o.out.empty() ? fs::path("runs") / (scenario.name + "-seed" + std::to_string(scenario.seed))
                    : fs::path(o.out);
  CheckOutputDir("--out", dir);

  sim::ScenarioReport report;
  sim::WorldSpec spec;
  try {
    spec = sim::BuildScenarioWorld(scenario, {}, &report);
  } catch (const sim::ScenarioError& e) {  // the scenario's VPG case or meshes
    throw ConfigError(e.what());
  }
  spec.params.sleep.enabled = !o.no_sleep;
  fs::create_directories(dir);
  sim::AddRobot(&spec);
  sim::Simulation simulation(spec);
  sim::SimRobotParams robot_params;
  robot_params.camera = o.camera;
  robot_params.seed = DeriveSeed(scenario.seed, 0x40b07);
  robot_params.faults = faults;
  sim::SimRobot sim_robot(simulation, robot_params);
  simulation.Settle(scenario);
  int stones_total = 0;
  // Scoring only: the stones lying beside a boulder at the start (within kBesideBoulderM of its
  // footprint), which the field's target leaves out.
  constexpr double kBesideBoulderM = 0.03;
  std::vector<int> beside_boulder;
  for (const sim::StoneTruth& s : simulation.Truth().stones) {
    stones_total += s.in_workspace;
    if (!s.in_workspace) continue;
    for (const sim::BodySpec& b : spec.boulders) {
      const double gap =
          (s.X_WS.translation() - b.X_WB.translation()).head<2>().norm() -
          sim::HorizontalRadius(b.vertices, b.X_WB.linear()) -
          sim::HorizontalRadius(spec.stones[static_cast<std::size_t>(s.index)].vertices,
                                s.X_WS.linear());
      if (gap < kBesideBoulderM) {
        beside_boulder.push_back(s.index);
        break;
      }
    }
  }

  const sim::BedParams& bed = spec.params.bed;
  robot::CollectionParams p;
  p.pipeline = ToPipelineParams(config);
  p.pipeline.workspace_centre_W = {bed.center_x_m, bed.center_y_m, bed.surface_z_m};
  // The bed's inner floor plan less a margin along every wall.
  const auto bed_inside = [&](double margin_m) {
    const Eigen::Vector2d centre(bed.center_x_m, bed.center_y_m);
    const Eigen::Vector2d half(0.5 * bed.length_m - margin_m, 0.5 * bed.width_m - margin_m);
    return Eigen::AlignedBox2d(centre - half, centre + half);
  };
  constexpr double kWallMargin = 0.02;     // keeps the inner faces of the walls out of the region
  constexpr double kRodClearance = 0.015;  // the rod's radius (12 mm) and a little
  const Eigen::AlignedBox2d bed_W = bed_inside(0.0);
  const Eigen::AlignedBox2d crop = bed_inside(kWallMargin);
  WorkspaceRegion region;
  region.min_W = crop.min();
  region.max_W = crop.max();
  region.floor_z_W = bed.surface_z_m;
  // The robot's workspace: the part of the bed its hand reaches from the strip its base drives on
  // (a field bed deeper than that is only seen beyond it).
  region = sim::ReachableWorkspace(profile, bed_W, region);
  p.workspace = region;
  // Pushes go toward the workspace centre: the bed's, or the reachable band's when the bed is
  // deeper than the arm reaches.
  if (region.max_W.x() < crop.max().x()) {
    p.pipeline.workspace_centre_W.x() = 0.5 * (region.min_W.x() + region.max_W.x());
  }
  p.pipeline.push_area_W = bed_inside(kRodClearance);
  p.pipeline.seed = DeriveSeed(scenario.seed, 0x91be);
  p.grasp = config.grasp;
  p.sweep.sweep = sweep;
  const robot::Kinematics& kinematics = sim_robot.kinematics();
  try {
    p.safe_right = sim::SafeMotion(profile, robot::ArmSide::kRight, kinematics);
    p.safe_left = sim::SafeMotion(profile, robot::ArmSide::kLeft, kinematics);
  } catch (const sim::RobotProfileError& e) {
    throw ConfigError(std::string("--robot: ") + e.what());
  }
  p.placement = sim::BasePlacement(profile, bed_W);
  p.look.camera_B = profile.camera.pan_tilt_m;
  // The views: computed from the workspace, the camera and the arm's reach (core/scan).
  const robot::Pose2d start = sim_robot.robot().base->Odometry();
  const sim::CameraModelParams camera_model = sim::CameraPreset(o.camera);
  std::vector<PlannedView> planned =
      PlanScanViews(region, sim::ScanViews(profile, camera_model.Intrinsics(), bed_W, region,
                                           Eigen::Vector2d(start.x_m, start.y_m)));
  // A bed the arm reaches whole from its near side is seen from the far side too, on demand
  // (PipelineParams::other_side_view): what a boulder hides lies in front of it from there. The
  // base drives round the bed's outside to get there.
  const bool other_side = profile.base.drive_around && region.max_W.x() >= crop.max().x() - 1e-9;
  const std::size_t num_front = planned.size();
  if (other_side) {
    const std::vector<PlannedView> back = OtherSideViews(planned, region);
    planned.insert(planned.end(), back.begin(), back.end());
  }
  robot::SetScanViews(planned, &p);
  if (other_side) {
    p.pipeline.other_side_view.assign(planned.size(), -1);
    for (std::size_t v = 0; v < num_front; ++v) {
      p.pipeline.other_side_view[v] = static_cast<int>(num_front + v);
    }
    p.drive_around_W = bed_inside(-bed.wall_thickness_m);
    p.drive_clearance_m = profile.base.clearance_m;
  }
  p.walls = BedWalls{bed_W, bed.wall_thickness_m, bed.surface_z_m + bed.wall_height_m};
  // A view the robot already stands at (within the loop's driving tolerance) is where it stands,
  // and the carry path goes through the start pose as the odometry has it, as before profiles:
  // the physics is chaotic, and a base target or a carry waypoint 1e-11 m off changes the trial.
  for (robot::ScanView& v : p.views) {
    if (std::abs(v.base.x_m - start.x_m) < 1e-3 && std::abs(v.base.y_m - start.y_m) < 1e-3 &&
        std::abs(v.base.yaw_rad - start.yaw_rad) < 1e-3) {
      v.base = start;
    }
  }
  p.carry_path_B.clear();
  for (const Eigen::Isometry3d& X_BT : sim::CarryPath_B(profile)) {
    p.carry_path_B.push_back(start.ToIsometry().inverse() * (start.ToIsometry() * X_BT));
  }
  p.frame_period_s = 1.0 / camera_model.fps;

  WriteTextFile(dir / "config.yaml",
                "run:\n  scenario: " + scenario.name +
                    "\n  seed: " + std::to_string(scenario.seed) + "\n  camera: " + o.camera +
                    "\n  backend: " + o.backend + "\n  push: " + (push ? "true" : "false") +
                    "\n  max_actions: " + std::to_string(config.pipeline.max_actions) +
                    "\n  teach_in: " + (o.teach_in.empty() ? "default" : o.teach_in) +
                    "\n  faults: " + (o.faults.empty() ? "none" : o.faults) +
                    "\n  robot: " + (o.robot.empty() ? "built-in" : o.robot) + "\n" +
                    ConfigToYaml(config) + "scenario:\n" + Indent(sim::ScenarioToYaml(scenario)) +
                    "faults:\n" + Indent(sim::FaultsToYaml(faults)) + "robot:\n" +
                    Indent(sim::RobotProfileToYaml(profile)));

  std::unique_ptr<Segmenter> segmenter = MakeSegmenter(o.backend, config.segmentation);
  RunRecorder recorder(dir, simulation, sim_robot, static_cast<int>(num_front), o.quiet);
  {
    // The log's first line: what stays fixed over the trial, for the replay (`pushgrasp view`).
    json views = json::array();
    for (const robot::ScanView& v : p.views) {
      json view = {{"base", Pose(v.base)}, {"look_at_W", Vec(v.look_at_W)}};
      if (v.coverage_W) {
        view["coverage_W"] = {{"min_W", Vec2(v.coverage_W->min())},
                              {"max_W", Vec2(v.coverage_W->max())}};
      }
      views.push_back(std::move(view));
    }
    json stones = json::array();  // scoring only: each stone's extent in its body frame
    for (std::size_t i = 0; i < spec.stones.size(); ++i) {
      Eigen::AlignedBox3d box;
      for (const Eigen::Vector3d& v : spec.stones[i].vertices) box.extend(v);
      if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
      stones.push_back({{"stone", i}, {"min_S", Vec(box.min())}, {"max_S", Vec(box.max())}});
    }
    json boulders = json::array();
    for (const sim::BodySpec& b : spec.boulders) boulders.push_back(BoulderJson(b));
    const sim::RobotModelParams& model = robot_params.model;
    recorder.Line(
        {{"type", "trial"},
         {"log_version", 2},
         {"scenario", scenario.name},
         {"seed", scenario.seed},
         {"camera", o.camera},
         {"backend", o.backend},
         {"push", push},
         {"max_actions", config.pipeline.max_actions},
         {"stones_total", stones_total},
         {"bed",
          {{"centre_W", Vec(Eigen::Vector3d(bed.center_x_m, bed.center_y_m, bed.surface_z_m))},
           {"length_m", bed.length_m},
           {"width_m", bed.width_m},
           {"wall_height_m", bed.wall_height_m},
           {"wall_thickness_m", bed.wall_thickness_m}}},
         {"workspace",
          {{"min_W", Vec2(region.min_W)},
           {"max_W", Vec2(region.max_W)},
           {"floor_z_W", region.floor_z_W},
           {"max_height_m", region.max_height_m}}},
         {"push_area_W",
          {{"min_W", Vec2(p.pipeline.push_area_W->min())},
           {"max_W", Vec2(p.pipeline.push_area_W->max())}}},
         {"views", std::move(views)},
         {"container_B",
          {{"floor_centre_B", Vec(Eigen::Vector3d(model.container_x_m, model.container_y_m,
                                                  model.container_floor_z_m))},
           {"inner_m", model.container_inner_m},
           {"depth_m", model.container_depth_m}}},
         {"rod_radius_m", sim::kRodRadiusM},
         {"eps_discard_m", p.pipeline.selection.eps_discard_m},
         {"heavy_match_m", p.pipeline.heavy_match_m},
         {"boulders", std::move(boulders)},
         {"stones", std::move(stones)}});
  }
  sim_robot.set_step_callback([&recorder](sim::Simulation& s) { recorder.OnStep(s); });
  sim_robot.set_fault_callback([&recorder](const sim::FaultEvent& f) { recorder.OnFault(f); });
  const robot::CollectionResult r =
      robot::RunCollection(sim_robot.robot(), *segmenter, p, &recorder);
  recorder.Finish();
  sim_robot.robot().clock->Wait(0.5);  // let the last stone settle in the container
  sim_robot.set_step_callback({});
  sim_robot.set_fault_callback({});

  const std::vector<int> in_container = sim_robot.StonesInContainer();
  const int collected = static_cast<int>(in_container.size());
  int beside_collected = 0;
  for (const int i : beside_boulder)
    beside_collected +=
        std::find(in_container.begin(), in_container.end(), i) != in_container.end();
  json stones_left = json::array();  // scoring only: where the stones not collected ended up
  for (const sim::StoneTruth& s : simulation.Truth().stones) {
    if (std::find(in_container.begin(), in_container.end(), s.index) != in_container.end()) {
      continue;
    }
    const Eigen::Vector3d p_W = s.X_WS.translation();
    stones_left.push_back({{"index", s.index},
                           {"size_m", s.size_m},
                           {"top_above_bed_m", s.top_above_bed_m},
                           {"position_W", {p_W.x(), p_W.y(), p_W.z()}},
                           {"in_workspace", s.in_workspace}});
  }
  double planning = 0.0;
  for (double ms : r.planning_ms) planning += ms;
  json views_status = json::array();
  for (const ViewStatus v : r.view_status) views_status.push_back(ToString(v));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const json summary = {
      {"scenario", scenario.name},
      {"seed", scenario.seed},
      {"camera", o.camera},
      {"backend", o.backend},
      {"push", push},
      {"border_push", config.pipeline.border_push},
      {"failure_memory", config.pipeline.failure_memory},
      {"stones_total", stones_total},
      {"stones_collected", collected},
      {"stones_collected_sensed", r.counts.samples},
      {"stones_beside_boulder", beside_boulder.size()},
      {"beside_boulder_collected", beside_collected},
      {"grasps", r.counts.grasps},
      {"grasp_failures", r.counts.grasp_failures},
      {"pushes", r.counts.pushes},
      {"push_failures", r.counts.push_failures},
      {"border_pushes", r.counts.border_pushes},
      {"too_heavy", r.too_heavy},
      {"scans", r.scans},
      {"views", p.views.size()},
      {"views_status", views_status},
      {"relocations", r.relocations},
      {"looks", r.looks},
      {"metres_driven", r.driven_m},
      {"driving_s", r.driving_s},
      {"wall_fits", r.wall_fits},
      {"crop_offset_W", Mm2(r.crop_offset_W)},
      {"actions", r.counts.actions},
      {"frames", r.frames},
      {"stop_reason", ToString(r.stop)},
      {"stop_detail", r.stop_detail},
      {"sim_time_s", simulation.time()},
      {"wall_time_s", wall},
      {"planning_ms_per_action", r.planning_ms.empty() ? 0.0 : planning / r.planning_ms.size()},
      {"decision_ms", recorder.DecisionMs()},
      {"stones_left", stones_left},
      {"stones_lost", recorder.Lost()},
      {"faults", o.faults.empty() ? "none" : o.faults},
      {"faults_injected", recorder.Faults()},
      {"sleep", !o.no_sleep},
      {"cpu_profile", Profile(simulation, sim_robot, recorder, cpu0)}};
  WriteTextFile(dir / "summary.json", summary.dump(2) + "\n");

  std::printf(
      "%-26s %s\n", "scenario",
      (scenario.name + " (seed " + std::to_string(scenario.seed) + ", camera " + o.camera + ")")
          .c_str());
  std::printf("%-26s %d / %d\n", "stones collected", collected, stones_total);
  int lost_from_container = 0;
  for (const json& l : recorder.Lost()) lost_from_container += l["from"] == "container";
  std::printf("%-26s %d (%d off the bed, %d out of the container; ground truth)\n", "stones lost",
              static_cast<int>(recorder.Lost().size()),
              static_cast<int>(recorder.Lost().size()) - lost_from_container, lost_from_container);
  std::printf("%-26s %d (%d failed)\n", "grasps", r.counts.grasps, r.counts.grasp_failures);
  std::printf(
      "%-26s %d (%d failed: stopped on force or out of reach; %d segment%s marked too "
      "heavy)\n",
      "pushes", r.counts.pushes, r.counts.push_failures, r.too_heavy, r.too_heavy == 1 ? "" : "s");
  std::printf("%-26s %d\n", "actions", r.counts.actions);
  std::printf("%-26s %d (%d scans, %d closer looks)\n", "views", static_cast<int>(p.views.size()),
              r.scans, r.looks);
  std::printf("%-26s %d relocations, %.2f m driven in %.1f s\n", "base", r.relocations, r.driven_m,
              r.driving_s);
  std::printf("%-26s %s\n", "stop reason", std::string(ToString(r.stop)).c_str());
  std::printf("%-26s %.1f s simulated, %.1f s wall\n", "time", simulation.time(), wall);
  std::printf("%-26s %.1f ms\n", "planning per action",
              summary["planning_ms_per_action"].get<double>());
  std::printf("run folder: %s\n", dir.string().c_str());
  if (o.view) {
    const fs::path page = dir / "replay.html";
    WriteRunReplay(dir, page);
    std::printf("replay: %s\n", page.string().c_str());
  }
  return kExitOk;
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run one simulated stone-collection trial: the robot perceives, grasps and pushes until the\n"
      "workspace is empty, the action budget is spent or nothing more can be done. Writes a run\n"
      "folder (config.yaml, log.jsonl, steps/NNN.png, summary.json; replay.html with --view)\n"
      "and prints a summary.\n"
      "Exit codes: 0 the trial ran (whatever it collected), 1 failure, 2 bad options, config,\n"
      "scenario, teach-in or faults file, or an unusable --out.");
  cmd->add_option("--scenario", o->scenario,
                  "scenario preset (pile, scatter, single, boulder_near, boulder_far, "
                  "boulder_line, field), a YAML file, or vpg:FILE")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the trial, >= 0 (default: the scenario's)")
      ->check(kNonNegativeSeed);
  cmd->add_option("--camera", o->camera, "head camera: A, S_H, S_M or S_L")
      ->check(CLI::IsMember({"A", "S_H", "S_M", "S_L"}))
      ->capture_default_str();
  cmd->add_option("--config", o->config,
                  "YAML config: perception and the pipeline section (see `pushgrasp config`)");
  cmd->add_option("--backend", o->backend, "S1 backend: organized or pcl")
      ->check(CLI::IsMember({"organized", "pcl"}))
      ->capture_default_str();
  cmd->add_flag("--no-push", o->no_push, "forbid pushing (the paper's ablation)");
  cmd->add_option("--max-actions", o->max_actions,
                  "action budget (grasps + pushes); default: the config's pipeline.max_actions (" +
                      std::to_string(PipelineParams{}.max_actions) + ")");
  cmd->add_option("--out", o->out, "run folder (default: runs/<scenario>-seed<seed>)");
  AddTeachInOption(*cmd, &o->teach_in);
  cmd->add_option("--faults", o->faults,
                  "inject faults into the simulated robot: a YAML file (see sim/README.md) or a "
                  "preset (none, depth_dropout, ft, odometry, slip, servo_timeout, base_short, "
                  "all); seeded by the file's seed and the trial's");
  cmd->add_option("--robot", o->robot,
                  "robot profile, a YAML file (see config/robots/armar6_sim.yaml): safe poses, "
                  "carry path, camera mount, arm roles, reach, base strip; default: the built-in "
                  "profile of the simulated ARMAR-6");
  cmd->add_flag("--no-sleep", o->no_sleep,
                "simulate resting stones every step instead of freezing them until something comes "
                "near (slower; for checking that sleeping does not change the results)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_flag("--view", o->view,
                "write the 3D replay of the trial, RUN_DIR/replay.html, at the end (see "
                "`pushgrasp view`)");
  cmd->callback([o] { RunCommand("run", [&] { return RunTrial(*o); }); });
}

}  // namespace pushgrasp::apps
