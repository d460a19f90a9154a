#include "pushgrasp/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"
#include "pushgrasp/sim/vpg.h"
#include "scanned_stone_ply.h"
#include "yaml_reader.h"

namespace pushgrasp::sim {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw ScenarioError(field + ": " + what);
}

bool IsPair(const std::vector<double>& v) {
  return v.size() == 2 && std::isfinite(v[0]) && std::isfinite(v[1]);
}

// ---- YAML reading -------------------------------------------------------------------------

using Reader = YamlReader<ScenarioError>;

ScenarioType ParseType(const Reader& r, const std::string& s) {
  if (s == "pile") return ScenarioType::kPile;
  if (s == "scatter") return ScenarioType::kScatter;
  if (s == "boulder") return ScenarioType::kBoulder;
  if (s == "single") return ScenarioType::kSingle;
  if (s == "vpg") return ScenarioType::kVpg;
  if (s == "field") return ScenarioType::kField;
  r.Fail("type", "unknown scenario type '" + s + "' (pile, scatter, boulder, single, vpg, field)");
}

BoulderSide ParseSide(const Reader& r, const std::string& s) {
  if (s == "near") return BoulderSide::kNear;
  if (s == "far") return BoulderSide::kFar;
  if (s == "line") return BoulderSide::kLine;
  r.Fail("boulder.side", "unknown side '" + s + "' (near, far, line)");
}

// ---- placement ------------------------------------------------------------------------------

Eigen::Matrix3d RandomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix3d RandomYaw(Rng& rng) {
  return Eigen::AngleAxisd(rng.Uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()).matrix();
}

double SupportHeight(const WorldParams& w, const Heightfield& bed, const Eigen::Vector2d& xy,
                     double radius) {
  double h = bed.z0_m;
  for (double dx = -radius; dx <= radius + 1e-9; dx += w.bed.cell_m)
    for (double dy = -radius; dy <= radius + 1e-9; dy += w.bed.cell_m)
      if (dx * dx + dy * dy <= radius * radius)
        h = std::max(h, bed.HeightAt(w.bed, xy.x() + dx, xy.y() + dy));
  return h;
}

// Puts the body's lowest vertex `clearance` above the gravel at xy.
void RestOnBed(const WorldParams& w, const Heightfield& bed, const Eigen::Vector2d& xy,
               double clearance, BodySpec* b) {
  double lowest = 0;
  for (const auto& v : b->vertices) lowest = std::min(lowest, (b->X_WB.linear() * v).z());
  const double support = SupportHeight(w, bed, xy, Radius(b->vertices));
  b->X_WB.translation() = Eigen::Vector3d(xy.x(), xy.y(), support - lowest + clearance);
}

struct Disc {
  Eigen::Vector2d xy;
  double r;
};

bool Free(const std::vector<Disc>& placed, const Eigen::Vector2d& xy, double r, double gap) {
  for (const Disc& d : placed)
    if ((d.xy - xy).norm() < d.r + r + gap) return false;
  return true;
}

}  // namespace

std::string ToString(ScenarioType type) {
  switch (type) {
    case ScenarioType::kPile:
      return "pile";
    case ScenarioType::kScatter:
      return "scatter";
    case ScenarioType::kBoulder:
      return "boulder";
    case ScenarioType::kSingle:
      return "single";
    case ScenarioType::kVpg:
      return "vpg";
    case ScenarioType::kField:
      return "field";
  }
  return "?";
}

std::string ToString(BoulderSide side) {
  switch (side) {
    case BoulderSide::kNear:
      return "near";
    case BoulderSide::kFar:
      return "far";
    case BoulderSide::kLine:
      return "line";
  }
  return "?";
}

WorldParams ScenarioWorld(const ScenarioParams& params, const WorldParams& world) {
  WorldParams w = world;
  if (params.type != ScenarioType::kField) return w;
  const FieldParams& f = params.field;
  const double near_x = world.bed.center_x_m - 0.5 * world.bed.length_m;
  w.bed.length_m = f.depth_m;
  w.bed.width_m = f.length_m;
  w.bed.center_x_m = near_x + 0.5 * f.depth_m;
  w.bed.center_y_m = 0.5 * f.length_m - f.start_offset_m;
  return w;
}

void ScenarioParams::Validate(const WorldParams& base_world) const {
  const StoneSetParams& s = stones;
  if (type == ScenarioType::kField) {
    const FieldParams& f = field;
    Require(std::isfinite(f.length_m) && f.length_m >= 0.6 && f.length_m <= 6.0, "field.length_m",
            "must be in [0.6, 6] m");
    Require(std::isfinite(f.depth_m) && f.depth_m >= 0.3 && f.depth_m <= 2.0, "field.depth_m",
            "must be in [0.3, 2] m");
    Require(f.start_offset_m >= 0 && f.start_offset_m <= f.length_m, "field.start_offset_m",
            "must be in [0, field.length_m]");
    Require(f.stone_depth_m > 0 && f.stone_depth_m <= f.depth_m, "field.stone_depth_m",
            "must be in (0, field.depth_m]");
    Require(f.piles >= 0 && f.piles <= 3, "field.piles", "must be in [0, 3]");
    Require(f.pile_stones >= 2 && f.pile_stones <= 10, "field.pile_stones", "must be in [2, 10]");
    Require(f.pile_radius_m > 0 && f.pile_radius_m < 0.5 * f.stone_depth_m, "field.pile_radius_m",
            "must be in (0, field.stone_depth_m / 2)");
    Require(f.boulders >= 0 && f.boulders <= 2, "field.boulders", "must be in [0, 2]");
    Require(f.beside_boulder >= 0 && f.beside_boulder <= f.boulders, "field.beside_boulder",
            "must be in [0, field.boulders]");
    if (f.boulders > 0) {
      Require(f.boulder_size_m > s.max_size_m && f.boulder_size_m < f.stone_depth_m,
              "field.boulder_size_m", "must be > stones.max_size_m and < field.stone_depth_m");
      Require(f.boulder_gap_m >= 0, "field.boulder_gap_m", "must be >= 0");
      Require(f.boulder_sink_m >= 0 && f.boulder_sink_m < 0.5 * f.boulder_size_m,
              "field.boulder_sink_m", "must be in [0, field.boulder_size_m / 2)");
    }
    Require(f.piles * f.pile_stones + f.beside_boulder <= s.count, "stones.count",
            "must be >= field.piles * field.pile_stones + field.beside_boulder (" +
                std::to_string(f.piles * f.pile_stones + f.beside_boulder) + ")");
  }
  const WorldParams world = ScenarioWorld(*this, base_world);
  Require(s.count >= 0 && s.count <= 50, "stones.count",
          "must be in [0, 50], got " + std::to_string(s.count));
  if (type == ScenarioType::kSingle)
    Require(s.count == 1, "stones.count", "must be 1 for a single scenario");
  if (type == ScenarioType::kBoulder)
    Require(s.count >= 1, "stones.count", "must be >= 1 for a boulder scenario");
  Require(s.min_size_m > 0, "stones.min_size_m", "must be > 0");
  Require(s.max_size_m >= s.min_size_m, "stones.max_size_m", "must be >= stones.min_size_m");
  const double bed_min = std::min(world.bed.length_m, world.bed.width_m);
  Require(s.max_size_m <= 0.5 * bed_min, "stones.max_size_m",
          "stones larger than half the bed (" + std::to_string(0.5 * bed_min) + " m) do not fit");
  Require(s.density_kg_m3 > 0, "stones.density_kg_m3", "must be > 0");
  Require(s.num_scanned >= 0 && s.num_scanned <= s.count, "stones.num_scanned",
          "must be in [0, stones.count]");
  try {
    s.shape.Validate();
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("stones.") + e.what());
  }
  const std::string max_time = std::to_string(static_cast<int>(kMaxScenarioTimeS));
  Require(settle_time_s > 0 && settle_time_s <= kMaxScenarioTimeS, "settle_time_s",
          "must be in (0, " + max_time + "] s");
  Require(max_settle_time_s >= settle_time_s && max_settle_time_s <= kMaxScenarioTimeS,
          "max_settle_time_s", "must be in [settle_time_s, " + max_time + "] s");
  Require(rest_speed_mps > 0, "rest_speed_mps", "must be > 0");

  // Sizes are checked against the parts of the scenario that its type uses.
  if (type == ScenarioType::kPile) {
    Require(pile.box_inner_m > s.max_size_m, "pile.box_inner_m",
            "stones.max_size_m (" + std::to_string(s.max_size_m) +
                " m) is larger than the pour box (" + std::to_string(pile.box_inner_m) + " m)");
    Require(pile.box_inner_m + 0.02 < bed_min, "pile.box_inner_m", "the pour box must fit the bed");
    Require(pile.box_height_m > s.max_size_m, "pile.box_height_m", "must be > stones.max_size_m");
    Require(IsPair(pile.offset_m), "pile.offset_m", "must be two finite numbers [x, y]");
    Require(pile.hold_s >= 0 && pile.hold_s <= kMaxScenarioTimeS, "pile.hold_s",
            "must be in [0, " + max_time + "] s");
    Require(pile.lift_s > 0 && pile.lift_s <= kMaxScenarioTimeS, "pile.lift_s",
            "must be in (0, " + max_time + "] s");
    Require(pile.lift_height_m > 0, "pile.lift_height_m", "must be > 0");
  }
  Require(scatter.min_gap_m >= 0, "scatter.min_gap_m", "must be >= 0");
  Require(scatter.margin_m >= 0 && 2 * scatter.margin_m + s.max_size_m < bed_min,
          "scatter.margin_m", "must be >= 0 and leave room for a stone");
  if (type == ScenarioType::kField)
    Require(scatter.margin_m + s.max_size_m < field.stone_depth_m, "scatter.margin_m",
            "must leave room for a stone within field.stone_depth_m");

  if (type == ScenarioType::kBoulder) {
    Require(boulder.size_m > s.max_size_m, "boulder.size_m", "must be > stones.max_size_m");
    Require(boulder.size_m < 0.5 * bed_min, "boulder.size_m", "must be < half the bed");
    Require(IsPair(boulder.offset_m), "boulder.offset_m", "must be two finite numbers [x, y]");
    if (boulder.side == BoulderSide::kLine)
      Require(std::hypot(boulder.offset_m[0], boulder.offset_m[1]) > 1e-3, "boulder.offset_m",
              "must be off the workspace centre for side: line");
    Require(boulder.gap_m >= 0, "boulder.gap_m", "must be >= 0");
    Require(boulder.sink_m >= 0 && boulder.sink_m < 0.5 * boulder.size_m, "boulder.sink_m",
            "must be in [0, boulder.size_m / 2)");
  }
  if (type == ScenarioType::kVpg) Require(!vpg.file.empty(), "vpg.file", "is required");
}

std::vector<std::string> ScenarioPresetNames() {
  return {"pile",         "scatter",     "single",       "boulder",
          "boulder_near", "boulder_far", "boulder_line", "field"};
}

ScenarioParams ScenarioPreset(const std::string& name) {
  ScenarioParams p;
  p.name = name;
  if (name == "pile") {
    p.type = ScenarioType::kPile;
  } else if (name == "scatter") {
    p.type = ScenarioType::kScatter;
    p.stones.count = 8;
    p.settle_time_s = 1.0;
  } else if (name == "single") {
    p.type = ScenarioType::kSingle;
    p.stones.count = 1;
    p.settle_time_s = 1.0;
  } else if (name == "boulder" || name == "boulder_near" || name == "boulder_far" ||
             name == "boulder_line") {
    p.type = ScenarioType::kBoulder;
    p.stones.count = 1;
    p.settle_time_s = 1.0;
    p.boulder.side = name == "boulder_far"    ? BoulderSide::kFar
                     : name == "boulder_line" ? BoulderSide::kLine
                                              : BoulderSide::kNear;
    // The paper's near case: the stone is seen and its push toward the centre clears the boulder.
    // With the boulder at (0, 0.12) that line passed 9 cm from the boulder's centre (10 cm
    // radius), so "near" was partly the line case; at (0.12, 0.12) it passes 13 cm away.
    if (p.boulder.side == BoulderSide::kNear) p.boulder.offset_m = {0.12, 0.12};
  } else if (name == "field") {
    p.type = ScenarioType::kField;
    p.stones.count = 12;
  } else {
    std::string list;
    for (const auto& n : ScenarioPresetNames()) list += (list.empty() ? "" : ", ") + n;
    throw ScenarioError("unknown scenario '" + name + "' (presets: " + list +
                        "; or a .yaml file, or vpg:FILE)");
  }
  return p;
}

ScenarioParams ParseScenario(const std::string& yaml_text, const std::string& source_name,
                             const std::filesystem::path& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source_name + ": YAML syntax error at line " +
                        std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  ScenarioParams p;
  if (!root || root.IsNull()) return p;
  const Reader r(root, "", source_name);
  r.Keys({"name", "type", "seed", "settle_time_s", "max_settle_time_s", "rest_speed_mps", "stones",
          "pile", "scatter", "boulder", "vpg", "field"});
  r.Get("name", &p.name);
  if (r.Has("type")) {
    std::string t;
    r.Get("type", &t);
    p.type = ParseType(r, t);
  }
  r.Get("seed", &p.seed);
  r.Get("settle_time_s", &p.settle_time_s);
  r.Get("max_settle_time_s", &p.max_settle_time_s);
  r.Get("rest_speed_mps", &p.rest_speed_mps);
  if (r.Has("stones")) {
    const Reader s = r.Child("stones");
    s.Keys({"count", "min_size_m", "max_size_m", "density_kg_m3", "num_scanned", "shape"});
    s.Get("count", &p.stones.count);
    s.Get("min_size_m", &p.stones.min_size_m);
    s.Get("max_size_m", &p.stones.max_size_m);
    s.Get("density_kg_m3", &p.stones.density_kg_m3);
    s.Get("num_scanned", &p.stones.num_scanned);
    if (s.Has("shape")) {
      const Reader h = s.Child("shape");
      h.Keys({"num_points", "min_ratio", "flatness", "jitter"});
      h.Get("num_points", &p.stones.shape.num_points);
      h.Get("min_ratio", &p.stones.shape.min_ratio);
      h.Get("flatness", &p.stones.shape.flatness);
      h.Get("jitter", &p.stones.shape.jitter);
    }
  }
  if (r.Has("pile")) {
    const Reader s = r.Child("pile");
    s.Keys({"box_inner_m", "box_height_m", "offset_m", "hold_s", "lift_s", "lift_height_m"});
    s.Get("box_inner_m", &p.pile.box_inner_m);
    s.Get("box_height_m", &p.pile.box_height_m);
    s.Get("offset_m", &p.pile.offset_m);
    s.Get("hold_s", &p.pile.hold_s);
    s.Get("lift_s", &p.pile.lift_s);
    s.Get("lift_height_m", &p.pile.lift_height_m);
  }
  if (r.Has("scatter")) {
    const Reader s = r.Child("scatter");
    s.Keys({"min_gap_m", "margin_m"});
    s.Get("min_gap_m", &p.scatter.min_gap_m);
    s.Get("margin_m", &p.scatter.margin_m);
  }
  if (r.Has("boulder")) {
    const Reader s = r.Child("boulder");
    s.Keys({"side", "size_m", "offset_m", "gap_m", "sink_m"});
    if (s.Has("side")) {
      std::string side;
      s.Get("side", &side);
      p.boulder.side = ParseSide(r, side);
    }
    s.Get("size_m", &p.boulder.size_m);
    s.Get("offset_m", &p.boulder.offset_m);
    s.Get("gap_m", &p.boulder.gap_m);
    s.Get("sink_m", &p.boulder.sink_m);
  }
  if (r.Has("field")) {
    const Reader s = r.Child("field");
    s.Keys({"length_m", "depth_m", "start_offset_m", "stone_depth_m", "piles", "pile_stones",
            "pile_radius_m", "boulders", "beside_boulder", "boulder_size_m", "boulder_gap_m",
            "boulder_sink_m"});
    FieldParams& f = p.field;
    s.Get("length_m", &f.length_m);
    s.Get("depth_m", &f.depth_m);
    s.Get("start_offset_m", &f.start_offset_m);
    s.Get("stone_depth_m", &f.stone_depth_m);
    s.Get("piles", &f.piles);
    s.Get("pile_stones", &f.pile_stones);
    s.Get("pile_radius_m", &f.pile_radius_m);
    s.Get("boulders", &f.boulders);
    s.Get("beside_boulder", &f.beside_boulder);
    s.Get("boulder_size_m", &f.boulder_size_m);
    s.Get("boulder_gap_m", &f.boulder_gap_m);
    s.Get("boulder_sink_m", &f.boulder_sink_m);
  }
  if (r.Has("vpg")) {
    const Reader s = r.Child("vpg");
    s.Keys({"file", "mesh_dir"});
    s.Get("file", &p.vpg.file);
    s.Get("mesh_dir", &p.vpg.mesh_dir);
    auto resolve = [&](std::string* f) {
      if (!f->empty() && std::filesystem::path(*f).is_relative() && !base_dir.empty())
        *f = (base_dir / *f).lexically_normal().string();
    };
    resolve(&p.vpg.file);
    resolve(&p.vpg.mesh_dir);
  }
  try {
    p.Validate();
  } catch (const ScenarioError& e) {
    throw ScenarioError(source_name + ": " + e.what());
  }
  return p;
}

ScenarioParams LoadScenarioFile(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const IoError& e) {
    throw ScenarioError(std::string("cannot open the scenario file: ") + e.what());
  }
  return ParseScenario(text, path.string(), path.parent_path());
}

std::string ScenarioToYaml(const ScenarioParams& p) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  auto pair = [&](const std::vector<double>& v) {
    y << YAML::Flow << YAML::BeginSeq;
    for (double x : v) y << x;
    y << YAML::EndSeq;
  };
  y << YAML::BeginMap;
  y << YAML::Key << "name" << YAML::Value << p.name;
  y << YAML::Key << "type" << YAML::Value << ToString(p.type);
  y << YAML::Key << "seed" << YAML::Value << p.seed;
  y << YAML::Key << "settle_time_s" << YAML::Value << p.settle_time_s;
  y << YAML::Key << "max_settle_time_s" << YAML::Value << p.max_settle_time_s;
  y << YAML::Key << "rest_speed_mps" << YAML::Value << p.rest_speed_mps;
  const StoneSetParams& st = p.stones;
  y << YAML::Key << "stones" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "count" << YAML::Value << st.count;
  y << YAML::Key << "min_size_m" << YAML::Value << st.min_size_m;
  y << YAML::Key << "max_size_m" << YAML::Value << st.max_size_m;
  y << YAML::Key << "density_kg_m3" << YAML::Value << st.density_kg_m3;
  y << YAML::Key << "num_scanned" << YAML::Value << st.num_scanned;
  y << YAML::Key << "shape" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "num_points" << YAML::Value << st.shape.num_points;
  y << YAML::Key << "min_ratio" << YAML::Value << st.shape.min_ratio;
  y << YAML::Key << "flatness" << YAML::Value << st.shape.flatness;
  y << YAML::Key << "jitter" << YAML::Value << st.shape.jitter;
  y << YAML::EndMap << YAML::EndMap;
  y << YAML::Key << "pile" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "box_inner_m" << YAML::Value << p.pile.box_inner_m;
  y << YAML::Key << "box_height_m" << YAML::Value << p.pile.box_height_m;
  y << YAML::Key << "offset_m" << YAML::Value;
  pair(p.pile.offset_m);
  y << YAML::Key << "hold_s" << YAML::Value << p.pile.hold_s;
  y << YAML::Key << "lift_s" << YAML::Value << p.pile.lift_s;
  y << YAML::Key << "lift_height_m" << YAML::Value << p.pile.lift_height_m;
  y << YAML::EndMap;
  y << YAML::Key << "scatter" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "min_gap_m" << YAML::Value << p.scatter.min_gap_m;
  y << YAML::Key << "margin_m" << YAML::Value << p.scatter.margin_m;
  y << YAML::EndMap;
  y << YAML::Key << "boulder" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "side" << YAML::Value << ToString(p.boulder.side);
  y << YAML::Key << "size_m" << YAML::Value << p.boulder.size_m;
  y << YAML::Key << "offset_m" << YAML::Value;
  pair(p.boulder.offset_m);
  y << YAML::Key << "gap_m" << YAML::Value << p.boulder.gap_m;
  y << YAML::Key << "sink_m" << YAML::Value << p.boulder.sink_m;
  y << YAML::EndMap;
  y << YAML::Key << "vpg" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "file" << YAML::Value << p.vpg.file;
  y << YAML::Key << "mesh_dir" << YAML::Value << p.vpg.mesh_dir;
  y << YAML::EndMap;
  const FieldParams& f = p.field;
  y << YAML::Key << "field" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "length_m" << YAML::Value << f.length_m;
  y << YAML::Key << "depth_m" << YAML::Value << f.depth_m;
  y << YAML::Key << "start_offset_m" << YAML::Value << f.start_offset_m;
  y << YAML::Key << "stone_depth_m" << YAML::Value << f.stone_depth_m;
  y << YAML::Key << "piles" << YAML::Value << f.piles;
  y << YAML::Key << "pile_stones" << YAML::Value << f.pile_stones;
  y << YAML::Key << "pile_radius_m" << YAML::Value << f.pile_radius_m;
  y << YAML::Key << "boulders" << YAML::Value << f.boulders;
  y << YAML::Key << "beside_boulder" << YAML::Value << f.beside_boulder;
  y << YAML::Key << "boulder_size_m" << YAML::Value << f.boulder_size_m;
  y << YAML::Key << "boulder_gap_m" << YAML::Value << f.boulder_gap_m;
  y << YAML::Key << "boulder_sink_m" << YAML::Value << f.boulder_sink_m;
  y << YAML::EndMap;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

ScenarioParams ResolveScenario(const std::string& s) {
  if (s.rfind("vpg:", 0) == 0) {
    ScenarioParams p;
    p.name = "vpg";
    p.type = ScenarioType::kVpg;
    p.vpg.file = s.substr(4);
    p.settle_time_s = 1.0;
    p.Validate();
    return p;
  }
  const std::filesystem::path path(s);
  if (path.extension() == ".yaml" || path.extension() == ".yml" ||
      std::filesystem::is_regular_file(path))
    return LoadScenarioFile(path);
  return ScenarioPreset(s);
}

Vertices ScannedStoneVertices() {
  if (const char* env = std::getenv("PUSHGRASP_STONE_PLY"); env && *env)
    return ReadPlyVertices(env);
  std::istringstream in(std::string(kScannedStonePly, kScannedStonePlySize), std::ios::binary);
  return ReadPlyVertices(in, "the built-in stone_0.ply");
}

namespace {

// A random draw of stones that cannot be placed: BuildScenarioWorld draws again.
struct PlacementFailed {
  std::string what;
};

// A static boulder of the given size, random shape and yaw.
BodySpec MakeBoulder(const std::string& name, double size_m, Rng& rng) {
  BodySpec boulder;
  boulder.name = name;
  RandomStoneParams shape;
  shape.num_points = 40;
  shape.min_ratio = 0.75;
  shape.flatness = 0.9;
  shape.jitter = 0.1;
  boulder.vertices = RandomStone(rng, size_m, shape);
  boulder.X_WB.linear() = RandomYaw(rng);
  return boulder;
}

// The field's layout (FieldParams), its stones already drawn in spec.stones: pile centres first,
// then boulders with a stone beside each of the first beside_boulder, then the scattered stones,
// all in the near band of the bed and clear of each other.
void PlaceField(const ScenarioParams& params, const WorldParams& world, Rng& rng, WorldSpec& spec) {
  const FieldParams& f = params.field;
  const BedParams& bed = world.bed;
  const double margin = params.scatter.margin_m;
  const double near_x = bed.center_x_m - 0.5 * bed.length_m;
  const Eigen::Vector2d lo(near_x + margin, bed.center_y_m - 0.5 * bed.width_m + margin);
  const Eigen::Vector2d hi(near_x + f.stone_depth_m, bed.center_y_m + 0.5 * bed.width_m - margin);
  std::vector<Disc> placed;
  // A free spot for a disc of radius r inside [lo, hi], or PlacementFailed.
  auto spot = [&](double r, double gap, const std::string& what) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
      if (hi.x() - lo.x() < 2 * r || hi.y() - lo.y() < 2 * r) break;
      const Eigen::Vector2d xy(rng.Uniform(lo.x() + r, hi.x() - r),
                               rng.Uniform(lo.y() + r, hi.y() - r));
      if (Free(placed, xy, r, gap)) {
        placed.push_back({xy, r});
        return xy;
      }
    }
    throw PlacementFailed{"cannot place " + what +
                          " in the field's stone band; lower stones.count, field.piles or sizes, "
                          "or raise field.stone_depth_m"};
  };
  std::size_t next = 0;  // the next stone of spec.stones to place
  // Piles: stones stacked as spheres in a column over the centre, lowest first, then dropped.
  for (int k = 0; k < f.piles; ++k) {
    const double reach = f.pile_radius_m + 0.5 * params.stones.max_size_m;
    const Eigen::Vector2d c = spot(reach, params.scatter.min_gap_m, "pile " + std::to_string(k));
    const double floor_z = SupportHeight(world, spec.bed, c, reach);
    struct Ball {
      Eigen::Vector3d c;
      double r;
    };
    std::vector<Ball> balls;
    for (int i = 0; i < f.pile_stones; ++i, ++next) {
      BodySpec& b = spec.stones[next];
      const double r = Radius(b.vertices);
      const double hr = std::min(r, f.pile_radius_m);
      bool ok = false;
      for (double z = floor_z + 0.005 + r; z < floor_z + 0.5 && !ok; z += 0.01) {
        for (int attempt = 0; attempt < 40 && !ok; ++attempt) {
          const double a = rng.Uniform(-M_PI, M_PI),
                       d = (f.pile_radius_m - 0.5 * hr) * std::sqrt(rng.Uniform());
          const Eigen::Vector3d p(c.x() + d * std::cos(a), c.y() + d * std::sin(a), z);
          ok = std::all_of(balls.begin(), balls.end(),
                           [&](const Ball& o) { return (o.c - p).norm() >= o.r + r + 0.002; });
          if (ok) {
            balls.push_back({p, r});
            b.X_WB.translation() = p;
          }
        }
      }
      if (!ok)
        throw PlacementFailed{
            "the stones of a field pile do not stack; raise "
            "field.pile_radius_m or lower field.pile_stones"};
    }
  }
  for (int k = 0; k < f.boulders; ++k) {
    BodySpec boulder =
        MakeBoulder(k == 0 ? "boulder" : "boulder_" + std::to_string(k), f.boulder_size_m, rng);
    const double br = HorizontalRadius(boulder.vertices, boulder.X_WB.linear());
    const bool beside = k < f.beside_boulder;
    // Room for the stone beside it: the boulder's disc grows by a stone and the gap.
    const double stone_r =
        beside ? HorizontalRadius(spec.stones[next].vertices, spec.stones[next].X_WB.linear())
               : 0.0;
    const double room = beside ? 2 * stone_r + f.boulder_gap_m : 0.0;
    const Eigen::Vector2d around =
        spot(br + room, params.scatter.min_gap_m, "boulder " + std::to_string(k));
    // The boulder sits off the centre of its disc, the stone on the other side, at a random
    // bearing.
    const double bearing = rng.Uniform(-M_PI, M_PI);
    const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
    const Eigen::Vector2d bxy = around - 0.5 * room * dir;
    RestOnBed(world, spec.bed, bxy, -f.boulder_sink_m, &boulder);
    if (beside) {
      const Eigen::Vector2d sxy = bxy + (br + f.boulder_gap_m + stone_r) * dir;
      RestOnBed(world, spec.bed, sxy, 0.003, &spec.stones[next]);
      ++next;
    }
    spec.boulders.push_back(std::move(boulder));
  }
  for (; next < spec.stones.size(); ++next) {
    BodySpec& b = spec.stones[next];
    const double r = HorizontalRadius(b.vertices, b.X_WB.linear());
    RestOnBed(world, spec.bed, spot(r, params.scatter.min_gap_m, "a scattered stone"), 0.003, &b);
  }
}

// The stones (and boulder, pour box) of one random draw from rng, added to spec (which holds the
// bed). Throws PlacementFailed when this draw does not fit.
void PlaceStones(const ScenarioParams& params, const WorldParams& world, const Vertices& scanned,
                 Rng& rng, WorldSpec& spec) {
  const Eigen::Vector2d centre(world.bed.center_x_m, world.bed.center_y_m);
  const double hl = 0.5 * world.bed.length_m, hw = 0.5 * world.bed.width_m;
  const bool tumble = params.type == ScenarioType::kPile || params.type == ScenarioType::kField;
  for (int i = 0; i < params.stones.count; ++i) {
    BodySpec b;
    b.name = "stone_" + std::to_string(i);
    b.density_kg_m3 = params.stones.density_kg_m3;
    const double size = rng.Uniform(params.stones.min_size_m, params.stones.max_size_m);
    const bool is_scanned = i < params.stones.num_scanned;
    b.vertices =
        is_scanned ? Normalized(scanned, size) : RandomStone(rng, size, params.stones.shape);
    b.X_WB.linear() = (tumble || is_scanned) ? RandomRotation(rng) : RandomYaw(rng);
    spec.stones.push_back(std::move(b));
  }

  std::vector<Disc> placed;
  auto scatter_stone = [&](BodySpec* b, double margin, double half_x, double half_y,
                           const Eigen::Vector2d& around) {
    const double r = HorizontalRadius(b->vertices, b->X_WB.linear());
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Eigen::Vector2d xy =
          around + Eigen::Vector2d(rng.Uniform(-half_x + margin + r, half_x - margin - r),
                                   rng.Uniform(-half_y + margin + r, half_y - margin - r));
      if (Free(placed, xy, r, params.scatter.min_gap_m)) {
        placed.push_back({xy, r});
        RestOnBed(world, spec.bed, xy, 0.003, b);
        return;
      }
    }
    throw PlacementFailed{"cannot place " + std::to_string(params.stones.count) +
                          " separated stones; lower stones.count, sizes or scatter.min_gap_m"};
  };

  switch (params.type) {
    case ScenarioType::kScatter:
      for (auto& b : spec.stones) scatter_stone(&b, params.scatter.margin_m, hl, hw, centre);
      break;
    case ScenarioType::kSingle:
      scatter_stone(&spec.stones[0], 0.0, 0.1, 0.1, centre);
      break;
    case ScenarioType::kBoulder: {
      BodySpec boulder = MakeBoulder("boulder", params.boulder.size_m, rng);
      const Eigen::Vector2d bxy =
          centre + Eigen::Vector2d(params.boulder.offset_m[0], params.boulder.offset_m[1]);
      RestOnBed(world, spec.bed, bxy, -params.boulder.sink_m, &boulder);
      const double br = HorizontalRadius(boulder.vertices, boulder.X_WB.linear());
      placed.push_back({bxy, br});
      BodySpec& s = spec.stones[0];
      const double sr = HorizontalRadius(s.vertices, s.X_WB.linear());
      const double d = br + sr + params.boulder.gap_m;
      Eigen::Vector2d dir(-1, 0);
      if (params.boulder.side == BoulderSide::kFar) dir = {1, 0};
      if (params.boulder.side == BoulderSide::kLine) dir = (bxy - centre).normalized();
      const Eigen::Vector2d sxy = bxy + d * dir;
      if (std::abs(sxy.x() - centre.x()) > hl - sr || std::abs(sxy.y() - centre.y()) > hw - sr)
        throw PlacementFailed{
            "the stone beside the boulder would lie outside the bed; move boulder.offset_m"};
      placed.push_back({sxy, sr});
      RestOnBed(world, spec.bed, sxy, 0.003, &s);
      for (std::size_t i = 1; i < spec.stones.size(); ++i)
        scatter_stone(&spec.stones[i], params.scatter.margin_m, hl, hw, centre);
      spec.boulders.push_back(std::move(boulder));
      break;
    }
    case ScenarioType::kField:
      PlaceField(params, world, rng, spec);
      break;
    case ScenarioType::kPile: {
      PourBoxSpec box;
      box.center_xy = centre + Eigen::Vector2d(params.pile.offset_m[0], params.pile.offset_m[1]);
      box.inner_m = params.pile.box_inner_m;
      box.height_m = params.pile.box_height_m;
      box.hold_s = params.pile.hold_s;
      box.lift_s = params.pile.lift_s;
      box.lift_height_m = params.pile.lift_height_m;
      const double a = 0.5 * box.inner_m;
      box.bottom_z_m = SupportHeight(world, spec.bed, box.center_xy, a * 1.42) + 0.002;
      // Stones are stacked into the box as if poured: each at the lowest free height, spheres
      // apart.
      struct Ball {
        Eigen::Vector3d c;
        double r;
      };
      std::vector<Ball> balls;
      for (auto& b : spec.stones) {
        const double r = Radius(b.vertices);
        const double hr = std::min(r, a - 0.003);
        bool ok = false;
        for (double z = box.bottom_z_m + 0.03 + r; z + r < box.bottom_z_m + box.height_m && !ok;
             z += 0.01) {
          for (int attempt = 0; attempt < 40 && !ok; ++attempt) {
            const Eigen::Vector3d c(box.center_xy.x() + rng.Uniform(-a + hr, a - hr),
                                    box.center_xy.y() + rng.Uniform(-a + hr, a - hr), z);
            ok = std::all_of(balls.begin(), balls.end(),
                             [&](const Ball& o) { return (o.c - c).norm() >= o.r + r + 0.002; });
            if (ok) {
              balls.push_back({c, r});
              b.X_WB.translation() = c;
            }
          }
        }
        if (!ok)
          throw PlacementFailed{std::to_string(params.stones.count) +
                                " stones do not fit the pour box; raise pile.box_height_m or "
                                "lower stones.count"};
      }
      spec.pour_box = box;
      break;
    }
    case ScenarioType::kVpg:
      break;
  }
}

}  // namespace

WorldSpec BuildScenarioWorld(const ScenarioParams& params, const WorldParams& base_world,
                             ScenarioReport* report) {
  base_world.Validate();
  params.Validate(base_world);
  const WorldParams world = ScenarioWorld(params, base_world);
  world.Validate();
  WorldSpec spec;
  spec.params = world;
  spec.bed = MakeGravelBed(world.bed, params.seed);

  if (params.type == ScenarioType::kVpg) {
    const std::filesystem::path file(params.vpg.file);
    const std::filesystem::path mesh_dir = params.vpg.mesh_dir.empty()
                                               ? file.parent_path() / ".." / "blocks"
                                               : std::filesystem::path(params.vpg.mesh_dir);
    VpgPlacement placed = PlaceVpgObjects(ReadVpgTestCase(file), mesh_dir, world, spec.bed,
                                          params.stones.density_kg_m3);
    spec.stones = std::move(placed.bodies);
    if (report) report->dropped = std::move(placed.dropped);
    return spec;
  }

  Vertices scanned;
  if (params.stones.num_scanned > 0) {
    try {
      scanned = ScannedStoneVertices();
    } catch (const std::runtime_error& e) {
      throw ScenarioError(std::string("stones.num_scanned: the scanned stone cannot be read (set "
                                      "PUSHGRASP_STONE_PLY or num_scanned: 0): ") +
                          e.what());
    }
  }
  // Draw k = 0 is the seed's own stream; a draw that does not fit is followed by draws from
  // streams derived from it, so every seed is a scene and the same seed the same scene. Only
  // parameters no draw satisfies are an error.
  const std::uint64_t stream = DeriveSeed(params.seed, 0x5701e);
  std::string why;
  for (int k = 0; k < kScenarioDraws; ++k) {
    Rng rng(k == 0 ? stream : DeriveSeed(stream, k));
    WorldSpec draw = spec;
    try {
      PlaceStones(params, world, scanned, rng, draw);
    } catch (const PlacementFailed& e) {
      why = e.what;
      continue;
    }
    if (report) report->draw = k;
    return draw;
  }
  throw ScenarioError("scenario '" + params.name + "': " + why + " (in each of " +
                      std::to_string(kScenarioDraws) + " random draws)");
}

}  // namespace pushgrasp::sim
