#include "pushgrasp/viz/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "pushgrasp/eval/report_page.h"
#include "pushgrasp/viz/draw.h"
#include "replay_assets.h"

namespace pushgrasp::viz {
namespace {

using nlohmann::json;

constexpr double kQuantum = 0.001;  // metres a unit of the quantised points
constexpr int kReplayFormatVersion = 1;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

std::string Hex(Rgb c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c[0], c[1], c[2]);
  return b;
}

// The little-endian bytes of `values`, base64.
template <typename T>
std::string Base64Of(const std::vector<T>& values) {
  std::string bytes;
  bytes.reserve(values.size() * sizeof(T));
  for (const T v : values) {
    auto u = static_cast<std::make_unsigned_t<T>>(v);
    for (std::size_t k = 0; k < sizeof(T); ++k) {
      bytes.push_back(static_cast<char>(u & 0xff));
      u = static_cast<std::make_unsigned_t<T>>(u >> 8);
    }
  }
  return Base64(bytes);
}

// A field of a log line, or a failure naming the line and the field.
const json& Field(const json& line, const char* key, json::value_t type, const std::string& where) {
  const auto it = line.find(key);
  const bool ok =
      it != line.end() &&
      (it->type() == type || (type == json::value_t::number_integer && it->is_number_unsigned()));
  if (!ok) {
    const char* want = type == json::value_t::string ? "a string" : "an integer";
    Fail(where + ": \"" + key + "\" must be " + want +
         (it == line.end() ? " (missing)" : ", got " + it->dump()));
  }
  return *it;
}

// The workspace region (x, y in W) of the trial line, grown by `margin`, if the log has one.
struct Region {
  double x0, y0, x1, y1;
  bool Contains(const Eigen::Vector3d& p) const {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
  }
};
std::optional<Region> WorkspaceOf(const json& trial, double margin) {
  if (!trial.is_object()) return std::nullopt;
  try {
    const json& ws = trial.at("workspace");
    const auto lo = ws.at("min_W").get<std::vector<double>>();
    const auto hi = ws.at("max_W").get<std::vector<double>>();
    if (lo.size() < 2 || hi.size() < 2) return std::nullopt;
    return Region{lo[0] - margin, lo[1] - margin, hi[0] + margin, hi[1] + margin};
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

struct Step {
  json decision;                  // the decision line
  json perception;                // the perception line before it (its frame), or null
  json outcome;                   // the outcome line of its action, or null
  json lost = json::array();      // stone_lost lines while it ran
  json points;                    // the sampled cloud, or null
  json segments = json::array();  // the labels the sampled points carry, with their colours
  json camera;                    // the frame's camera pose, or null
  std::string missing;            // why there is no frame
};

}  // namespace

void ReplayParams::Validate() const {
  if (max_points_inside < 1) Fail("ReplayParams.max_points_inside must be >= 1");
  if (outside_factor < 1) Fail("ReplayParams.outside_factor must be >= 1");
  if (!(margin_m >= 0) || !std::isfinite(margin_m)) Fail("ReplayParams.margin_m must be >= 0");
}

struct Replay::Impl {
  ReplayParams params;
  std::string source;
  std::string title = "pushgrasp replay";
  std::vector<std::string> notes;
  json trial;    // the trial line, or null
  json summary;  // summary.json, or null
  std::vector<Step> steps;
  int lines = 0;
};

Replay::Replay(std::string_view text, const std::string& source, ReplayParams params)
    : impl_(std::make_unique<Impl>()) {
  params.Validate();
  impl_->params = params;
  impl_->source = source;
  json last_perception;
  std::size_t pos = 0;
  int number = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    if (raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::string where = source + " line " + std::to_string(number);
    json line;
    try {
      line = json::parse(raw);
    } catch (const json::parse_error& e) {
      std::string what = e.what();
      // "[json.exception.parse_error.101] parse error at line 1, column 5: ..." -> the reason.
      if (const auto colon = what.find(": "); colon != std::string::npos) {
        what = what.substr(colon + 2);
      }
      Fail(where + ": not a JSON object (" + what + ")");
    }
    if (!line.is_object()) Fail(where + ": not a JSON object");
    const std::string type = Field(line, "type", json::value_t::string, where).get<std::string>();
    ++impl_->lines;
    if (type == "trial") {
      if (impl_->trial.is_null()) impl_->trial = std::move(line);
    } else if (type == "perception") {
      last_perception = std::move(line);
    } else if (type == "decision") {
      Field(line, "action", json::value_t::number_integer, where);
      Field(line, "decision", json::value_t::string, where);
      Step s;
      s.decision = std::move(line);
      s.perception = last_perception;
      impl_->steps.push_back(std::move(s));
    } else if (type == "outcome") {
      const int action = Field(line, "action", json::value_t::number_integer, where).get<int>();
      Field(line, "skill", json::value_t::string, where);
      Step* owner = nullptr;
      for (auto it = impl_->steps.rbegin(); it != impl_->steps.rend(); ++it) {
        if (it->decision["action"].get<int>() == action) {
          owner = &*it;
          break;
        }
      }
      if (!owner) {
        Fail(where + ": the outcome of action " + std::to_string(action) +
             ", which no decision before it announced");
      }
      owner->outcome = std::move(line);
    } else if (type == "stone_lost") {
      if (!impl_->steps.empty()) impl_->steps.back().lost.push_back(std::move(line));
    }
    // Other types: from a newer log; skipped.
  }
}

Replay::~Replay() = default;
Replay::Replay(Replay&&) noexcept = default;
Replay& Replay::operator=(Replay&&) noexcept = default;

int Replay::num_steps() const { return static_cast<int>(impl_->steps.size()); }

int Replay::step_action(int i) const {
  if (i < 0 || i >= num_steps()) Fail("step " + std::to_string(i) + " out of range");
  return impl_->steps[static_cast<std::size_t>(i)].decision["action"].get<int>();
}

bool Replay::has_scene() const { return impl_->trial.is_object(); }

void Replay::SetTitle(std::string title) { impl_->title = std::move(title); }

void Replay::AddNote(std::string note) { impl_->notes.push_back(std::move(note)); }

void Replay::SetSummary(std::string_view text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    Fail(source + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) Fail(source + ": not a JSON object");
  impl_->summary = std::move(j);
}

void Replay::SetFrame(int i, const ReplayFrame& f) {
  if (i < 0 || i >= num_steps()) Fail("step " + std::to_string(i) + " out of range");
  Step& step = impl_->steps[static_cast<std::size_t>(i)];
  const int w = f.depth.width, h = f.depth.height;
  if (w <= 0 || h <= 0 || f.depth.depth_m.size() != static_cast<std::size_t>(w) * h) {
    Fail("step " + std::to_string(i) + ": an empty or inconsistent depth image");
  }
  CameraIntrinsics K = f.intrinsics;
  if (K.width == 0 && K.height == 0) K.width = w, K.height = h;
  if (K.width != w || K.height != h) {
    Fail("step " + std::to_string(i) + ": the camera file is for " + std::to_string(K.width) + "x" +
         std::to_string(K.height) + ", the depth image is " + std::to_string(w) + "x" +
         std::to_string(h));
  }
  K.Validate();
  if (!f.labels.empty() && f.labels.size() != f.depth.depth_m.size()) {
    Fail("step " + std::to_string(i) + ": " + std::to_string(f.labels.size()) +
         " labels for a frame of " + std::to_string(f.depth.depth_m.size()) + " pixels");
  }
  PointCloud cloud;
  DepthToCloud(f.depth, K, &cloud);
  const ReplayParams& p = impl_->params;
  const std::optional<Region> region = WorkspaceOf(impl_->trial, p.margin_m);
  // The stride over the region: the smallest that keeps its points to max_points_inside.
  std::vector<Eigen::Vector3d> p_W(cloud.points.size());
  std::vector<char> inside(cloud.points.size(), 0);
  long valid_inside = 0;
  for (std::size_t k = 0; k < cloud.points.size(); ++k) {
    if (!cloud.points[k].allFinite()) continue;
    p_W[k] = f.X_WC * cloud.points[k].cast<double>();
    inside[k] = !region || region->Contains(p_W[k]);
    valid_inside += inside[k];
  }
  int stride = 1;
  while (valid_inside / (static_cast<long>(stride) * stride) > p.max_points_inside) ++stride;
  const int coarse = stride * p.outside_factor;
  // The origin: the bed centre when the log gives it, else the camera's foot point.
  Eigen::Vector3d origin = f.X_WC.translation();
  try {
    if (impl_->trial.is_object()) {
      const auto c = impl_->trial.at("bed").at("centre_W").get<std::vector<double>>();
      if (c.size() == 3) origin = {c[0], c[1], c[2]};
    }
  } catch (const json::exception&) {
  }
  origin = (origin / kQuantum).array().round().matrix() * kQuantum;
  std::vector<std::int16_t> xyz;
  std::vector<std::uint16_t> labels;
  std::map<int, int> label_points;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t k = static_cast<std::size_t>(v) * w + u;
      if (!cloud.points[k].allFinite()) continue;
      const int s = inside[k] ? stride : coarse;
      if (u % s != 0 || v % s != 0) continue;
      const Eigen::Vector3d q = ((p_W[k] - origin) / kQuantum).array().round().matrix();
      if (q.cwiseAbs().maxCoeff() > 32767) continue;  // beyond +-32 m of the bed: not shown
      for (int a = 0; a < 3; ++a) xyz.push_back(static_cast<std::int16_t>(q[a]));
      const std::uint16_t label = f.labels.empty() ? 0 : f.labels[k];
      labels.push_back(label);
      if (label) ++label_points[label];
    }
  }
  step.points = {{"count", labels.size()},
                 {"origin", {origin.x(), origin.y(), origin.z()}},
                 {"quantum_m", kQuantum},
                 {"stride", stride},
                 {"outside_stride", region ? coarse : stride},
                 {"xyz_int16", Base64Of(xyz)},
                 {"labels", !f.labels.empty()}};
  if (!f.labels.empty()) step.points["label_uint16"] = Base64Of(labels);
  step.segments = json::array();
  for (const auto& [id, n] : label_points) {
    step.segments.push_back({{"id", id}, {"colour", Hex(LabelColour(id))}, {"points", n}});
  }
  const Eigen::Quaterniond q(f.X_WC.linear());
  step.camera = {{"position_W",
                  {f.X_WC.translation().x(), f.X_WC.translation().y(), f.X_WC.translation().z()}},
                 {"quaternion_W", {q.w(), q.x(), q.y(), q.z()}},
                 {"fx", K.fx},
                 {"fy", K.fy},
                 {"cx", K.cx},
                 {"cy", K.cy},
                 {"width", K.width},
                 {"height", K.height}};
  step.missing.clear();
}

void Replay::SetFrameMissing(int i, std::string why) {
  if (i < 0 || i >= num_steps()) Fail("step " + std::to_string(i) + " out of range");
  Step& step = impl_->steps[static_cast<std::size_t>(i)];
  step.points = nullptr;
  step.segments = json::array();
  step.camera = nullptr;
  step.missing = std::move(why);
}

std::string Replay::Json() const {
  const Impl& m = *impl_;
  json run = json::object();
  for (const json* from : {&m.summary, &m.trial}) {
    if (!from->is_object()) continue;
    for (const char* key : {"scenario", "seed", "camera", "backend", "push", "stones_total"}) {
      if (from->contains(key) && !run.contains(key)) run[key] = (*from)[key];
    }
  }
  json steps = json::array();
  int grasps = 0, pushes = 0, grasp_failures = 0, push_failures = 0, sensed = 0;
  std::optional<int> in_container;
  for (std::size_t i = 0; i < m.steps.size(); ++i) {
    const Step& s = m.steps[i];
    json j = s.decision;
    j.erase("type");
    if (!j.contains("boxes_W") && s.perception.is_object()) {
      j["boxes_centre_W"] = s.perception.value("boxes", json::array());  // an older log
    }
    if (s.outcome.is_object()) {
      json o = s.outcome;
      o.erase("type");
      const std::string skill = o.value("skill", "");
      if (skill == "grasp") {
        ++grasps;
        const bool collected = o.value("collected", false);
        sensed += collected;
        grasp_failures += !collected;
      } else if (skill == "push") {
        ++pushes;
        push_failures += o.value("push", "done") != "done";
      }
      if (o.contains("truth") && o["truth"].is_object() &&
          o["truth"].contains("stones_in_container")) {
        in_container = o["truth"]["stones_in_container"].get<int>();
      }
      j["outcome"] = std::move(o);
    } else {
      j["outcome"] = nullptr;
    }
    j["lost"] = s.lost;
    j["counts"] = {{"stones", in_container ? *in_container : sensed},
                   {"stones_truth", in_container.has_value()},
                   {"stones_sensed", sensed},
                   {"grasps", grasps},
                   {"grasp_failures", grasp_failures},
                   {"pushes", pushes},
                   {"push_failures", push_failures}};
    char file[16];
    std::snprintf(file, sizeof file, "%03d", s.decision["action"].get<int>());
    j["file"] = std::string("steps/") + file;
    j["points"] = s.points;
    j["segment_colours"] = s.segments;
    j["frame_camera"] = s.camera;
    if (!s.missing.empty()) j["missing"] = s.missing;
    steps.push_back(std::move(j));
  }
  const json data = {{"format", "pushgrasp-replay"},
                     {"version", kReplayFormatVersion},
                     {"title", m.title},
                     {"source", m.source},
                     {"notes", m.notes},
                     {"run", run},
                     {"scene", m.trial},
                     {"summary", m.summary},
                     {"points",
                      {{"max_points_inside", m.params.max_points_inside},
                       {"outside_factor", m.params.outside_factor},
                       {"margin_m", m.params.margin_m},
                       {"quantum_m", kQuantum}}},
                     {"three_version", ThreeJsVersion()},
                     {"steps", std::move(steps)}};
  // NaN or infinite values (none expected) become null instead of failing the dump.
  return data.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string Replay::Html() const {
  // In a <script> element only "</script" and "<!--" are special; JSON has '<' only in strings,
  // where \u003c means the same.
  std::string data = Json();
  std::string safe;
  safe.reserve(data.size() + 64);
  for (const char c : data) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  const std::string_view three = assets::ThreeModule();
  std::string html;
  html.reserve(safe.size() + three.size() * 4 / 3 + 100000);
  html += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"pushgrasp view\">\n";
  html += "<title>" + eval::EscapeHtml(impl_->title) + "</title>\n<style>\n";
  html += assets::ReplayCss();
  html += "</style>\n</head>\n<body>\n";
  html +=
      "<div id=\"app\"><p id=\"loading\">Loading the replay… (it needs JavaScript with "
      "WebGL)</p></div>\n";
  html += "<noscript>This replay needs JavaScript.</noscript>\n";
  html += "<script type=\"application/json\" id=\"replay-data\">";
  html += safe;
  html += "</script>\n";
  html += "<!-- three.js " + std::string(ThreeJsVersion()) + ", from the npm package three, ";
  html += "inlined below as a data URL. Its licence:\n";
  std::string licence(assets::ThreeLicense());
  for (std::size_t k = 0; (k = licence.find("--", k)) != std::string::npos;)
    licence.replace(k, 2, "- -");
  html += licence;
  html += "-->\n<script type=\"module\">\nimport * as THREE from \"data:text/javascript;base64,";
  html += Base64(three);
  html += "\";\n";
  html += assets::ReplayJs();
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint8_t>(bytes[i]) << 16) |
                            (static_cast<std::uint8_t>(bytes[i + 1]) << 8) |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t n = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (rest == 2) n |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += rest == 2 ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string_view ThreeJsVersion() {
  std::string_view v = assets::ThreeVersion();
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r' || v.back() == ' '))
    v.remove_suffix(1);
  return v;
}

}  // namespace pushgrasp::viz
