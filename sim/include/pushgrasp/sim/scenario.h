#pragma once
// Scenarios as data: what is in the bed and how it got there. A scenario is a YAML file (see
// config/scenarios/*.yaml) or a built-in preset of the same name; every value has a default here.
//
//   type: pile                 # pile | scatter | boulder | single | vpg | field
//   seed: 1
//   settle_time_s: 1.5
//   stones: {count: 5, min_size_m: 0.03, max_size_m: 0.08, density_kg_m3: 2600, num_scanned: 1}
//   pile: {box_inner_m: 0.12, box_height_m: 0.3, offset_m: [0, 0], hold_s: 0.6, lift_s: 0.5,
//          lift_height_m: 0.3}
//   scatter: {min_gap_m: 0.04, margin_m: 0.06}
//   boulder: {side: near, size_m: 0.2, offset_m: [0.0, 0.12], gap_m: 0.01, sink_m: 0.03}
//   vpg: {file: test-10-obj-00.txt, mesh_dir: ../blocks}
//   field: {length_m: 2.4, depth_m: 1.2, start_offset_m: 0.3, stone_depth_m: 0.55, piles: 2,
//           pile_stones: 3, pile_radius_m: 0.06, boulders: 2, beside_boulder: 1,
//           boulder_size_m: 0.2, boulder_gap_m: 0.01, boulder_sink_m: 0.03}
//
// Unknown keys, wrong types and out-of-range values are ScenarioError naming the file and key.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/sim/mesh.h"
#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {

/// A scenario file or value is malformed; the message names the file and the key (or line).
class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class ScenarioType { kPile, kScatter, kBoulder, kSingle, kVpg, kField };
/// Where the stone lies relative to the boulder, seen from the robot: nearer the robot, farther
/// away, or beyond the boulder on the line from the workspace centre through the boulder (so the
/// boulder blocks a push toward the centre).
enum class BoulderSide { kNear, kFar, kLine };

struct StoneSetParams {
  int count = 5;             ///< number of stones, in [0, 50] (single: 1)
  double min_size_m = 0.03;  ///< longest extent drawn in [min_size_m, max_size_m], > 0
  double max_size_m = 0.08;
  double density_kg_m3 = 2600.0;  ///< granite-like, > 0
  /// How many of the stones take the scanned shape (stone_0.ply of the augmented-stacking data,
  /// scaled to their size, random orientation), the first ones; in [0, count].
  int num_scanned = 1;
  RandomStoneParams shape;  ///< random convex-hull stones
  bool operator==(const StoneSetParams&) const = default;
};

/// The paper's pouring: stones dropped into an upturned box resting on the gravel, which is then
/// lifted away so the pile slumps and some stones roll off.
struct PileParams {
  double box_inner_m = 0.12;                  ///< inner side of the square box, > stones.max_size_m
  double box_height_m = 0.3;                  ///< > 0
  std::vector<double> offset_m = {0.0, 0.0};  ///< box centre relative to the bed centre (x, y)
  double hold_s = 0.6;                        ///< time before lifting, >= 0
  double lift_s = 0.5;                        ///< duration of the lift, > 0
  double lift_height_m = 0.3;                 ///< > 0; the box is then parked out of sight
  bool operator==(const PileParams&) const = default;
};

struct ScatterParams {
  double min_gap_m = 0.04;  ///< clearance between stone bounding spheres, >= 0
  double margin_m = 0.06;   ///< clearance from the walls, >= 0
  bool operator==(const ScatterParams&) const = default;
};

struct BoulderParams {
  BoulderSide side = BoulderSide::kNear;
  double size_m = 0.2;                         ///< boulder longest extent, > stones.max_size_m
  std::vector<double> offset_m = {0.0, 0.12};  ///< boulder centre relative to the bed centre
  double gap_m = 0.01;   ///< clearance between boulder and stone footprints, >= 0
  double sink_m = 0.03;  ///< how deep the (static) boulder sits in the gravel, >= 0
  bool operator==(const BoulderParams&) const = default;
};

/// A VPG test case (Zeng et al.): one object a line, `mesh r g b x y z rx ry rz`, positions in the
/// upstream world, Euler angles in V-REP's convention R = Rx(rx) Ry(ry) Rz(rz).
struct VpgParams {
  std::string file;      ///< test-case file (relative paths: relative to the scenario file)
  std::string mesh_dir;  ///< folder of the OBJ meshes; empty: <file's folder>/../blocks
  bool operator==(const VpgParams&) const = default;
};

/// A site larger than one view (issue 19): a long gravel bed beside which the robot drives, the
/// robot starting at its right end (the bed reaches start_offset_m to the robot's right, -y, and
/// the rest of length_m to its left). Stones: `piles` small piles of pile_stones each, poured from
/// just above the gravel within pile_radius_m of a centre (no box: they slump and roll), one
/// stone beside each of the first beside_boulder boulders, the rest scattered (scatter.min_gap_m,
/// scatter.margin_m). Stones and boulders lie within stone_depth_m of the near wall: the part of
/// the bed the arm reaches from the strip the base drives on (the far part is only seen).
/// The field sets the world's bed (BuildScenarioWorld): near inner edge where the default bed's
/// is, inner size depth_m (x) by length_m (y).
struct FieldParams {
  double length_m = 2.4;         ///< bed inner size along the drive (y), in [0.6, 6]
  double depth_m = 1.2;          ///< bed inner size away from the robot (x), in [0.3, 2]
  double start_offset_m = 0.3;   ///< bed extent to the robot's right of its start, [0, length_m]
  double stone_depth_m = 0.55;   ///< stones lie within this of the near wall, (0, depth_m]
  int piles = 2;                 ///< small poured piles, in [0, 3]
  int pile_stones = 3;           ///< stones per pile, in [2, 10]
  double pile_radius_m = 0.06;   ///< a pile is poured within this of its centre, > 0
  int boulders = 2;              ///< in [0, 2]
  int beside_boulder = 1;        ///< stones laid beside a boulder (one each), [0, boulders]
  double boulder_size_m = 0.2;   ///< longest extent, > stones.max_size_m
  double boulder_gap_m = 0.01;   ///< clearance between boulder and the stone beside it, >= 0
  double boulder_sink_m = 0.03;  ///< depth in the gravel, [0, boulder_size_m / 2)
  bool operator==(const FieldParams&) const = default;
};

/// The longest simulated time a scenario's phases may take (settle_time_s, max_settle_time_s,
/// pile.hold_s, pile.lift_s), in seconds: a minute of physics is minutes of wall time.
inline constexpr double kMaxScenarioTimeS = 60.0;

struct ScenarioParams {
  std::string name = "pile";
  ScenarioType type = ScenarioType::kPile;
  std::uint64_t seed = 1;
  double settle_time_s = 1.5;      ///< simulated after the scripted phase, (0, kMaxScenarioTimeS]
  double max_settle_time_s = 4.0;  ///< settle until at rest, at most this long, >= settle_time_s
  double rest_speed_mps = 0.005;   ///< at rest: every stone slower than this, > 0
  StoneSetParams stones;
  PileParams pile;
  ScatterParams scatter;
  BoulderParams boulder;
  VpgParams vpg;
  FieldParams field;

  /// Throws ScenarioError naming the field; checks sizes against the world (stones that do not fit
  /// the box or the bed).
  void Validate(const WorldParams& world = {}) const;
  bool operator==(const ScenarioParams&) const = default;
};

/// Built-in scenarios: pile (default, the paper's E1: 5 stones), scatter, single, boulder
/// (= boulder_near), boulder_near, boulder_far, boulder_line, field (12 stones on 2.4 m x 1.2 m).
/// Throws ScenarioError for others.
ScenarioParams ScenarioPreset(const std::string& name);
std::vector<std::string> ScenarioPresetNames();

/// Parses scenario YAML; keys left out keep their defaults (the preset named by `type` is NOT
/// applied: defaults are those of ScenarioParams). `base_dir` resolves relative vpg.file paths.
ScenarioParams ParseScenario(const std::string& yaml_text, const std::string& source_name,
                             const std::filesystem::path& base_dir = {});
/// Reads a scenario file of at most kMaxTextFileBytes (text_file.h); ScenarioError otherwise.
ScenarioParams LoadScenarioFile(const std::filesystem::path& path);
/// Every value of the scenario as YAML that ParseScenario reads back to the same params (vpg paths
/// as given; make them absolute first if the text is stored elsewhere).
std::string ScenarioToYaml(const ScenarioParams& params);
/// NAME (a preset), FILE (.yaml/.yml) or vpg:FILE (a VPG test case with default settings).
ScenarioParams ResolveScenario(const std::string& name_or_file);

std::string ToString(ScenarioType type);
std::string ToString(BoulderSide side);

/// What building a scenario did beyond the params: objects dropped (VPG), notes.
struct ScenarioReport {
  std::vector<std::string> dropped;  ///< one line per dropped object, with the reason
  int draw = 0;  ///< the random draw of stones that fit (0: the seed's own; see kScenarioDraws)
};

/// Random draws of stones BuildScenarioWorld tries before it calls the parameters impossible.
inline constexpr int kScenarioDraws = 32;

/// The world a scenario is built in: `world` itself, except that a field scenario sets the bed's
/// size and centre (FieldParams).
WorldParams ScenarioWorld(const ScenarioParams& params, const WorldParams& world = {});

/// The world of a scenario (in ScenarioWorld(params, world)), before any simulation: bed, stones at
/// their initial poses, boulder, pour box. Deterministic in (params, world). When the seed's draw
/// of stones does not fit (the pour box, the bed, the boulder's side), draws again from streams
/// derived from the seed. Throws ScenarioError (bad params, stones that fit in no draw, malformed
/// VPG files).
WorldSpec BuildScenarioWorld(const ScenarioParams& params, const WorldParams& world = {},
                             ScenarioReport* report = nullptr);

/// Vertices of the scanned stone (augmented_stacking/stone_0.ply, built into the library), or of
/// the PLY file named by the environment variable PUSHGRASP_STONE_PLY when it is set. Throws
/// std::runtime_error naming that file when it cannot be read.
Vertices ScannedStoneVertices();

}  // namespace pushgrasp::sim
