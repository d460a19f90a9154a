#include "pushgrasp/sim/world.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::sim {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument(field + " " + what);
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string Vec(std::initializer_list<double> v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : " ") + Num(x);
  return s;
}

std::string PoseAttrs(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d& t = X.translation();
  return "pos=\"" + Vec({t.x(), t.y(), t.z()}) + "\" quat=\"" + Vec({q.w(), q.x(), q.y(), q.z()}) +
         "\"";
}

std::string MeshAsset(const std::string& name, const Vertices& v) {
  std::string s = "    <mesh name=\"" + name + "\" vertex=\"";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += "  ";
    s += Vec({v[i].x(), v[i].y(), v[i].z()});
  }
  return s + "\"/>\n";
}

std::string Box(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                const std::string& extra) {
  return "    <geom name=\"" + name + "\" type=\"box\" pos=\"" +
         Vec({centre.x(), centre.y(), centre.z()}) + "\" size=\"" +
         Vec({half.x(), half.y(), half.z()}) + "\" " + extra + "/>\n";
}

constexpr double kBedBase = 0.02;  // heightfield slab below its lowest point
constexpr std::size_t kContactsPerStone = 40;

}  // namespace

void BedParams::Validate() const {
  Require(length_m > 0, "bed.length_m", "must be > 0");
  Require(width_m > 0, "bed.width_m", "must be > 0");
  Require(surface_z_m > kBedBase + 0.01, "bed.surface_z_m", "must be > 0.03");
  Require(cell_m >= 0.001 && cell_m <= 0.05, "bed.cell_m", "must be in [0.001, 0.05]");
  Require(pebble_min_m > 0, "bed.pebble_min_m", "must be > 0");
  Require(pebble_max_m >= pebble_min_m, "bed.pebble_max_m", "must be >= bed.pebble_min_m");
  Require(pebble_flatness > 0 && pebble_flatness <= 1.5, "bed.pebble_flatness",
          "must be in (0, 1.5]");
  Require(pebble_jitter_m >= 0, "bed.pebble_jitter_m", "must be >= 0");
  Require(pebble_coverage > 0 && pebble_coverage <= 20, "bed.pebble_coverage",
          "must be in (0, 20]");
  Require(wall_height_m > 0, "bed.wall_height_m", "must be > 0");
  Require(wall_thickness_m > 0, "bed.wall_thickness_m", "must be > 0");
  Require(friction > 0, "bed.friction", "must be > 0");
}

void ContainerParams::Validate() const {
  Require(inner_x_m > 0, "container.inner_x_m", "must be > 0");
  Require(inner_y_m > 0, "container.inner_y_m", "must be > 0");
  Require(inner_z_m > 0, "container.inner_z_m", "must be > 0");
  Require(floor_z_m > 0, "container.floor_z_m", "must be > 0");
}

void PhysicsParams::Validate() const {
  Require(timestep_s > 0 && timestep_s <= 0.01, "physics.timestep_s", "must be in (0, 0.01]");
  Require(impratio >= 1, "physics.impratio", "must be >= 1");
  Require(iterations >= 1, "physics.iterations", "must be >= 1");
  Require(stone_friction > 0, "physics.stone_friction", "must be > 0");
  Require(stone_solref_s >= 2 * timestep_s, "physics.stone_solref_s",
          "must be >= 2 * physics.timestep_s");
}

void SleepParams::Validate() const {
  Require(speed_mps > 0, "sleep.speed_mps", "must be > 0");
  Require(angular_speed_rps > 0, "sleep.angular_speed_rps", "must be > 0");
  Require(rest_s > 0, "sleep.rest_s", "must be > 0");
  Require(wake_margin_m > 0, "sleep.wake_margin_m", "must be > 0");
}

void WorldParams::Validate() const {
  bed.Validate();
  container.Validate();
  physics.Validate();
  sleep.Validate();
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = target - eye;
  if (!eye.allFinite() || !target.allFinite()) {
    throw std::invalid_argument("LookAt: eye and target must be finite");
  }
  if (z.norm() < 1e-9) throw std::invalid_argument("LookAt: eye == target");
  const Eigen::Vector3d zc = z.normalized();
  Eigen::Vector3d xr = zc.cross(Eigen::Vector3d::UnitZ());
  if (xr.norm() < 1e-6) xr = zc.cross(Eigen::Vector3d::UnitX());  // vertical view
  const Eigen::Vector3d xc = xr.normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = xc;
  X.linear().col(1) = zc.cross(xc);
  X.linear().col(2) = zc;
  X.translation() = eye;
  return X;
}

Eigen::Isometry3d HeadCameraPose(const WorldParams& world) {
  return LookAt({0.1, 0.0, 1.6},
                {world.bed.center_x_m, world.bed.center_y_m, world.bed.surface_z_m});
}

double Heightfield::HeightAt(const BedParams& bed, double x, double y) const {
  const double fc = std::clamp((x - (bed.center_x_m - 0.5 * bed.length_m)) / bed.cell_m, 0.0,
                               static_cast<double>(cols - 1));
  const double fr = std::clamp((y - (bed.center_y_m - 0.5 * bed.width_m)) / bed.cell_m, 0.0,
                               static_cast<double>(rows - 1));
  const int c0 = std::min(static_cast<int>(fc), cols - 2);
  const int r0 = std::min(static_cast<int>(fr), rows - 2);
  const double tc = fc - c0, tr = fr - r0;
  auto h = [&](int r, int c) { return static_cast<double>(heights_m[r * cols + c]); };
  const double top = (1 - tc) * h(r0, c0) + tc * h(r0, c0 + 1);
  const double bottom = (1 - tc) * h(r0 + 1, c0) + tc * h(r0 + 1, c0 + 1);
  return z0_m + (1 - tr) * top + tr * bottom;
}

double Heightfield::MaxHeight() const {
  return heights_m.empty() ? 0.0 : *std::max_element(heights_m.begin(), heights_m.end());
}

Heightfield MakeGravelBed(const BedParams& bed, std::uint64_t seed) {
  bed.Validate();
  Heightfield hf;
  hf.cols = static_cast<int>(std::lround(bed.length_m / bed.cell_m)) + 1;
  hf.rows = static_cast<int>(std::lround(bed.width_m / bed.cell_m)) + 1;
  hf.heights_m.assign(static_cast<std::size_t>(hf.rows) * hf.cols, 0.0f);
  Rng rng(DeriveSeed(seed, 0xbed));
  const double mean_r = 0.25 * (bed.pebble_min_m + bed.pebble_max_m);
  const long n = std::lround(bed.pebble_coverage * bed.length_m * bed.width_m /
                             (3.14159265358979 * mean_r * mean_r));
  const double lx = bed.length_m, ly = bed.width_m, cell = bed.cell_m;
  for (long i = 0; i < n; ++i) {
    const double px = rng.Uniform(-0.01, lx + 0.01), py = rng.Uniform(-0.01, ly + 0.01);
    const double r = 0.5 * rng.Uniform(bed.pebble_min_m, bed.pebble_max_m);
    const double ry = r * rng.Uniform(0.7, 1.0);
    const double yaw = rng.Uniform(0, 3.14159265358979);
    const double cap = r * bed.pebble_flatness * rng.Uniform(0.7, 1.3);
    const double base = rng.Uniform(0, bed.pebble_jitter_m);
    const double ca = std::cos(yaw), sa = std::sin(yaw);
    const int c_lo = std::max(0, static_cast<int>(std::floor((px - r) / cell)));
    const int c_hi = std::min(hf.cols - 1, static_cast<int>(std::ceil((px + r) / cell)));
    const int r_lo = std::max(0, static_cast<int>(std::floor((py - r) / cell)));
    const int r_hi = std::min(hf.rows - 1, static_cast<int>(std::ceil((py + r) / cell)));
    for (int rr = r_lo; rr <= r_hi; ++rr) {
      for (int cc = c_lo; cc <= c_hi; ++cc) {
        const double dx = cc * cell - px, dy = rr * cell - py;
        const double u = (ca * dx + sa * dy) / r, v = (-sa * dx + ca * dy) / ry;
        const double q = 1.0 - u * u - v * v;
        if (q <= 0) continue;
        float& h = hf.heights_m[rr * hf.cols + cc];
        h = std::max(h, static_cast<float>(base + cap * std::sqrt(q)));
      }
    }
  }
  double sum = 0;
  for (float h : hf.heights_m) sum += h;
  hf.z0_m = bed.surface_z_m - sum / static_cast<double>(hf.heights_m.size());
  return hf;
}

std::string WorldToMjcf(const WorldSpec& spec) {
  const WorldParams& w = spec.params;
  const BedParams& bed = w.bed;
  const PhysicsParams& ph = w.physics;
  const double elev = std::max(spec.bed.MaxHeight(), 1e-4);
  // Room for the robot's contacts and kContactsPerStone for every stone: settling peaks at 11-14
  // contacts per stone (pile, and scatter scenes of 10-50 stones), so 40 leaves three times that.
  // A full buffer drops contacts and the physics diverges.
  const std::size_t nconmax = 400 + kContactsPerStone * spec.stones.size();
  std::ostringstream x;
  x << "<mujoco model=\"pushgrasp_world\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << Num(ph.timestep_s) << "\" cone=\"elliptic\" impratio=\""
    << Num(ph.impratio) << "\" solver=\"Newton\" iterations=\"" << ph.iterations
    << "\" tolerance=\"1e-10\"/>\n"
    << "  <size nconmax=\"" << nconmax << "\" njmax=\"" << 4 * nconmax << "\"/>\n"
    << "  <visual><global offwidth=\"640\" offheight=\"480\"/><quality offsamples=\"0\"/>"
       "<map znear=\"0.01\" zfar=\"20\"/></visual>\n"
    << "  <statistic extent=\"2\" center=\"" << Vec({bed.center_x_m, bed.center_y_m, 0.8})
    << "\"/>\n"
    << "  <default>\n"
    << "    <geom condim=\"4\" friction=\"" << Num(bed.friction)
    << " 0.01 0.001\" contype=\"1\" conaffinity=\"1\" rgba=\"0.6 0.55 0.5 1\"/>\n"
    << "    <default class=\"stone\"><geom type=\"mesh\" contype=\"3\" conaffinity=\"3\" "
       "friction=\""
    << Num(ph.stone_friction) << " 0.01 0.001\" solref=\"" << Num(ph.stone_solref_s)
    << " 1\" rgba=\"0.45 0.42 0.4 1\"/></default>\n"
    << "    <default class=\"pour\"><geom type=\"box\" contype=\"2\" conaffinity=\"2\" group=\""
    << kHiddenGeomGroup << "\" rgba=\"0.8 0.8 0.9 0.3\"/></default>\n"
    << "  </default>\n"
    << "  <asset>\n"
    << "    <hfield name=\"bed\" nrow=\"" << spec.bed.rows << "\" ncol=\"" << spec.bed.cols
    << "\" size=\"" << Vec({0.5 * bed.length_m, 0.5 * bed.width_m, elev, kBedBase}) << "\"/>\n";
  for (const auto& s : spec.stones) x << MeshAsset(s.name, s.vertices);
  for (const auto& b : spec.boulders) x << MeshAsset(b.name, b.vertices);
  x << spec.extra_assets << "  </asset>\n  <worldbody>\n"
    << "    <light pos=\"0.5 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n";

  const double z0 = spec.bed.z0_m, table_top = z0 - kBedBase;
  const double cx = bed.center_x_m, cy = bed.center_y_m, hl = 0.5 * bed.length_m,
               hw = 0.5 * bed.width_m, t = bed.wall_thickness_m;
  // Priority 1: the gravel's contacts take its friction and the stones' contact time constant.
  x << "    <geom name=\"" << kBedGeomName
    << "\" type=\"hfield\" hfield=\"bed\" priority=\"1\" solref=\"" << Num(ph.stone_solref_s)
    << " 1\" pos=\"" << Vec({cx, cy, z0}) << "\"/>\n";
  // The floor catches stones that leave the bed (dropped on the way to the container, knocked
  // over a wall): a free-falling stone spins up without bound under the explicit integrator and
  // makes the physics diverge. Stones only (contype 2), and hidden from the cameras, which see
  // the bed, not the floor.
  x << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" contype=\"2\" conaffinity=\"2\" "
       "group=\""
    << kHiddenGeomGroup << "\"/>\n";
  x << Box("table", {cx, cy, 0.5 * table_top}, {hl + t + 0.05, hw + t + 0.05, 0.5 * table_top},
           "rgba=\"0.5 0.4 0.3 1\"");
  const double wall_top = bed.surface_z_m + bed.wall_height_m;
  const double wz = 0.5 * (wall_top + table_top), whz = 0.5 * (wall_top - table_top);
  x << Box("wall_near", {cx - hl - 0.5 * t, cy, wz}, {0.5 * t, hw + t, whz}, "");
  x << Box("wall_far", {cx + hl + 0.5 * t, cy, wz}, {0.5 * t, hw + t, whz}, "");
  x << Box("wall_right", {cx, cy - hw - 0.5 * t, wz}, {hl, 0.5 * t, whz}, "");
  x << Box("wall_left", {cx, cy + hw + 0.5 * t, wz}, {hl, 0.5 * t, whz}, "");

  const ContainerParams& c = w.container;
  const double ct = 0.01;
  const Eigen::Vector3d cf(c.center_x_m, c.center_y_m, c.floor_z_m);
  x << Box("container_stand", {cf.x(), cf.y(), 0.5 * (cf.z() - ct)},
           {0.5 * c.inner_x_m + ct, 0.5 * c.inner_y_m + ct, 0.5 * (cf.z() - ct)}, "");
  x << Box("container_floor", cf - Eigen::Vector3d(0, 0, 0.5 * ct),
           {0.5 * c.inner_x_m + ct, 0.5 * c.inner_y_m + ct, 0.5 * ct}, "");
  const double chz = 0.5 * c.inner_z_m;
  x << Box("container_wall_0", cf + Eigen::Vector3d(0.5 * (c.inner_x_m + ct), 0, chz),
           {0.5 * ct, 0.5 * c.inner_y_m + ct, chz}, "");
  x << Box("container_wall_1", cf - Eigen::Vector3d(0.5 * (c.inner_x_m + ct), 0, -chz),
           {0.5 * ct, 0.5 * c.inner_y_m + ct, chz}, "");
  x << Box("container_wall_2", cf + Eigen::Vector3d(0, 0.5 * (c.inner_y_m + ct), chz),
           {0.5 * c.inner_x_m, 0.5 * ct, chz}, "");
  x << Box("container_wall_3", cf - Eigen::Vector3d(0, 0.5 * (c.inner_y_m + ct), -chz),
           {0.5 * c.inner_x_m, 0.5 * ct, chz}, "");

  for (const auto& b : spec.boulders) {
    x << "    <body name=\"" << b.name << "\" " << PoseAttrs(b.X_WB) << ">\n"
      << "      <geom name=\"" << b.name << "\" type=\"mesh\" mesh=\"" << b.name
      << "\" rgba=\"0.5 0.5 0.5 1\"/>\n"
      << "    </body>\n";
  }
  for (const auto& s : spec.stones) {
    x << "    <body name=\"" << s.name << "\" " << PoseAttrs(s.X_WB) << ">\n"
      << "      <freejoint name=\"" << s.name << "\"/>\n"
      << "      <geom name=\"" << s.name << "\" class=\"stone\" mesh=\"" << s.name
      << "\" density=\"" << Num(s.density_kg_m3) << "\"/>\n"
      << "    </body>\n";
  }
  if (spec.pour_box) {
    const PourBoxSpec& p = *spec.pour_box;
    const double pt = 0.005, h = 0.5 * p.height_m, a = 0.5 * p.inner_m;
    x << "    <body name=\"pour_box\" mocap=\"true\" pos=\""
      << Vec({p.center_xy.x(), p.center_xy.y(), p.bottom_z_m}) << "\">\n";
    const std::string cls = "class=\"pour\"";
    x << Box("pour_box_0", {a + pt, 0, h}, {pt, a + 2 * pt, h}, cls);
    x << Box("pour_box_1", {-a - pt, 0, h}, {pt, a + 2 * pt, h}, cls);
    x << Box("pour_box_2", {0, a + pt, h}, {a, pt, h}, cls);
    x << Box("pour_box_3", {0, -a - pt, h}, {a, pt, h}, cls);
    x << Box("pour_box_top", {0, 0, 2 * h + pt}, {a + 2 * pt, a + 2 * pt, pt}, cls);
    x << "    </body>\n";
  }
  x << spec.extra_worldbody << "  </worldbody>\n" << spec.extra_sections << "</mujoco>\n";
  return x.str();
}

void ModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void DataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

ModelPtr LoadMjcf(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "pushgrasp_world.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo VFS: cannot create the model file");
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1024] = {0};
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo could not compile the world: ") + error);
  return ModelPtr(m);
}

ModelPtr LoadWorld(const WorldSpec& spec) {
  spec.params.Validate();
  ModelPtr m = LoadMjcf(WorldToMjcf(spec));
  if (m->nhfield != 1 || m->hfield_nrow[0] != spec.bed.rows || m->hfield_ncol[0] != spec.bed.cols)
    throw std::runtime_error("MuJoCo heightfield does not match the bed");
  const double elev = m->hfield_size[2];
  float* data = m->hfield_data + m->hfield_adr[0];
  for (std::size_t i = 0; i < spec.bed.heights_m.size(); ++i)
    data[i] = static_cast<float>(spec.bed.heights_m[i] / elev);
  return m;
}

}  // namespace pushgrasp::sim
