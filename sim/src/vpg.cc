#include "pushgrasp/sim/vpg.h"

#include <cmath>
#include <map>
#include <sstream>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"
#include "pushgrasp/sim/scenario.h"

namespace pushgrasp::sim {
namespace {

std::string Fmt(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

}  // namespace

std::vector<VpgObject> ReadVpgTestCase(const std::filesystem::path& path) {
  std::istringstream in;
  try {
    in.str(ReadTextFile(path));
  } catch (const IoError& e) {
    throw ScenarioError(std::string("cannot open the VPG test case: ") + e.what());
  }
  std::vector<VpgObject> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    std::vector<std::string> fields;
    for (std::string f; ls >> f;) fields.push_back(f);
    const std::string where = path.string() + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != 10)
      throw ScenarioError(where + "expected 10 fields (mesh r g b x y z rx ry rz), got " +
                          std::to_string(fields.size()));
    double v[9];
    for (int i = 0; i < 9; ++i) {
      std::size_t used = 0;
      try {
        v[i] = std::stod(fields[i + 1], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != fields[i + 1].size() || !std::isfinite(v[i]))
        throw ScenarioError(where + "field " + std::to_string(i + 2) + " (" +
                            QuoteForMessage(fields[i + 1]) + ") is not a finite number");
    }
    const std::filesystem::path mesh(fields[0]);
    if (mesh != mesh.filename() || fields[0] == "." || fields[0] == "..") {
      throw ScenarioError(where + "the mesh " + QuoteForMessage(fields[0]) +
                          " must be a file name in the mesh folder, not a path");
    }
    if (out.size() == static_cast<std::size_t>(kMaxVpgObjects)) {
      throw ScenarioError(where + "more than " + std::to_string(kMaxVpgObjects) + " objects");
    }
    VpgObject o;
    o.mesh = fields[0];
    o.rgb = {v[0], v[1], v[2]};
    o.position = {v[3], v[4], v[5]};
    o.euler_rad = {v[6], v[7], v[8]};
    o.line = line_no;
    out.push_back(o);
  }
  if (out.empty()) throw ScenarioError(path.string() + ": the VPG test case has no objects");
  return out;
}

VpgPlacement PlaceVpgObjects(const std::vector<VpgObject>& objects,
                             const std::filesystem::path& mesh_dir, const WorldParams& world,
                             const Heightfield& bed, double density_kg_m3,
                             const VpgWorkspace& upstream) {
  VpgPlacement out;
  std::map<std::string, Vertices> meshes;
  const Eigen::Matrix3d Rz_pi = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Vector3d ours(world.bed.center_x_m, world.bed.center_y_m, 0.0);
  const double half_l = 0.5 * world.bed.length_m, half_w = 0.5 * world.bed.width_m;
  for (const VpgObject& o : objects) {
    const bool inside = (o.position.array() >= upstream.min.array()).all() &&
                        (o.position.array() <= upstream.max.array()).all();
    if (!inside) {
      out.dropped.push_back("line " + std::to_string(o.line) + ": " + o.mesh + " at " +
                            Fmt(o.position) + " is outside the VPG workspace");
      continue;
    }
    auto it = meshes.find(o.mesh);
    if (it == meshes.end()) {
      try {
        it = meshes.emplace(o.mesh, ReadObjVertices(mesh_dir / o.mesh)).first;
      } catch (const std::runtime_error& e) {
        throw ScenarioError("VPG line " + std::to_string(o.line) + ": mesh: " + e.what());
      }
    }
    const Eigen::Matrix3d R_up = (Eigen::AngleAxisd(o.euler_rad.x(), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(o.euler_rad.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(o.euler_rad.z(), Eigen::Vector3d::UnitZ()))
                                     .matrix();
    Eigen::Vector3d c = upstream.center();
    c.z() = 0.0;
    Eigen::Vector3d p = Rz_pi * (o.position - c) + ours;
    if (std::abs(p.x() - ours.x()) > half_l || std::abs(p.y() - ours.y()) > half_w) {
      out.dropped.push_back("line " + std::to_string(o.line) + ": " + o.mesh +
                            " maps outside the bed");
      continue;
    }
    BodySpec b;
    b.name = "stone_" + std::to_string(out.bodies.size());
    b.vertices = it->second;
    b.density_kg_m3 = density_kg_m3;
    b.X_WB.linear() = Rz_pi * R_up;
    double radius = Radius(b.vertices), lowest = 0.0;
    for (const auto& v : b.vertices) lowest = std::min(lowest, (b.X_WB.linear() * v).z());
    double support = bed.z0_m;
    for (double dx = -radius; dx <= radius; dx += 0.005)
      for (double dy = -radius; dy <= radius; dy += 0.005)
        support = std::max(support, bed.HeightAt(world.bed, p.x() + dx, p.y() + dy));
    const double up_lowest = o.position.z() + lowest;  // upstream height of the lowest point
    p.z() = support + std::max(up_lowest, 0.0) - lowest + 0.005;
    b.X_WB.translation() = p;
    out.bodies.push_back(std::move(b));
  }
  return out;
}

}  // namespace pushgrasp::sim
