#pragma once
// The simulated world: a gravel bed (seeded heightfield) in a walled box on a table in front of the
// robot, stones, boulders, an optional pouring box, and the sample container.
//
// World frame W (SI units): origin on the floor below the centre of the robot's base, z up, x
// forward (the robot stands at the origin facing +x), y to the robot's left. Default layout:
//
//   bed (workspace)   inner 0.6 m (x) x 0.8 m (y), centre (0.75, 0), mean gravel top z = 0.75 m
//   box walls         2 cm thick, 6 cm above the mean gravel top
//   container         open bin, inner 0.2 x 0.2 x 0.12 m, floor centre (0.25, -0.6, 0.75)
//   head camera       at (0.1, 0, 1.6) looking at the bed centre (HeadCameraPose)
//
// The workspace is the bed's inner area. Physics follows docs/notes on MuJoCo 2.2.2: 2 ms step,
// elliptic cones, Newton solver, impratio 10, condim 4, 5 mm heightfield cells, no multisampling.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pushgrasp/sim/mesh.h"

struct mjModel_;
struct mjData_;

namespace pushgrasp::sim {

/// The gravel bed: a heightfield of pebbles filling the inner area of a walled box.
struct BedParams {
  double center_x_m = 0.75;  ///< bed centre in W
  double center_y_m = 0.0;
  double length_m = 0.6;        ///< inner size along x, > 0
  double width_m = 0.8;         ///< inner size along y, > 0
  double surface_z_m = 0.75;    ///< mean height of the gravel top in W, > 0
  double cell_m = 0.005;        ///< heightfield cell; 5 mm (smaller cells overflow MuJoCo's
                                ///< 50 contacts per pair, larger ones lose the pebbles)
  double pebble_min_m = 0.005;  ///< pebble diameters drawn in [pebble_min_m, pebble_max_m]
  double pebble_max_m = 0.015;
  double pebble_flatness = 0.6;    ///< pebble cap height / pebble radius, in (0, 1.5]
  double pebble_jitter_m = 0.006;  ///< random height offset of each pebble, >= 0
  double pebble_coverage = 3.0;    ///< pebble footprint area / bed area (layers), > 0
  double wall_height_m = 0.06;     ///< wall top above surface_z_m, > 0
  double wall_thickness_m = 0.02;  ///< > 0
  /// Sliding friction of the gravel and the walls, > 0. The gravel's contacts take its value
  /// whatever touches it (the bed geom has contact priority 1). 0.5, not a rock's 0.6-0.8: on the
  /// rigid heightfield a pushed stone cannot plough the pebbles aside, and at 0.8 it jammed against
  /// them (lone 5 cm stones took 80-120 N to push; 5-25 N at 0.5).
  double friction = 0.5;
  void Validate() const;
};

/// The sample container: an open static bin. Stones inside it count as collected.
struct ContainerParams {
  double center_x_m = 0.25;  ///< floor centre in W
  double center_y_m = -0.6;
  double floor_z_m = 0.75;
  double inner_x_m = 0.2;  ///< inner size, > 0
  double inner_y_m = 0.2;
  double inner_z_m = 0.12;
  void Validate() const;
};

/// Solver settings (MJCF <option>); defaults are the measured ones of the 2.2.2 notes.
struct PhysicsParams {
  double timestep_s = 0.002;    ///< > 0
  double impratio = 10.0;       ///< elliptic-cone impedance ratio, >= 1
  int iterations = 50;          ///< Newton iterations, >= 1
  double stone_friction = 0.8;  ///< sliding friction of stones; torsion 0.01, rolling 0.001
  /// Contact time constant of stone contacts (solref[0], s); >= 2 * timestep_s.
  double stone_solref_s = 0.01;
  void Validate() const;
};

/// Resting stones sleep: a stone slower than the speeds below for rest_s, with no moving geom
/// near, is frozen in place and leaves the collision (its contacts are the bulk of the solver's
/// work); it wakes as soon as a moving geom's bounding sphere (the robot's, the pour box's, a
/// moving stone's) comes within wake_margin_m of its own. MuJoCo 2.2.2 has no sleeping.
struct SleepParams {
  bool enabled = false;      ///< off by default; `pushgrasp run` turns it on (its --no-sleep: off)
  double speed_mps = 0.001;  ///< resting below this linear speed, > 0
  double angular_speed_rps = 0.02;  ///< and below this angular speed, > 0
  double rest_s = 0.5;              ///< resting this long (simulated) before sleeping, > 0
  double wake_margin_m = 0.03;      ///< gap between bounding spheres that wakes a stone, > 0
  void Validate() const;
};

struct WorldParams {
  BedParams bed;
  ContainerParams container;
  PhysicsParams physics;
  SleepParams sleep;
  void Validate() const;
};

/// The default head-camera pose: at (0.1, 0, 1.6) m looking at the bed centre, image x to the
/// robot's right. Optical frame convention of core/types.h (z forward, y down).
Eigen::Isometry3d HeadCameraPose(const WorldParams& world = {});
/// Camera pose at `eye` looking at `target`, image x horizontal (camera roll 0); for a vertical
/// view image x is z_C x x_W (looking down: the robot's right, -y). Throws std::invalid_argument
/// when eye == target or either is not finite.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// A heightfield: heights in metres above the bed's lowest point z0_m, row-major, row r at
/// y = center_y - width/2 + r * cell, column c at x = center_x - length/2 + c * cell.
struct Heightfield {
  int rows = 0;
  int cols = 0;
  double z0_m = 0.0;
  std::vector<float> heights_m;

  /// Gravel top at (x, y) in W by bilinear interpolation (clamped to the bed).
  double HeightAt(const BedParams& bed, double x, double y) const;
  double MaxHeight() const;
};

/// Seeded pebble relief: union of random ellipsoidal pebble caps.
Heightfield MakeGravelBed(const BedParams& bed, std::uint64_t seed);

/// What a stone (or any free body) is.
struct BodySpec {
  std::string name;
  Vertices vertices;  ///< hull points in the body frame, metres
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< initial pose
  double density_kg_m3 = 2600.0;
};

/// An upturned box (four walls and a top, open at the bottom) standing on the gravel, moved by a
/// mocap body: held for hold_s, lifted by lift_height_m over lift_s, then parked out of sight.
struct PourBoxSpec {
  Eigen::Vector2d center_xy = {0.75, 0.0};
  double inner_m = 0.16;  ///< inner side
  double height_m = 0.3;
  double bottom_z_m = 0.75;
  double hold_s = 0.6;
  double lift_s = 0.5;
  double lift_height_m = 0.3;
};

struct WorldSpec {
  WorldParams params;
  Heightfield bed;
  std::vector<BodySpec> stones;
  /// Static (immovable) boulders; density unused. Their geoms and bodies take their names (the
  /// first is "boulder").
  std::vector<BodySpec> boulders;
  std::optional<PourBoxSpec> pour_box;
  /// MJCF fragments spliced in verbatim (the robot issue adds its model here): inside <asset>,
  /// inside <worldbody>, and top-level sections after </worldbody> (<actuator>, <sensor>,
  /// <tendon>, <equality>, <contact>). Their geoms are labelled kLabelOther.
  std::string extra_assets;
  std::string extra_worldbody;
  std::string extra_sections;
};

/// MJCF text of the world (heightfield values are filled after loading, see LoadWorld).
std::string WorldToMjcf(const WorldSpec& spec);

struct ModelDeleter {
  void operator()(mjModel_* m) const;
};
struct DataDeleter {
  void operator()(mjData_* d) const;
};
using ModelPtr = std::unique_ptr<mjModel_, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData_, DataDeleter>;

/// Compiles the world (MJCF through an in-memory VFS) and fills the heightfield. Throws
/// std::runtime_error with MuJoCo's message when compilation fails.
ModelPtr LoadWorld(const WorldSpec& spec);
/// Compiles arbitrary MJCF text (tests, probes). Throws std::runtime_error with MuJoCo's message.
ModelPtr LoadMjcf(const std::string& xml);

/// Name of the gravel bed's heightfield geom.
inline constexpr const char* kBedGeomName = "bed";

/// Geom groups: the renderer and the labels use them. Everything is in group 0 except the pour box.
inline constexpr int kHiddenGeomGroup = 3;

}  // namespace pushgrasp::sim
