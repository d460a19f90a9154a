#include "pushgrasp/sim/robot_profile.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"
#include "yaml_reader.h"

namespace pushgrasp::sim {
namespace {

using Reader = YamlReader<RobotProfileError>;

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw RobotProfileError(field + ": " + what);
}

bool Finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}
bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void RequireRange(const std::vector<double>& r, double lo, double hi, const std::string& field) {
  Require(r.size() == 2 && Finite(r) && r[0] < r[1] && r[0] >= lo && r[1] <= hi, field,
          "must be [min, max] with min < max within [" + std::to_string(lo) + ", " +
              std::to_string(hi) + "]");
}

void RequirePose(const DownToolPose& p, const std::string& field) {
  Require(Finite(p.position_m), field + ".position_m", "must be three finite numbers");
  Require(Finite(p.x_axis) && std::hypot(p.x_axis.x(), p.x_axis.y()) > 1e-6, field + ".x_axis",
          "must be finite with a nonzero horizontal part");
}

robot::ArmSide ParseSide(const Reader& r, const char* key) {
  std::string s;
  r.Get(key, &s);
  if (s == "left") return robot::ArmSide::kLeft;
  if (s == "right") return robot::ArmSide::kRight;
  r.Fail(r.Path(key), "must be left or right, got '" + s + "'");
}

void GetVector3(const Reader& r, const char* key, Eigen::Vector3d* out) {
  if (!r.Has(key)) return;
  std::vector<double> v;
  r.Get(key, &v);
  if (v.size() != 3) r.Fail(r.Path(key), "must be three numbers [x, y, z]");
  *out = Eigen::Vector3d(v[0], v[1], v[2]);
}

DownToolPose ParsePose(const Reader& r) {
  r.Keys({"position_m", "x_axis"});
  DownToolPose p;
  if (!r.Has("position_m")) r.Fail(r.Path("position_m"), "is required");
  GetVector3(r, "position_m", &p.position_m);
  GetVector3(r, "x_axis", &p.x_axis);
  return p;
}

void EmitVector(YAML::Emitter& y, const std::vector<double>& v) {
  y << YAML::Flow << YAML::BeginSeq;
  for (double x : v) y << x;
  y << YAML::EndSeq;
}
void EmitVector(YAML::Emitter& y, const Eigen::Vector3d& v) {
  EmitVector(y, std::vector<double>{v.x(), v.y(), v.z()});
}
void EmitPose(YAML::Emitter& y, const DownToolPose& p) {
  y << YAML::Flow << YAML::BeginMap << YAML::Key << "position_m" << YAML::Value;
  EmitVector(y, p.position_m);
  y << YAML::Key << "x_axis" << YAML::Value;
  EmitVector(y, p.x_axis);
  y << YAML::EndMap;
}

}  // namespace

std::string ToString(robot::ArmSide side) {
  return side == robot::ArmSide::kLeft ? "left" : "right";
}

Eigen::Isometry3d DownToolPose::Pose() const { return robot::RodPose(position_m, x_axis); }

void RobotProfile::Validate() const {
  Require(!name.empty() && IsPrintableUtf8(name), "name", "must be printable, nonempty text");
  Require(hand_arm != rod_arm, "arms", "hand and rod must be on different arms");
  const SafePoseProfile& s = safe_pose;
  Require(!s.q_safe.empty() && Finite(s.q_safe), "safe_pose.q_safe",
          "must be a nonempty list of finite angles");
  Require(s.ik_seed.size() == s.q_safe.size() && Finite(s.ik_seed), "safe_pose.ik_seed",
          "must be finite and as long as safe_pose.q_safe");
  Require(std::isfinite(s.duration_s) && s.duration_s > 0, "safe_pose.duration_s", "must be > 0");
  RequirePose(s.ready_hand, "safe_pose.ready_hand");
  RequirePose(s.ready_rod, "safe_pose.ready_rod");
  Require(!carry_path.empty(), "carry_path", "must hold at least one pose");
  for (std::size_t i = 0; i < carry_path.size(); ++i)
    RequirePose(carry_path[i], "carry_path[" + std::to_string(i) + "]");
  Require(Finite(camera.pan_tilt_m) && camera.pan_tilt_m.z() > 0, "camera.pan_tilt_m",
          "must be finite, above the floor");
  RequireRange(camera.pan_rad, -M_PI, M_PI, "camera.pan_rad");
  RequireRange(camera.tilt_rad, -0.5 * M_PI, 0.5 * M_PI, "camera.tilt_rad");
  Require(std::isfinite(reach_m) && reach_m > 0 && reach_m < 5, "reach_m", "must be in (0, 5) m");
  Require(std::isfinite(reach_width_m) && reach_width_m > 0 && reach_width_m < 5, "reach_width_m",
          "must be in (0, 5) m");
  const BaseProfile& b = base;
  Require(std::isfinite(b.standoff_m) && b.standoff_m > 0, "base.standoff_m", "must be > 0");
  Require(std::isfinite(b.advance_m) && b.advance_m >= 0 && b.advance_m < b.standoff_m,
          "base.advance_m", "must be in [0, base.standoff_m)");
  Require(std::isfinite(b.strip_depth_m) && b.strip_depth_m >= 0, "base.strip_depth_m",
          "must be >= 0");
  Require(std::isfinite(b.side_margin_m) && b.side_margin_m >= 0, "base.side_margin_m",
          "must be >= 0");
  Require(std::isfinite(b.step_m) && b.step_m > 0, "base.step_m", "must be > 0");
  Require(b.min_limit_distance >= 0 && b.min_limit_distance < 0.5, "base.min_limit_distance",
          "must be in [0, 0.5)");
  Require(std::isfinite(b.speed_mps) && b.speed_mps > 0, "base.speed_mps", "must be > 0");
  Require(std::isfinite(b.clearance_m) && b.clearance_m > 0, "base.clearance_m", "must be > 0");
  Require(reach_m > b.standoff_m - b.advance_m, "reach_m",
          "must be > base.standoff_m - base.advance_m (the bed out of reach)");
}

RobotProfile DefaultRobotProfile() { return RobotProfile{}; }

RobotProfile ParseRobotProfile(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw RobotProfileError(source_name + ": YAML syntax error at line " +
                            std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  RobotProfile p;
  if (!root || root.IsNull()) return p;
  const Reader r(root, "", source_name);
  r.Keys({"name", "arms", "safe_pose", "carry_path", "camera", "reach_m", "reach_width_m", "base"});
  r.Get("name", &p.name);
  if (r.Has("arms")) {
    const Reader a = r.Child("arms");
    a.Keys({"hand", "rod"});
    if (a.Has("hand")) p.hand_arm = ParseSide(a, "hand");
    if (a.Has("rod")) p.rod_arm = ParseSide(a, "rod");
  }
  if (r.Has("safe_pose")) {
    const Reader s = r.Child("safe_pose");
    s.Keys({"q_safe", "duration_s", "ik_seed", "ready_hand", "ready_rod"});
    s.Get("q_safe", &p.safe_pose.q_safe);
    s.Get("duration_s", &p.safe_pose.duration_s);
    s.Get("ik_seed", &p.safe_pose.ik_seed);
    if (s.Has("ready_hand")) p.safe_pose.ready_hand = ParsePose(s.Child("ready_hand"));
    if (s.Has("ready_rod")) p.safe_pose.ready_rod = ParsePose(s.Child("ready_rod"));
  }
  if (r.Has("carry_path")) {
    const YAML::Node n = root["carry_path"];
    if (!n.IsSequence()) r.Fail("carry_path", "must be a list of poses");
    p.carry_path.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = "carry_path[" + std::to_string(i) + "]";
      p.carry_path.push_back(ParsePose(Reader(n[i], path, source_name)));
    }
  }
  if (r.Has("camera")) {
    const Reader c = r.Child("camera");
    c.Keys({"pan_tilt_m", "pan_rad", "tilt_rad"});
    GetVector3(c, "pan_tilt_m", &p.camera.pan_tilt_m);
    c.Get("pan_rad", &p.camera.pan_rad);
    c.Get("tilt_rad", &p.camera.tilt_rad);
  }
  r.Get("reach_m", &p.reach_m);
  r.Get("reach_width_m", &p.reach_width_m);
  if (r.Has("base")) {
    const Reader b = r.Child("base");
    b.Keys({"standoff_m", "advance_m", "strip_depth_m", "side_margin_m", "step_m",
            "min_limit_distance", "speed_mps", "drive_around", "clearance_m"});
    b.Get("standoff_m", &p.base.standoff_m);
    b.Get("advance_m", &p.base.advance_m);
    b.Get("strip_depth_m", &p.base.strip_depth_m);
    b.Get("side_margin_m", &p.base.side_margin_m);
    b.Get("step_m", &p.base.step_m);
    b.Get("min_limit_distance", &p.base.min_limit_distance);
    b.Get("speed_mps", &p.base.speed_mps);
    b.Get("drive_around", &p.base.drive_around);
    b.Get("clearance_m", &p.base.clearance_m);
  }
  try {
    p.Validate();
  } catch (const RobotProfileError& e) {
    throw RobotProfileError(source_name + ": " + e.what());
  }
  return p;
}

RobotProfile LoadRobotProfile(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const IoError& e) {
    throw RobotProfileError(std::string("cannot read the robot profile: ") + e.what());
  }
  return ParseRobotProfile(text, path.string());
}

RobotProfile ResolveRobotProfile(const std::string& file) {
  return file.empty() ? DefaultRobotProfile() : LoadRobotProfile(file);
}

std::string RobotProfileToYaml(const RobotProfile& p) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap;
  y << YAML::Key << "name" << YAML::Value << p.name;
  y << YAML::Key << "arms" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "hand"
    << YAML::Value << ToString(p.hand_arm) << YAML::Key << "rod" << YAML::Value
    << ToString(p.rod_arm) << YAML::EndMap;
  y << YAML::Key << "safe_pose" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "q_safe" << YAML::Value;
  EmitVector(y, p.safe_pose.q_safe);
  y << YAML::Key << "duration_s" << YAML::Value << p.safe_pose.duration_s;
  y << YAML::Key << "ik_seed" << YAML::Value;
  EmitVector(y, p.safe_pose.ik_seed);
  y << YAML::Key << "ready_hand" << YAML::Value;
  EmitPose(y, p.safe_pose.ready_hand);
  y << YAML::Key << "ready_rod" << YAML::Value;
  EmitPose(y, p.safe_pose.ready_rod);
  y << YAML::EndMap;
  y << YAML::Key << "carry_path" << YAML::Value << YAML::BeginSeq;
  for (const DownToolPose& c : p.carry_path) EmitPose(y, c);
  y << YAML::EndSeq;
  y << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "pan_tilt_m" << YAML::Value;
  EmitVector(y, p.camera.pan_tilt_m);
  y << YAML::Key << "pan_rad" << YAML::Value;
  EmitVector(y, p.camera.pan_rad);
  y << YAML::Key << "tilt_rad" << YAML::Value;
  EmitVector(y, p.camera.tilt_rad);
  y << YAML::EndMap;
  y << YAML::Key << "reach_m" << YAML::Value << p.reach_m;
  y << YAML::Key << "reach_width_m" << YAML::Value << p.reach_width_m;
  const BaseProfile& b = p.base;
  y << YAML::Key << "base" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "standoff_m" << YAML::Value << b.standoff_m;
  y << YAML::Key << "advance_m" << YAML::Value << b.advance_m;
  y << YAML::Key << "strip_depth_m" << YAML::Value << b.strip_depth_m;
  y << YAML::Key << "side_margin_m" << YAML::Value << b.side_margin_m;
  y << YAML::Key << "step_m" << YAML::Value << b.step_m;
  y << YAML::Key << "min_limit_distance" << YAML::Value << b.min_limit_distance;
  y << YAML::Key << "speed_mps" << YAML::Value << b.speed_mps;
  y << YAML::Key << "drive_around" << YAML::Value << b.drive_around;
  y << YAML::Key << "clearance_m" << YAML::Value << b.clearance_m;
  y << YAML::EndMap << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

robot::SafePoseParams SafeMotion(const RobotProfile& profile, robot::ArmSide side,
                                 const robot::Kinematics& kinematics) {
  profile.Validate();
  const SafePoseProfile& s = profile.safe_pose;
  const int n = kinematics.num_joints(side);
  Require(static_cast<int>(s.q_safe.size()) == n, "safe_pose.q_safe",
          "has " + std::to_string(s.q_safe.size()) + " angles; the " + ToString(side) +
              " arm has " + std::to_string(n) + " joints");
  robot::SafePoseParams p;
  p.q_safe = Eigen::Map<const Eigen::VectorXd>(s.q_safe.data(), n);
  p.duration_s = s.duration_s;
  const bool hand = side == profile.hand_arm;
  const robot::IkResult ik =
      kinematics.SolveIk(side, (hand ? s.ready_hand : s.ready_rod).Pose(),
                         Eigen::Map<const Eigen::VectorXd>(s.ik_seed.data(), n));
  Require(ik.reachable, hand ? "safe_pose.ready_hand" : "safe_pose.ready_rod",
          "is out of the " + ToString(side) + " arm's reach");
  p.q_ready = ik.q;
  return p;
}

std::vector<Eigen::Isometry3d> CarryPath_B(const RobotProfile& profile) {
  std::vector<Eigen::Isometry3d> path;
  for (const DownToolPose& c : profile.carry_path) path.push_back(c.Pose());
  return path;
}

robot::BasePlacementParams BasePlacement(const RobotProfile& profile,
                                         const Eigen::AlignedBox2d& bed_W) {
  const BaseProfile& b = profile.base;
  robot::BasePlacementParams p;
  p.max_x_m = bed_W.min().x() - b.standoff_m + b.advance_m;
  p.min_x_m = p.max_x_m - b.strip_depth_m;
  p.min_y_m = bed_W.min().y() - b.side_margin_m;
  p.max_y_m = bed_W.max().y() + b.side_margin_m;
  p.step_m = b.step_m;
  p.min_limit_distance = b.min_limit_distance;
  return p;
}

WorkspaceRegion ReachableWorkspace(const RobotProfile& profile, const Eigen::AlignedBox2d& bed_W,
                                   WorkspaceRegion region) {
  const BaseProfile& b = profile.base;
  const double far_x = bed_W.min().x() - b.standoff_m + b.advance_m + profile.reach_m;
  region.max_W.x() = std::min(region.max_W.x(), far_x);
  return region;
}

ScanViewParams ScanViews(const RobotProfile& profile, const CameraIntrinsics& intrinsics,
                         const Eigen::AlignedBox2d& bed_W, const WorkspaceRegion& region,
                         const Eigen::Vector2d& start_W) {
  ScanViewParams s;
  s.intrinsics = intrinsics;
  s.camera_B = profile.camera.pan_tilt_m;
  s.min_pitch_rad = std::max(0.0, profile.camera.tilt_rad[0]);
  s.max_pitch_rad = std::min(0.5 * M_PI, profile.camera.tilt_rad[1]);
  // The base scans from standoff_m before the bed's edge; the region starts inside the walls.
  s.standoff_m = profile.base.standoff_m + (region.min_W.x() - bed_W.min().x());
  s.reach_depth_m = region.max_W.x() - region.min_W.x();
  s.reach_width_m = profile.reach_width_m;
  s.start_W = start_W;
  return s;
}

void RequireSimulatedHardware(const RobotProfile& profile) {
  const RobotProfile sim = DefaultRobotProfile();
  Require(profile.hand_arm == sim.hand_arm && profile.rod_arm == sim.rod_arm, "arms",
          "the simulated robot holds the hand in its right arm and the rod in its left");
  Require(profile.camera == sim.camera, "camera",
          "the simulated robot's head is fixed (pan_tilt_m [0.1, 0, 1.6], pan_rad [-1.5, 1.5], "
          "tilt_rad [-0.5, 1.4])");
}

}  // namespace pushgrasp::sim
