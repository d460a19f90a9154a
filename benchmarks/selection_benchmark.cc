// S3 with IK: core's SelectGrasp over theta' with the robot's reachability
// (robot::KinematicsReachability over the simulated robot's sim::MujocoKinematics), and the IK
// solver alone.
//
// Scene: the ten-stone scatter scene with the robot at the origin in front of the bed (arms in
// their safe pose, as SimRobot starts). Hypotheses: sim::BedGraspHypotheses (seed 1), boxes of
// 3-8 cm anywhere on the bed, approached from above; the first n of 200.
//
// - BM_S3/<n>: one SelectGrasp over n hypotheses, nothing failed yet. Counters: ms per
//   hypothesis, `reachable` (from here), `relocation` (only after a base move), `unreachable`,
//   `ik_calls` and `ik_iterations` per SelectGrasp.
// - BM_S3Check/case:0|1|2: one KinematicsReachability::Check of a pose reachable from the current
//   base pose (0), of one reachable only after a base move (1, a bed hypothesis moved sideways
//   beyond the bed) and of an unreachable one (2, moved 2 m away): FindBasePose's grid search.
// - BM_IkWarmStarted: the skills' case (was the timing of a unit test): 200 targets 0.5 mm apart
//   going down, each solved from the same nearby joints; time per call.
// - BM_IkRandom: FK of random joints solved from other random joints (restarts included).

#include <benchmark/benchmark.h>

#include <memory>
#include <optional>
#include <vector>

#include "pushgrasp/core/action/selection.h"
#include "pushgrasp/core/random.h"
#include "pushgrasp/robot/collection.h"
#include "pushgrasp/sim/grasp_samples.h"
#include "pushgrasp/sim/robot_model.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/sim_robot.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp {
namespace {

using robot::ArmSide;

constexpr int kMaxHypotheses = 200;

// Counts the IK calls and iterations that pass through to the robot's kinematics.
class CountingKinematics final : public robot::Kinematics {
 public:
  explicit CountingKinematics(const robot::Kinematics& k) : k_(k) {}
  int num_joints(ArmSide s) const override { return k_.num_joints(s); }
  robot::JointLimits Limits(ArmSide s) const override { return k_.Limits(s); }
  Eigen::Isometry3d ToolPose(ArmSide s, const Eigen::VectorXd& q) const override {
    return k_.ToolPose(s, q);
  }
  robot::IkResult SolveIk(ArmSide s, const Eigen::Isometry3d& X,
                          const Eigen::VectorXd& q) const override {
    robot::IkResult r = k_.SolveIk(s, X, q);
    ++calls;
    iterations += r.iterations;
    return r;
  }
  mutable long calls = 0, iterations = 0;

 private:
  const robot::Kinematics& k_;
};

sim::WorldSpec SceneSpec() {
  sim::ScenarioParams p = sim::ResolveScenario("scatter");
  p.stones.count = 10;
  p.stones.num_scanned = std::min(p.stones.num_scanned, 10);
  sim::WorldSpec spec = sim::BuildScenarioWorld(p);
  sim::AddRobot(&spec);
  return spec;
}

struct S3Scene {
  S3Scene()
      : simulation(SceneSpec()),
        sim_robot(simulation),
        counting(*sim_robot.robot().kinematics),
        robot(WithKinematics(sim_robot.robot(), counting)),
        reachability(robot, robot::SweepGraspParams{}, robot::BasePlacementParams{}),
        hypotheses(sim::BedGraspHypotheses(simulation.spec().params.bed, kMaxHypotheses)) {}
  static robot::Robot WithKinematics(robot::Robot r, const robot::Kinematics& k) {
    r.kinematics = &k;
    return r;
  }
  sim::Simulation simulation;
  sim::SimRobot sim_robot;
  CountingKinematics counting;
  robot::Robot robot;
  robot::KinematicsReachability reachability;
  std::vector<FilteredHypothesis> hypotheses;
};

S3Scene& Scene() {
  static S3Scene scene;
  return scene;
}

void BM_S3(benchmark::State& state) {
  S3Scene& s = Scene();
  const int n = static_cast<int>(state.range(0));
  const std::span<const FilteredHypothesis> theta(s.hypotheses.data(), n);
  GraspSelection sel;
  s.counting.calls = s.counting.iterations = 0;
  for (auto _ : state) {
    sel = SelectGrasp(theta, {}, s.reachability, SelectionParams{});
    benchmark::DoNotOptimize(sel.chosen);
  }
  int here = 0, reloc = 0, none = 0;
  for (const Candidate& c : sel.candidates) {
    here += c.reach.reachable;
    reloc += c.reach.needs_relocation;
    none += c.status == CandidateStatus::kUnreachable;
  }
  const double iters = static_cast<double>(state.iterations());
  state.counters["reachable"] = here;
  state.counters["relocation"] = reloc;
  state.counters["unreachable"] = none;
  state.counters["ik_calls"] = static_cast<double>(s.counting.calls) / iters;
  state.counters["ik_iterations"] = static_cast<double>(s.counting.iterations) / iters;
  state.counters["per_hypothesis"] =
      benchmark::Counter(iters * n, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_S3)->Arg(1)->Arg(2)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(
    benchmark::kMillisecond);

// A pose of the three kinds: reachable from here (0); reachable only after a base move (1): a bed
// hypothesis moved sideways beyond the bed until it needs one; unreachable (2): one moved 2 m
// further away than the bed.
std::optional<Eigen::Isometry3d> CheckCase(int kind) {
  S3Scene& s = Scene();
  for (const FilteredHypothesis& h : s.hypotheses) {
    Eigen::Isometry3d X = h.hypothesis.X_FG.cast<double>();
    if (kind == 0 && s.reachability.Check(X).reachable) return X;
    if (kind == 2) {
      X.translation().x() += 2.0;
      if (!s.reachability.Check(X).needs_relocation) return X;
      continue;
    }
    for (const double dy : {0.3, 0.4, 0.5, 0.6}) {
      Eigen::Isometry3d Y = X;
      Y.translation().y() += dy;
      if (kind == 1 && s.reachability.Check(Y).needs_relocation) return Y;
    }
  }
  return std::nullopt;
}

void BM_S3Check(benchmark::State& state) {
  const std::optional<Eigen::Isometry3d> X = CheckCase(static_cast<int>(state.range(0)));
  if (!X) {
    state.SkipWithError("no such pose found");
    return;
  }
  S3Scene& s = Scene();
  s.counting.calls = s.counting.iterations = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.reachability.Check(*X));
  const double iters = static_cast<double>(state.iterations());
  state.counters["ik_calls"] = static_cast<double>(s.counting.calls) / iters;
  state.counters["ik_iterations"] = static_cast<double>(s.counting.iterations) / iters;
}
BENCHMARK(BM_S3Check)->ArgName("case")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_IkWarmStarted(benchmark::State& state) {
  const sim::MujocoKinematics& kin = Scene().sim_robot.kinematics();
  Rng rng(3);
  const robot::JointLimits l = kin.Limits(ArmSide::kRight);
  Eigen::VectorXd q(7);
  for (int i = 0; i < 7; ++i) q[i] = rng.Uniform(l.lower[i] + 0.5, l.upper[i] - 0.5);
  const Eigen::Isometry3d X0 = kin.ToolPose(ArmSide::kRight, q);
  int ok = 0, calls = 0;
  for (auto _ : state) {
    Eigen::Isometry3d X = X0;
    for (int k = 0; k < 200; ++k) {
      X.translation().z() -= 0.0005;
      ok += kin.SolveIk(ArmSide::kRight, X, q).reachable;
      ++calls;
    }
  }
  state.counters["reachable_fraction"] = static_cast<double>(ok) / calls;
  state.counters["per_call"] = benchmark::Counter(
      static_cast<double>(calls), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_IkWarmStarted)->Unit(benchmark::kMillisecond);

void BM_IkRandom(benchmark::State& state) {
  const sim::MujocoKinematics& kin = Scene().sim_robot.kinematics();
  const robot::JointLimits l = kin.Limits(ArmSide::kRight);
  Rng rng(11);
  auto random_q = [&] {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.Uniform(l.lower[i] + 0.1, l.upper[i] - 0.1);
    return q;
  };
  std::vector<std::pair<Eigen::Isometry3d, Eigen::VectorXd>> cases;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Isometry3d X = kin.ToolPose(ArmSide::kRight, random_q());
    cases.emplace_back(X, random_q());
  }
  int ok = 0, calls = 0;
  for (auto _ : state) {
    for (const auto& [X, seed] : cases) {
      ok += kin.SolveIk(ArmSide::kRight, X, seed).reachable;
      ++calls;
    }
  }
  state.counters["reachable_fraction"] = static_cast<double>(ok) / calls;
  state.counters["per_call"] = benchmark::Counter(
      static_cast<double>(calls), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_IkRandom)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pushgrasp

BENCHMARK_MAIN();
