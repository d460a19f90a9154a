#include "pushgrasp/sim/robot_model.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::sim {
namespace {

std::string F(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

constexpr double kLink = 0.275;  // half of a 0.55 m arm segment
// Limits per joint (rad): rolls +-170 deg, shoulder and wrist pitch +-120 deg, elbow +-150 deg,
// the last roll +-175 deg.
constexpr double kLimits[7] = {2.967, 2.094, 2.967, 2.618, 2.967, 2.094, 3.054};
constexpr double kRadii[7] = {0.02, 0.05, 0.045, 0.042, 0.038, 0.035, 0.035};

// The collision class of arm/tool geoms: collide with the world (contype 1) and stones, not with
// each other (contype 4 & conaffinity 1 == 0).
constexpr const char* kCollide = "contype=\"4\" conaffinity=\"1\"";

void Arm(std::ostringstream& x, char s, double y, const std::string& tool) {
  const std::string p(1, s);
  const char* axes[7] = {"1 0 0", "0 1 0", "1 0 0", "0 1 0", "1 0 0", "0 1 0", "1 0 0"};
  const double offset[7] = {0.0, 0.0, kLink, kLink, kLink, kLink, 0.06};   // body origin on parent
  const double length[7] = {0.0, kLink, kLink, kLink, kLink, 0.06, 0.06};  // geom along +x
  std::string indent = "      ";
  for (int i = 0; i < 7; ++i) {
    const std::string pos = i == 0 ? "0.15 " + F(y) + " 1.25" : F(offset[i]) + " 0 0";
    x << indent << "<body name=\"" << p << "_link" << i + 1 << "\" pos=\"" << pos << "\">\n";
    indent += "  ";
    x << indent << "<joint name=\"" << p << "_j" << i + 1 << "\" axis=\"" << axes[i]
      << "\" range=\"" << F(-kLimits[i]) << " " << F(kLimits[i]) << "\" class=\"arm\"/>\n";
    if (length[i] > 0)
      x << indent << "<geom type=\"capsule\" fromto=\"0 0 0 " << F(length[i]) << " 0 0\" size=\""
        << F(kRadii[i]) << "\" " << kCollide << " rgba=\"0.7 0.7 0.75 1\"/>\n";
    else
      x << indent << "<geom type=\"sphere\" size=\"" << F(kRadii[i]) << "\" " << kCollide
        << " rgba=\"0.7 0.7 0.75 1\"/>\n";
  }
  // The tool body carries the wrist F/T site at its origin, axes of the tool frame T.
  x << indent << "<body name=\"" << p << "_tool_body\" pos=\"0.06 0 0\" xyaxes=\"0 1 0 0 0 1\">\n"
    << indent << "  <site name=\"" << p << "_ft\" size=\"0.01\"/>\n"
    << tool << indent << "</body>\n";
  for (int i = 6; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
}

std::string Hand() {
  std::ostringstream x;
  x << "          <geom type=\"box\" pos=\"0 0 0.03\" size=\"0.05 0.045 0.015\" " << kCollide
    << " class=\"finger\"/>\n"
    << "          <site name=\"r_tool\" pos=\"0 0 0.10\" size=\"0.005\"/>\n";
  struct Finger {
    const char* name;
    double x, y, axis, half_width;
  };
  // One wide thumb opposite two fingers; the gap between the two fingers (2.4 cm) is narrower than
  // the smallest stones.
  const Finger fingers[3] = {{"f0", -0.035, 0.0, 1.0, 0.02},
                             {"f1", 0.035, 0.028, -1.0, 0.016},
                             {"f2", 0.035, -0.028, -1.0, 0.016}};
  for (const Finger& f : fingers) {
    const std::string ax = "0 " + F(f.axis) + " 0";
    x << "          <body name=\"r_" << f.name << "_prox\" pos=\"" << F(f.x) << " " << F(f.y)
      << " 0.045\">\n"
      << "            <joint name=\"r_" << f.name << "_a\" axis=\"" << ax
      << "\" range=\"-0.6 1.6\" springref=\"-0.5\" class=\"finger\"/>\n"
      << "            <geom name=\"r_" << f.name
      << "_prox\" type=\"box\" pos=\"0 0 0.025\" size=\"0.008 " << F(f.half_width) << " 0.025\" "
      << kCollide << " class=\"finger\"/>\n"
      << "            <body name=\"r_" << f.name << "_dist\" pos=\"0 0 0.05\">\n"
      << "              <joint name=\"r_" << f.name << "_b\" axis=\"" << ax
      << "\" range=\"-0.3 1.6\" springref=\"0.3\" class=\"finger\"/>\n"
      << "              <geom name=\"r_" << f.name
      << "_dist\" type=\"box\" pos=\"0 0 0.02\" size=\"0.008 " << F(f.half_width) << " 0.02\" "
      << kCollide << " class=\"finger\"/>\n"
      << "            </body>\n"
      << "          </body>\n";
  }
  return x.str();
}

// Contact priority 2: the rod's contacts take its own low friction (smooth metal on stone), so it
// slides along a stone's face instead of wedging the stone into the gravel, and its own solref: a
// time constant, which MuJoCo scales with the light stones' mass (a fixed stiffness would make
// their contacts unstable at the 2 ms step).
std::string Rod(double friction) {
  std::ostringstream x;
  x << "          <geom type=\"capsule\" fromto=\"0 0 0.02 0 0 0.288\" size=\"" << F(kRodRadiusM)
    << "\" " << kCollide << " priority=\"2\" friction=\"" << F(friction)
    << " 0.01 0.001\" solref=\"0.01 1\" "
       "rgba=\"0.3 0.3 0.35 1\"/>\n"
    << "          <site name=\"l_tool\" pos=\"0 0 0.3\" size=\"0.005\"/>\n";
  return x.str();
}

}  // namespace

void RobotModelParams::Validate() const {
  auto req = [](bool ok, const char* f, const char* what = "must be > 0") {
    if (!ok) throw std::invalid_argument(std::string("RobotModelParams.") + f + ": " + what);
  };
  req(arm_kp > 0, "arm_kp");
  req(arm_damping >= 0, "arm_damping", "must be >= 0");
  req(arm_force_limit > 0, "arm_force_limit");
  req(base_kp > 0, "base_kp");
  req(base_force_limit > 0, "base_force_limit");
  req(grip_force_limit > 0, "grip_force_limit");
  req(finger_friction > 0, "finger_friction");
  req(rod_friction > 0, "rod_friction");
  req(finger_gravel_sink_m >= 0 && finger_gravel_sink_m < 0.1, "finger_gravel_sink_m",
      "must be in [0, 0.1)");
  req(container_inner_m > 0, "container_inner_m");
  req(container_depth_m > 0, "container_depth_m");
  req(container_floor_z_m > 0, "container_floor_z_m");
}

std::vector<std::string> RobotNames::FingerGeoms() {
  std::vector<std::string> v;
  for (const char* f : {"f0", "f1", "f2"})
    for (const char* link : {"_prox", "_dist"}) v.push_back(std::string("r_") + f + link);
  return v;
}

std::vector<std::string> RobotNames::ArmJoints(char side) {
  std::vector<std::string> v;
  for (int i = 1; i <= 7; ++i) v.push_back(std::string(1, side) + "_j" + std::to_string(i));
  return v;
}

std::vector<std::string> RobotNames::FingerJoints() {
  return {"r_f0_a", "r_f0_b", "r_f1_a", "r_f1_b", "r_f2_a", "r_f2_b"};
}

RobotMjcf MakeRobotMjcf(const RobotModelParams& p) {
  p.Validate();
  RobotMjcf m;
  std::ostringstream x;
  x << "    <body name=\"robot_base\" pos=\"0 0 0\">\n"
    << "      <joint name=\"base_x\" type=\"slide\" axis=\"1 0 0\" damping=\"2000\"/>\n"
    << "      <joint name=\"base_y\" type=\"slide\" axis=\"0 1 0\" damping=\"2000\"/>\n"
    << "      <joint name=\"base_yaw\" type=\"hinge\" axis=\"0 0 1\" damping=\"2000\"/>\n"
    << "      <geom type=\"box\" pos=\"0 0 0.18\" size=\"0.25 0.3 0.15\" contype=\"0\" "
       "conaffinity=\"0\" mass=\"80\" rgba=\"0.3 0.35 0.4 1\"/>\n"
    << "      <geom type=\"box\" pos=\"0 0 0.85\" size=\"0.1 0.16 0.5\" contype=\"0\" "
       "conaffinity=\"0\" mass=\"20\" rgba=\"0.4 0.45 0.5 1\"/>\n"
    << "      <body name=\"head_pan_link\" pos=\"0.1 0 1.55\">\n"
    << "        <joint name=\"head_pan\" axis=\"0 0 1\" range=\"-1.5 1.5\" limited=\"true\" "
       "damping=\"2\" "
       "armature=\"0.01\"/>\n"
    << "        <geom type=\"cylinder\" pos=\"-0.06 0 -0.02\" size=\"0.02 0.02\" contype=\"0\" "
       "conaffinity=\"0\" mass=\"0.5\"/>\n"
    << "        <body name=\"head_tilt_link\" pos=\"0 0 0.05\">\n"
    << "          <joint name=\"head_tilt\" axis=\"0 1 0\" range=\"-0.5 1.4\" limited=\"true\" "
       "damping=\"2\" "
       "armature=\"0.01\"/>\n"
    << "          <geom type=\"box\" pos=\"-0.07 0 0\" size=\"0.05 0.08 0.04\" contype=\"0\" "
       "conaffinity=\"0\" mass=\"1\" rgba=\"0.2 0.2 0.2 1\"/>\n"
    << "          <site name=\"head_camera\" xyaxes=\"0 -1 0 0 0 -1\" size=\"0.01\"/>\n"
    << "        </body>\n"
    << "      </body>\n";
  // The container on the robot's back: an open bin whose walls collide with stones. Its floor and
  // walls are thicker than a real bin's: a stone dropped in lands at about 2 m/s, and the soft
  // stone contact lets it sink centimetres into what it hits before stopping it; through a 1 cm
  // floor it came out underneath.
  const double a = 0.5 * p.container_inner_m, t = 0.03, tf = 0.05, h = 0.5 * p.container_depth_m;
  const double fz = p.container_floor_z_m;
  x << "      <body name=\"robot_container\" pos=\"" << F(p.container_x_m) << " "
    << F(p.container_y_m) << " " << F(fz) << "\">\n"
    << "        <geom type=\"box\" pos=\"0 0 " << F(-0.5 * tf) << "\" size=\"" << F(a + t) << " "
    << F(a + t) << " " << F(0.5 * tf) << "\" " << kCollide << " mass=\"1\"/>\n";
  const double wx[4][6] = {{a + 0.5 * t, 0, h, 0.5 * t, a + t, h},
                           {-a - 0.5 * t, 0, h, 0.5 * t, a + t, h},
                           {0, a + 0.5 * t, h, a, 0.5 * t, h},
                           {0, -a - 0.5 * t, h, a, 0.5 * t, h}};
  for (const auto& w : wx)
    x << "        <geom type=\"box\" pos=\"" << F(w[0]) << " " << F(w[1]) << " " << F(w[2])
      << "\" size=\"" << F(w[3]) << " " << F(w[4]) << " " << F(w[5]) << "\" " << kCollide
      << " mass=\"0.5\" rgba=\"0.3 0.5 0.3 1\"/>\n";
  x << "      </body>\n";
  Arm(x, 'r', -0.22, Hand());
  Arm(x, 'l', 0.22, Rod(p.rod_friction));
  x << "    </body>\n";
  m.worldbody = x.str();

  std::ostringstream s;
  s << "  <default>\n"
    << "    <default class=\"arm\"><joint damping=\"" << F(p.arm_damping)
    << "\" armature=\"0.2\" limited=\"true\"/></default>\n"
    << "    <default class=\"finger\"><joint damping=\"0.02\" armature=\"0.001\" "
       "stiffness=\"0.1\" limited=\"true\"/>"
    << "<geom condim=\"4\" friction=\"" << F(p.finger_friction)
    << " 0.01 0.001\" solref=\"0.004 1\" density=\"1000\" rgba=\"0.8 0.6 0.3 1\"/>"
       "</default>\n"
    << "  </default>\n";
  s << "  <tendon>\n    <fixed name=\"grip\">\n";
  for (const auto& j : RobotNames::FingerJoints())
    s << "      <joint joint=\"" << j << "\" coef=\"1\"/>\n";
  s << "    </fixed>\n  </tendon>\n";
  s << "  <actuator>\n";
  for (const char* j : RobotNames::kBaseJoints)
    s << "    <position name=\"" << j << "\" joint=\"" << j << "\" kp=\"" << F(p.base_kp)
      << "\" forcelimited=\"true\" forcerange=\"" << F(-p.base_force_limit) << " "
      << F(p.base_force_limit) << "\"/>\n";
  for (const char* j : RobotNames::kHeadJoints)
    s << "    <position name=\"" << j << "\" joint=\"" << j
      << "\" kp=\"50\" forcelimited=\"true\" forcerange=\"-20 20\"/>\n";
  for (char side : {'r', 'l'})
    for (const auto& j : RobotNames::ArmJoints(side))
      s << "    <position name=\"" << j << "\" joint=\"" << j << "\" kp=\"" << F(p.arm_kp)
        << "\" forcelimited=\"true\" forcerange=\"" << F(-p.arm_force_limit) << " "
        << F(p.arm_force_limit) << "\"/>\n";
  s << "    <position name=\"grip\" tendon=\"grip\" kp=\"3\" forcelimited=\"true\" forcerange=\""
    << F(-p.grip_force_limit) << " " << F(p.grip_force_limit) << "\"/>\n";
  s << "  </actuator>\n  <sensor>\n";
  for (char side : {'r', 'l'})
    s << "    <force name=\"" << side << "_force\" site=\"" << side << "_ft\"/>\n"
      << "    <torque name=\"" << side << "_torque\" site=\"" << side << "_ft\"/>\n";
  s << "  </sensor>\n";
  m.sections = s.str();
  return m;
}

void AddRobot(WorldSpec* spec, const RobotModelParams& params) {
  const RobotMjcf m = MakeRobotMjcf(params);
  spec->extra_assets += m.assets;
  spec->extra_worldbody += m.worldbody;
  spec->extra_sections += m.sections;
  if (params.finger_gravel_sink_m == 0) return;
  // Explicit pairs replace MuJoCo's own finger-gravel contacts.
  const std::string mu = F(params.finger_friction);
  std::ostringstream c;
  c << "  <contact>\n";
  for (const std::string& g : RobotNames::FingerGeoms())
    c << "    <pair geom1=\"" << kBedGeomName << "\" geom2=\"" << g << "\" condim=\"4\" friction=\""
      << mu << " " << mu << " 0.01 0.001 0.001\" solref=\"0.02 1\" solimp=\"0.01 0.95 "
      << F(params.finger_gravel_sink_m) << " 0.5 2\"/>\n";
  c << "  </contact>\n";
  spec->extra_sections += c.str();
}

}  // namespace pushgrasp::sim
