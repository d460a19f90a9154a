// A stand-in for `pushgrasp run` in the eval tests (`pushgrasp eval --run-command`): it takes the
// same arguments and, depending on the seed, writes a summary.json made from its arguments, or
// crashes, hangs (with a child in its process group), or fails with a message:
//   PUSHGRASP_FAKE_CRASH_SEED=n  abort()             PUSHGRASP_FAKE_HANG_SEED=n  sleep forever
//   PUSHGRASP_FAKE_FAIL_SEED=n   exit 1 with a message on stderr
// PUSHGRASP_FAKE_LOG=file appends the --out folder of every start to `file`.
// As `pushgrasp bench` (first argument `bench`), with PUSHGRASP_FAKE_BENCH_PIDS=file, it writes its
// pid and a child's to `file` and hangs; otherwise it exits 1.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

bool Is(const char* env, long seed) {
  const char* v = std::getenv(env);
  return v && std::atol(v) == seed;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "bench") {
    const char* pids = std::getenv("PUSHGRASP_FAKE_BENCH_PIDS");
    if (!pids) return 1;
    const pid_t child = fork();
    if (child == 0) {
      for (;;) pause();
    }
    std::ofstream(pids) << getpid() << " " << child << "\n";
    for (;;) pause();
  }
  long seed = 0;
  std::string out, scenario = "pile", camera = "S_M";
  bool push = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--seed")
      seed = std::atol(next().c_str());
    else if (a == "--out")
      out = next();
    else if (a == "--scenario")
      scenario = next();
    else if (a == "--camera")
      camera = next();
    else if (a == "--no-push")
      push = false;
  }
  if (out.empty()) return 2;
  if (const char* log = std::getenv("PUSHGRASP_FAKE_LOG"))
    std::ofstream(log, std::ios::app) << out << "\n";
  if (Is("PUSHGRASP_FAKE_CRASH_SEED", seed)) std::abort();
  if (Is("PUSHGRASP_FAKE_FAIL_SEED", seed)) {
    std::fprintf(stderr, "fake trial: seed %ld fails on purpose\n", seed);
    return 1;
  }
  if (Is("PUSHGRASP_FAKE_HANG_SEED", seed)) {
    const pid_t child = fork();
    if (child == 0) {
      for (;;) pause();
    }
    std::ofstream(out + "/child.pid") << child << "\n";
    for (;;) pause();
  }
  const int collected = static_cast<int>(seed % 6);
  const int grasps = collected + static_cast<int>(seed % 4);
  const int pushes = push ? static_cast<int>(seed % 3) : 0;
  std::ofstream f(out + "/summary.json.tmp");
  f << "{\"scenario\": \"" << scenario << "\", \"seed\": " << seed << ", \"camera\": \"" << camera
    << "\", \"stones_total\": 5, \"stones_collected\": " << collected
    << ", \"stones_collected_sensed\": " << collected << ", \"stones_lost\": []"
    << ", \"grasps\": " << grasps << ", \"grasp_failures\": " << grasps - collected
    << ", \"pushes\": " << pushes << ", \"push_failures\": 0, \"border_pushes\": " << (pushes > 1)
    << ", \"too_heavy\": 0"
    << ", \"actions\": " << grasps + pushes << ", \"frames\": " << 10 * seed
    << ", \"stop_reason\": \"workspace_empty\", \"sim_time_s\": " << 1.5 * seed
    << ", \"wall_time_s\": 0.1, \"planning_ms_per_action\": 0.5, \"decision_ms\": "
       "{\"action_selection\": 0.4, \"grasp_selection\": 0.01, \"push_generation\": 0.1}}\n";
  f.close();
  std::rename((out + "/summary.json.tmp").c_str(), (out + "/summary.json").c_str());
  return 0;
}
