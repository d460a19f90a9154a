#pragma once
// The replay of a run folder (`pushgrasp view`): one self-contained HTML page that shows a trial in
// 3D, step by step (one step per decision): the point cloud of the frame the decision saw, in W;
// the segments in the overview's colours with their boxes and verdicts; theta' as gripper glyphs
// (green executable, red not, white the chosen grasp); a push as an arrow with the rod's corridor;
// the failure memory and the too-heavy marks; the robot base, its views, the bed and the
// container; and, for a simulated run, the true stones as outlines (a toggle). A timeline with the
// decision's reason, the outcome and the running counts. three.js is compiled into the library
// and inlined, so the page opens offline from disk.
//
// Pure apart from the clock-free text it builds: the caller reads the files (log.jsonl,
// summary.json, steps/NNN.depth.png, NNN.camera.yaml, NNN.labels.png) and writes the page.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::viz {

/// How much of each frame's point cloud a replay carries. Points are quantised to 1 mm in W.
struct ReplayParams {
  /// Points over the workspace region (grown by margin_m): every stride-th pixel in both
  /// directions, the smallest stride that keeps them to at most this many a step, >= 1.
  int max_points_inside = 60000;
  /// Points outside that region (the floor, the robot's surroundings) take this many times that
  /// stride, >= 1.
  int outside_factor = 4;
  double margin_m = 0.05;  ///< >= 0
  void Validate() const;
};

/// One step's recorded frame: steps/NNN.depth.png with NNN.camera.yaml, and NNN.labels.png.
struct ReplayFrame {
  DepthImage depth;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// The segment id of every pixel (0: none), width * height of them, or empty (an older run).
  std::vector<std::uint16_t> labels;
};

/// The replay of one run, built from its log and its files.
class Replay {
 public:
  /// Parses the text of log.jsonl. Every line must be a JSON object with a string "type"; a
  /// decision needs an integer "action" and a string "decision", an outcome an integer "action"
  /// that a decision before it announced and a string "skill". Unknown types are skipped. Throws
  /// std::invalid_argument "<source> line N: <what is wrong>" for the first line that breaks this.
  Replay(std::string_view log_jsonl, const std::string& source, ReplayParams params = {});
  ~Replay();
  Replay(Replay&&) noexcept;
  Replay& operator=(Replay&&) noexcept;

  /// The steps: one per decision line, in log order.
  int num_steps() const;
  /// Step i's action index: its files are steps/NNN.* with NNN this number in three digits.
  int step_action(int i) const;
  /// True when the log starts with the trial line (log version 2: bed, views, container).
  bool has_scene() const;

  void SetTitle(std::string title);
  /// A line the page shows above the timeline (an older log, a missing summary, ...).
  void AddNote(std::string note);
  /// summary.json's text. Throws std::invalid_argument "<source>: ..." unless it is a JSON object.
  void SetSummary(std::string_view summary_json, const std::string& source);
  /// Step i's frame, sampled and quantised (ReplayParams). Throws std::invalid_argument for an
  /// index out of range, a frame whose intrinsics do not fit its size, or labels of another size.
  void SetFrame(int i, const ReplayFrame& frame);
  /// Step i has no frame: `why` names the file that is missing or unreadable; the page says so.
  void SetFrameMissing(int i, std::string why);

  /// The data the page embeds (JSON): the run, the scene, the summary and every step with its
  /// running counts after its outcome.
  std::string Json() const;
  /// The self-contained page: three.js, the viewer and Json().
  std::string Html() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// RFC 4648 base64 of `bytes`.
std::string Base64(std::string_view bytes);
/// The version of the three.js compiled in (third_party/three/VERSION).
std::string_view ThreeJsVersion();

}  // namespace pushgrasp::viz
