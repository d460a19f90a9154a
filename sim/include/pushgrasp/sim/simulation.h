#pragma once
// A running world: the compiled MuJoCo model (const after loading), its mutable state, the
// scripted pour box, and the ground truth used only for scoring and tests.

#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {

/// Ground-truth labels of the rendered pixels (labels.png).
enum Label : std::uint16_t {
  kLabelNone = 0,  ///< background or nothing rendered
  kLabelBed = 1,   ///< the gravel heightfield
  kLabelBoulder = 2,
  kLabelOther = 3,       ///< walls, table, container, anything else
  kLabelStoneBase = 100  ///< stone i is kLabelStoneBase + i
};

/// One stone's ground truth. Never an input to the pipeline's decisions.
struct StoneTruth {
  int index = 0;
  std::string name;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< body frame (the vertex frame)
  double speed_mps = 0.0;                                  ///< linear speed of the body origin
  double angular_speed_rps = 0.0;
  double size_m = 0.0;  ///< longest bounding-box extent of its vertices
  /// Height of the lowest vertex above the gravel directly below it (negative: sunk in).
  double clearance_above_bed_m = 0.0;
  /// Height of the highest vertex above the gravel directly below it: how far it sticks out.
  double top_above_bed_m = 0.0;
  /// Centre over the bed's inner area, at most 0.3 m above the gravel, not in the container (a
  /// stone carried by the hand is in neither).
  bool in_workspace = false;
  bool in_container = false;  ///< centre inside the container's inner volume
};

struct GroundTruth {
  double time_s = 0.0;
  std::vector<StoneTruth> stones;
  /// Pairs (i, j), i < j, of stones in contact (penetration or gap under 1 mm).
  std::vector<std::pair<int, int>> touching;
};

struct SettleReport {
  double sim_time_s = 0.0;     ///< simulated during Settle
  double max_speed_mps = 0.0;  ///< fastest stone at the end
  bool at_rest = false;        ///< max speed below the scenario's rest_speed_mps
  int steps = 0;
  /// MuJoCo warnings during the run: contact or constraint buffers full (contacts were lost).
  int buffer_overflows = 0;
};

/// The physics diverged: MuJoCo found NaN/huge accelerations, positions or velocities and reset
/// its state (the world went back to its initial configuration), so nothing after it is valid.
class SimulationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the physics cost so far: counters summed over every mj_step of Step (profiling; the
/// counts are deterministic, the CPU time is this thread's).
struct StepStats {
  long steps = 0;
  long contacts = 0;           ///< sum of ncon after each step
  long constraint_rows = 0;    ///< sum of nefc
  long solver_iterations = 0;  ///< sum of the main solver's iterations
  int max_contacts = 0;
  long sleeping_stone_steps = 0;  ///< sum over steps of the stones asleep (SleepParams)
  long wakes = 0;                 ///< stones woken
  double cpu_s = 0.0;             ///< thread CPU time inside Step
};

/// CPU seconds used so far by the calling thread, and by the whole process (all threads).
double ThreadCpuSeconds();
double ProcessCpuSeconds();

class Simulation {
 public:
  /// Compiles the world. Throws std::runtime_error if MuJoCo rejects it.
  explicit Simulation(WorldSpec spec);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Builds and settles a scenario (seed from params). `report` receives dropped VPG objects.
  static Simulation FromScenario(const ScenarioParams& params, const WorldParams& world = {},
                                 ScenarioReport* report = nullptr);

  const mjModel_* model() const;
  mjData_* data();
  const mjData_* data() const;
  const WorldSpec& spec() const { return spec_; }
  double time() const;

  /// Advances n steps, driving the pour box along its script. Throws SimulationDiverged (naming
  /// the simulated time) when MuJoCo had to reset an unstable state.
  void Step(int n = 1);
  /// Runs the pour-box script to its end, then settle_s; then keeps stepping until every stone is
  /// slower than rest_speed_mps or max_s of settling have passed.
  SettleReport Settle(double settle_s, double max_s, double rest_speed_mps);
  SettleReport Settle(const ScenarioParams& p) {
    return Settle(p.settle_time_s, p.max_settle_time_s, p.rest_speed_mps);
  }

  /// How much of the ground truth Truth computes.
  enum class TruthDetail {
    kFull,    ///< everything
    kPlaces,  ///< poses, speeds and the in_workspace / in_container flags only: size_m,
              ///< clearance_above_bed_m and top_above_bed_m stay 0 and `touching` empty (cheap
              ///< enough to call every few steps; the scanned stone has thousands of vertices)
  };
  GroundTruth Truth(TruthDetail detail = TruthDetail::kFull) const;
  double MaxStoneSpeed() const;
  const StepStats& step_stats() const { return stats_; }
  /// Whether stone i sleeps now (SleepParams).
  bool asleep(int i) const { return sleep_.at(static_cast<std::size_t>(i)).asleep; }
  /// Label of every geom id (index = geom id), see Label.
  const std::vector<std::uint16_t>& GeomLabels() const { return geom_labels_; }
  int num_stones() const { return static_cast<int>(spec_.stones.size()); }

 private:
  void DrivePourBox();
  void UpdateSleep();
  void Wake(std::size_t i);
  void WakeMovedStones();
  struct StoneSleep {
    bool asleep = false;
    long rest_steps = 0;
    double qpos[7] = {};  // frozen pose while asleep
    int contype = 0, conaffinity = 0;
    std::vector<int> touching;  // stones it touched when it fell asleep (Truth's `touching`)
  };
  WorldSpec spec_;
  ModelPtr model_;
  DataPtr data_;
  std::vector<int> stone_body_;
  std::vector<int> stone_geom_;
  std::vector<std::uint16_t> geom_labels_;
  int pour_mocap_ = -1;
  StepStats stats_;
  std::vector<StoneSleep> sleep_;
  std::vector<int> mover_geoms_;  // geoms that move and collide: wake sleeping stones
  long rest_steps_needed_ = 0;
};

}  // namespace pushgrasp::sim
