#include "pushgrasp/sim/simulation.h"

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace pushgrasp::sim {
namespace {

double ClockSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Distance from p to the surface of geom g (0 inside): exact for spheres, capsules and boxes, the
// bounding sphere for every other type.
double GeomDistance(const mjModel* m, const mjData* d, int g, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c(d->geom_xpos + 3 * g);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
  const Eigen::Vector3d q = R.transpose() * (p - c);  // p in the geom's frame
  const double* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      return std::max(0.0, q.norm() - size[0]);
    case mjGEOM_CAPSULE: {
      const Eigen::Vector3d on_axis(0, 0, std::clamp(q.z(), -size[1], size[1]));
      return std::max(0.0, (q - on_axis).norm() - size[0]);
    }
    case mjGEOM_BOX: {
      const Eigen::Vector3d half(size[0], size[1], size[2]);
      return (q.cwiseAbs() - half).cwiseMax(0.0).norm();
    }
    default:
      return std::max(0.0, q.norm() - m->geom_rbound[g]);
  }
}

constexpr double kTouchingGap = 0.001;  // stones closer than this touch (GroundTruth::touching)

}  // namespace

double ThreadCpuSeconds() { return ClockSeconds(CLOCK_THREAD_CPUTIME_ID); }
double ProcessCpuSeconds() { return ClockSeconds(CLOCK_PROCESS_CPUTIME_ID); }

Simulation::Simulation(WorldSpec spec) : spec_(std::move(spec)), model_(LoadWorld(spec_)) {
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw std::runtime_error("MuJoCo could not allocate mjData");
  const mjModel* m = model_.get();
  geom_labels_.assign(m->ngeom, kLabelOther);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] == mjGEOM_HFIELD) geom_labels_[g] = kLabelBed;
  }
  for (const BodySpec& b : spec_.boulders) {
    const int g = mj_name2id(m, mjOBJ_GEOM, b.name.c_str());
    if (g >= 0) geom_labels_[g] = kLabelBoulder;
  }
  for (std::size_t i = 0; i < spec_.stones.size(); ++i) {
    const int b = mj_name2id(m, mjOBJ_BODY, spec_.stones[i].name.c_str());
    const int g = mj_name2id(m, mjOBJ_GEOM, spec_.stones[i].name.c_str());
    if (b < 0 || g < 0) throw std::runtime_error("stone " + spec_.stones[i].name + " missing");
    stone_body_.push_back(b);
    stone_geom_.push_back(g);
    geom_labels_[g] = static_cast<std::uint16_t>(kLabelStoneBase + i);
  }
  if (spec_.pour_box) {
    const int b = mj_name2id(m, mjOBJ_BODY, "pour_box");
    pour_mocap_ = b >= 0 ? m->body_mocapid[b] : -1;
  }
  sleep_.resize(stone_body_.size());
  std::vector<char> in_pair(static_cast<std::size_t>(m->ngeom), 0);
  for (int i = 0; i < m->npair; ++i) in_pair[m->pair_geom1[i]] = in_pair[m->pair_geom2[i]] = 1;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    const bool moves = m->body_weldid[b] != 0 || m->body_mocapid[b] >= 0;
    const bool collides = m->geom_contype[g] || m->geom_conaffinity[g] || in_pair[g];
    const bool stone = std::find(stone_geom_.begin(), stone_geom_.end(), g) != stone_geom_.end();
    if (moves && collides && !stone) mover_geoms_.push_back(g);
  }
  rest_steps_needed_ =
      std::max(1L, static_cast<long>(std::lround(spec_.params.sleep.rest_s / m->opt.timestep)));
  mj_forward(m, data_.get());
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

Simulation Simulation::FromScenario(const ScenarioParams& params, const WorldParams& world,
                                    ScenarioReport* report) {
  Simulation sim(BuildScenarioWorld(params, world, report));
  sim.Settle(params);
  return sim;
}

const mjModel* Simulation::model() const { return model_.get(); }
mjData* Simulation::data() { return data_.get(); }
const mjData* Simulation::data() const { return data_.get(); }
double Simulation::time() const { return data_->time; }

void Simulation::DrivePourBox() {
  if (pour_mocap_ < 0) return;
  const PourBoxSpec& p = *spec_.pour_box;
  const double t = data_->time;
  double* pos = data_->mocap_pos + 3 * pour_mocap_;
  pos[0] = p.center_xy.x();
  pos[1] = p.center_xy.y();
  if (t < p.hold_s) {
    pos[2] = p.bottom_z_m;
  } else if (t < p.hold_s + p.lift_s) {
    const double s = (t - p.hold_s) / p.lift_s;
    pos[2] = p.bottom_z_m + p.lift_height_m * s * s * (3 - 2 * s);
  } else {
    pos[2] = p.bottom_z_m + 10.0;  // parked far above, out of every view
  }
}

void Simulation::Step(int n) {
  const double cpu0 = ThreadCpuSeconds();
  for (int i = 0; i < n; ++i) {
    DrivePourBox();
    if (spec_.params.sleep.enabled) WakeMovedStones();
    const double t = data_->time;
    mj_step(model_.get(), data_.get());
    ++stats_.steps;
    stats_.contacts += data_->ncon;
    stats_.constraint_rows += data_->nefc;
    stats_.solver_iterations += data_->solver_iter;
    stats_.max_contacts = std::max(stats_.max_contacts, data_->ncon);
    if (spec_.params.sleep.enabled) UpdateSleep();
    const mjWarningStat* w = data_->warning;
    if (w[mjWARN_BADQACC].number + w[mjWARN_BADQVEL].number + w[mjWARN_BADQPOS].number > 0) {
      throw SimulationDiverged("simulation: the physics diverged at t = " + std::to_string(t) +
                               " s (MuJoCo reset the state)");
    }
  }
  stats_.cpu_s += ThreadCpuSeconds() - cpu0;
}

// A sleeping stone whose pose or velocity was set from outside (a test's teleport, a disturbance)
// wakes before the step, so the step does not put it back.
void Simulation::WakeMovedStones() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  for (std::size_t i = 0; i < sleep_.size(); ++i) {
    if (!sleep_[i].asleep) continue;
    const int j = m->body_jntadr[stone_body_[i]];
    const double* q = d->qpos + m->jnt_qposadr[j];
    const double* v = d->qvel + m->jnt_dofadr[j];
    const bool moved = !std::equal(q, q + 7, sleep_[i].qpos) ||
                       std::any_of(v, v + 6, [](double x) { return x != 0.0; });
    if (moved) Wake(i);
  }
}

void Simulation::Wake(std::size_t i) {
  StoneSleep& s = sleep_[i];
  const int g = stone_geom_[i];
  model_->geom_contype[g] = s.contype;
  model_->geom_conaffinity[g] = s.conaffinity;
  s.asleep = false;
  s.rest_steps = 0;
  ++stats_.wakes;
}

// After a step: sleeping stones go back to their frozen pose (they fell freely for one step with
// their contacts off); the others count how long they rest. Then a stone wakes, or may not fall
// asleep, when a moving geom or a moving stone is near: bounding spheres (geom_rbound around
// geom_xpos) closer than wake_margin_m. A stone resting on a sleeping one is not moving, so it
// does not wake it; if it starts to sink into it, it moves, and wakes it the next step.
void Simulation::UpdateSleep() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const SleepParams& p = spec_.params.sleep;
  const std::size_t n = stone_body_.size();
  std::vector<char> moving(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    StoneSleep& s = sleep_[i];
    const int dof = m->jnt_dofadr[m->body_jntadr[stone_body_[i]]];
    const int adr = m->jnt_qposadr[m->body_jntadr[stone_body_[i]]];
    if (s.asleep) {
      std::copy(s.qpos, s.qpos + 7, d->qpos + adr);
      std::fill(d->qvel + dof, d->qvel + dof + 6, 0.0);
      ++stats_.sleeping_stone_steps;
      continue;
    }
    const bool resting = Eigen::Vector3d(d->qvel + dof).norm() < p.speed_mps &&
                         Eigen::Vector3d(d->qvel + dof + 3).norm() < p.angular_speed_rps;
    s.rest_steps = resting ? s.rest_steps + 1 : 0;
    moving[i] = !resting;
  }
  // Bounding spheres of two stones closer than the margin.
  const auto near_stone = [&](int g1, int g2) {
    const double r = m->geom_rbound[g1] + m->geom_rbound[g2] + p.wake_margin_m;
    return (Eigen::Vector3d(d->geom_xpos + 3 * g1) - Eigen::Vector3d(d->geom_xpos + 3 * g2))
               .squaredNorm() < r * r;
  };
  // A stone's bounding sphere closer than the margin to a moving geom's surface.
  const auto near_mover = [&](int stone, int g) {
    const Eigen::Vector3d c(d->geom_xpos + 3 * stone);
    return GeomDistance(m, d, g, c) < m->geom_rbound[stone] + p.wake_margin_m;
  };
  for (std::size_t i = 0; i < n; ++i) {
    StoneSleep& s = sleep_[i];
    if (!s.asleep && s.rest_steps < rest_steps_needed_) continue;
    const int g = stone_geom_[i];
    bool disturbed = false;
    for (const int o : mover_geoms_) disturbed = disturbed || near_mover(g, o);
    for (std::size_t j = 0; j < n && !disturbed; ++j)
      disturbed = j != i && moving[j] && near_stone(g, stone_geom_[j]);
    if (s.asleep) {
      if (disturbed) Wake(i);
    } else if (!disturbed) {
      const int adr = m->jnt_qposadr[m->body_jntadr[stone_body_[i]]];
      const int dof = m->jnt_dofadr[m->body_jntadr[stone_body_[i]]];
      std::copy(d->qpos + adr, d->qpos + adr + 7, s.qpos);
      std::fill(d->qvel + dof, d->qvel + dof + 6, 0.0);
      s.touching.clear();
      for (int k = 0; k < d->ncon; ++k) {
        const mjContact& con = d->contact[k];
        if (con.dist > kTouchingGap || (con.geom1 != g && con.geom2 != g)) continue;
        const int label = geom_labels_[con.geom1 == g ? con.geom2 : con.geom1];
        if (label >= kLabelStoneBase) s.touching.push_back(label - kLabelStoneBase);
      }
      s.contype = m->geom_contype[g];
      s.conaffinity = m->geom_conaffinity[g];
      model_->geom_contype[g] = 0;
      model_->geom_conaffinity[g] = 0;
      s.asleep = true;
    }
  }
}

double Simulation::MaxStoneSpeed() const {
  double v = 0;
  for (int b : stone_body_) {
    const int dof = model_->jnt_dofadr[model_->body_jntadr[b]];
    v = std::max(v, Eigen::Vector3d(data_->qvel + dof).norm());
  }
  return v;
}

SettleReport Simulation::Settle(double settle_s, double max_s, double rest_speed_mps) {
  SettleReport r;
  const double t0 = data_->time;
  const double script_end = spec_.pour_box ? spec_.pour_box->hold_s + spec_.pour_box->lift_s : 0.0;
  const double dt = model_->opt.timestep;
  while (data_->time < std::max(script_end, t0) + settle_s - 0.5 * dt) {
    Step();
    ++r.steps;
  }
  const double limit = std::max(script_end, t0) + max_s;
  while (MaxStoneSpeed() >= rest_speed_mps && data_->time < limit - 0.5 * dt) {
    Step(10);
    r.steps += 10;
  }
  r.sim_time_s = data_->time - t0;
  r.max_speed_mps = MaxStoneSpeed();
  r.at_rest = r.max_speed_mps < rest_speed_mps;
  r.buffer_overflows =
      data_->warning[mjWARN_CONTACTFULL].number + data_->warning[mjWARN_CNSTRFULL].number;
  return r;
}

GroundTruth Simulation::Truth(TruthDetail detail) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  GroundTruth gt;
  gt.time_s = d->time;
  const BedParams& bed = spec_.params.bed;
  const ContainerParams& c = spec_.params.container;
  for (std::size_t i = 0; i < stone_body_.size(); ++i) {
    const int b = stone_body_[i];
    StoneTruth s;
    s.index = static_cast<int>(i);
    s.name = spec_.stones[i].name;
    Eigen::Quaterniond q(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2],
                         d->xquat[4 * b + 3]);
    s.X_WS.linear() = q.normalized().toRotationMatrix();
    s.X_WS.translation() = Eigen::Vector3d(d->xpos + 3 * b);
    const int dof = m->jnt_dofadr[m->body_jntadr[b]];
    s.speed_mps = Eigen::Vector3d(d->qvel + dof).norm();
    s.angular_speed_rps = Eigen::Vector3d(d->qvel + dof + 3).norm();
    if (detail == TruthDetail::kFull) {
      s.size_m = MaxExtent(spec_.stones[i].vertices);
      double clearance = 1e9, top = -1e9;
      for (const auto& v : spec_.stones[i].vertices) {
        const Eigen::Vector3d p = s.X_WS * v;
        const double above = p.z() - spec_.bed.HeightAt(bed, p.x(), p.y());
        clearance = std::min(clearance, above);
        top = std::max(top, above);
      }
      s.clearance_above_bed_m = clearance;
      s.top_above_bed_m = top;
    }
    const Eigen::Vector3d& t = s.X_WS.translation();
    s.in_container = std::abs(t.x() - c.center_x_m) <= 0.5 * c.inner_x_m &&
                     std::abs(t.y() - c.center_y_m) <= 0.5 * c.inner_y_m && t.z() >= c.floor_z_m &&
                     t.z() <= c.floor_z_m + c.inner_z_m + 0.05;
    s.in_workspace = !s.in_container && std::abs(t.x() - bed.center_x_m) <= 0.5 * bed.length_m &&
                     std::abs(t.y() - bed.center_y_m) <= 0.5 * bed.width_m &&
                     t.z() > spec_.bed.z0_m - 0.05 && t.z() < bed.surface_z_m + 0.3;
    gt.stones.push_back(s);
  }
  if (detail == TruthDetail::kPlaces) return gt;
  // A sleeping stone has no contacts: its pairs are the ones it had when it fell asleep (it has not
  // moved since, and anything moving near it wakes it).
  for (std::size_t i = 0; i < sleep_.size(); ++i) {
    if (!sleep_[i].asleep) continue;
    for (const int j : sleep_[i].touching) {
      const std::pair<int, int> p(std::min<int>(i, j), std::max<int>(i, j));
      if (std::find(gt.touching.begin(), gt.touching.end(), p) == gt.touching.end())
        gt.touching.push_back(p);
    }
  }
  for (int k = 0; k < d->ncon; ++k) {
    const mjContact& con = d->contact[k];
    if (con.dist > kTouchingGap) continue;
    const int a = geom_labels_[con.geom1], b = geom_labels_[con.geom2];
    if (a >= kLabelStoneBase && b >= kLabelStoneBase && a != b) {
      std::pair<int, int> p(std::min(a, b) - kLabelStoneBase, std::max(a, b) - kLabelStoneBase);
      if (std::find(gt.touching.begin(), gt.touching.end(), p) == gt.touching.end())
        gt.touching.push_back(p);
    }
  }
  std::sort(gt.touching.begin(), gt.touching.end());
  return gt;
}

}  // namespace pushgrasp::sim
