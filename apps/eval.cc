// pushgrasp eval: the paper's experiments (section IV) as seeded `pushgrasp run` processes, up to J
// at a time, resumable, with results.csv, report.md and PNG plots; --plan writes the trials as
// command lines for GNU parallel or Slurm, --collect aggregates trial folders run elsewhere.
// The pure parts (plan, CSV, statistics, report text) are in eval/.

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "commands.h"
#include "pushgrasp/eval/aggregate.h"
#include "pushgrasp/eval/failures.h"
#include "pushgrasp/eval/plan.h"
#include "pushgrasp/eval/report.h"
#include "pushgrasp/eval/results.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/text_file.h"
#include "pushgrasp/sim/camera_model.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/viz/plot.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct EvalOptions {
  std::vector<std::string> experiments = {"e1"};
  int trials = 5;
  int jobs = 1;
  std::string camera = "S_M";
  std::string backend = "organized";
  double timeout_s = 900.0;
  std::string out;
  std::string plan_file;
  std::vector<std::string> collect;
  std::uint64_t first_seed = 1;
  std::string seeds;  // a named seed set (eval/plan.h), sets first_seed and trials; empty: none
  bool trials_given = false, first_seed_given = false;
  std::optional<int> max_actions;  // unset: the run's
  std::string scenario;
  int bench_frames = 0;
  std::string run_command;
  bool quiet = false;
};

constexpr const char* kFailureFile = "eval_failure.txt";  // a failed trial's reason

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted = true; }

// A trial's summary, a bench report or a results.csv to collect (64 MiB: some 200,000 rows).
std::string ReadFile(const fs::path& path) { return ReadTextFile(path, std::uintmax_t{64} << 20); }

std::string SelfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot resolve /proc/self/exe: " + ec.message());
  return p.string();
}

std::string Machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int cpus = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++cpus;
    if (model.empty() && line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
    }
  }
  if (model.empty()) model = "unknown CPU";
  return model + ", " + std::to_string(cpus) + " logical CPUs (" +
         std::to_string(std::thread::hardware_concurrency()) + " available to this process)";
}

// The source tree's commit at the time of the eval, "-dirty" with uncommitted changes, when this
// is the build tree's executable; empty when git or the tree is not there. An installed copy
// states its version only: its source tree may be gone or moved on.
std::string SourceVersion() {
#ifdef PUSHGRASP_SOURCE_DIR
  std::error_code ec;
  if (!fs::equivalent("/proc/self/exe", PUSHGRASP_BUILD_EXE, ec)) {
    return "pushgrasp " PUSHGRASP_VERSION " (installed)";
  }
  const std::string dir = PUSHGRASP_SOURCE_DIR;
  const auto run = [](const std::string& cmd) {
    std::string out;
    if (FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r")) {
      char buf[256];
      while (std::fgets(buf, sizeof buf, p)) out += buf;
      if (pclose(p) != 0) return std::string();
    }
    return out;
  };
  std::string hash = run("git -C '" + dir + "' rev-parse --short=12 HEAD");
  while (!hash.empty() && (hash.back() == '\n' || hash.back() == ' ')) hash.pop_back();
  if (hash.empty()) return "";
  const std::string dirty =
      run("git -C '" + dir + "' status --porcelain --untracked-files=no -- . ':!docs/RESULTS.md'");
  return hash + (dirty.empty() ? "" : "-dirty") + " (source tree " + dir + ")";
#else
  return "";
#endif
}

// The last non-empty line of a file (a failed trial's message), at most 300 characters.
std::string LastLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    for (char& c : line) c = c == '\r' ? ' ' : c;
    if (line.find_first_not_of(' ') != std::string::npos) last = line;
  }
  return last.size() > 300 ? last.substr(0, 300) + "..." : last;
}

// A child process in its own process group (so a timeout can kill all it started) with
// stdout/stderr to files. It dies with this process even when this one is SIGKILLed
// (PR_SET_PDEATHSIG), so a killed eval leaves no trial or bench running behind it.
pid_t Spawn(const std::string& exe, const std::vector<std::string>& args, const fs::path& out,
            const fs::path& err) {
  std::vector<std::string> words = {exe};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string out_s = out.string(), err_s = err.string();
  int report[2];  // the child writes errno here when it cannot start; closed on exec
  if (pipe2(report, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("cannot start ") + exe +
                             ": pipe: " + std::strerror(errno));
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int e = errno;
    close(report[0]);
    close(report[1]);
    throw std::runtime_error("cannot start " + exe + ": fork: " + std::strerror(e));
  }
  if (pid == 0) {  // only async-signal-safe calls from here on
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP}) sigaction(s, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int in = open("/dev/null", O_RDONLY);
    const int o = open(out_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in >= 0 && o >= 0 && e >= 0 && dup2(in, STDIN_FILENO) >= 0 && dup2(o, STDOUT_FILENO) >= 0 &&
        dup2(e, STDERR_FILENO) >= 0) {
      execv(exe.c_str(), argv.data());
    }
    const int code = errno;
    (void)!write(report[1], &code, sizeof code);
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so that a kill(-pid) right after this cannot miss the group
  close(report[1]);
  int code = 0;
  ssize_t n;
  while ((n = read(report[0], &code, sizeof code)) < 0 && errno == EINTR) {
  }
  close(report[0]);
  if (n > 0) {
    while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
    throw std::runtime_error("cannot start " + exe + ": " + std::strerror(code));
  }
  return pid;
}

// ^C and SIGTERM set g_interrupted while it lives; the waits below poll it.
class InterruptGuard {
 public:
  InterruptGuard() {
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

constexpr const char* kInterrupted =
    "interrupted; the finished trials are kept: run the same command again to resume";

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

// A complete summary.json of the trial, or nullopt (missing, partial, corrupt).
std::optional<eval::TrialResult> FinishedResult(const eval::Trial& trial, const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  if (!fs::exists(summary)) return std::nullopt;
  try {
    return eval::ResultFromSummary(trial.id, ReadFile(summary), summary.string());
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// A reused trial must have run what this eval asks for.
void CheckMatches(const eval::Trial& trial, const eval::TrialResult& r, const fs::path& dir,
                  const std::string& camera) {
  if (r.scenario != trial.scenario || r.camera != camera) {
    throw std::invalid_argument(dir.string() + ": this trial ran scenario '" + r.scenario +
                                "' with camera '" + r.camera + "', this eval asks for '" +
                                trial.scenario + "' with '" + camera +
                                "'; use another --out or remove the folder");
  }
}

fs::path ConfigPath(const fs::path& out, const eval::Trial& t) {
  return fs::absolute(out / "configs" / (t.variant + ".yaml"));
}

void WriteConfigs(const fs::path& out, const eval::Plan& plan) {
  for (const eval::Trial& t : plan.trials) {
    if (t.config_yaml.empty()) continue;
    const fs::path p = ConfigPath(out, t);
    fs::create_directories(p.parent_path());
    WriteTextFile(
        p, "# pushgrasp eval: variant " + t.experiment + "/" + t.variant + "\n" + t.config_yaml);
  }
}

struct Progress {
  bool quiet = false;
  bool tty = isatty(STDERR_FILENO) != 0;
  Clock::time_point t0 = Clock::now();
  void Show(int done, int total, int failed, int reused, int running, double eta_s,
            const std::string& last) const {
    if (quiet) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "eval: %d/%d done (%d failed, %d reused) | %d running | %s elapsed | ETA %s",
                  done, total, failed, reused, running, Duration(elapsed).c_str(),
                  Duration(eta_s).c_str());
    if (tty) {
      std::fprintf(stderr, "\r%s%s   ", buf, last.empty() ? "" : (" | " + last).c_str());
    } else if (!last.empty()) {
      std::fprintf(stderr, "%s | %s\n", buf, last.c_str());
    }
  }
  void End() const {
    if (!quiet && tty) std::fprintf(stderr, "\n");
  }
};

struct RunStats {
  int reused = 0, ran = 0, failed = 0;
};

// Runs the trials not finished yet, up to `jobs` at a time; returns every trial's result in plan
// order.
std::vector<eval::TrialResult> RunTrials(const EvalOptions& o, const eval::Plan& plan,
                                         const fs::path& out, const std::string& exe,
                                         RunStats* stats) {
  const int total = static_cast<int>(plan.trials.size());
  std::vector<std::optional<eval::TrialResult>> results(plan.trials.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    const eval::Trial& t = plan.trials[i];
    const fs::path dir = out / "trials" / t.id;
    if (auto r = FinishedResult(t, dir)) {
      CheckMatches(t, *r, dir, o.camera);
      results[i] = *r;
      ++stats->reused;
    } else {
      todo.push_back(i);
    }
  }
  struct Running {
    std::size_t index;
    pid_t pid;
    Clock::time_point start;
    bool timed_out = false;
  };
  std::vector<Running> running;
  std::size_t next = 0;
  int done = stats->reused;
  double run_seconds = 0.0;  // of the trials finished in this process
  Progress progress;
  progress.quiet = o.quiet;
  const auto eta = [&] {
    if (stats->ran == 0) return std::nan("");
    const double mean = run_seconds / stats->ran;
    const double left = static_cast<double>(todo.size() - next) + 0.5 * running.size();
    return mean * left / std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  };
  progress.Show(done, total, 0, stats->reused, 0, eta(), todo.empty() ? "" : "starting");

  const InterruptGuard interrupts;

  while (next < todo.size() || !running.empty()) {
    if (g_interrupted) {
      for (const Running& r : running) kill(-r.pid, SIGKILL);
      for (const Running& r : running) waitpid(r.pid, nullptr, 0);
      progress.End();
      throw std::runtime_error(kInterrupted);
    }
    while (static_cast<int>(running.size()) < o.jobs && next < todo.size()) {
      const std::size_t i = todo[next++];
      const eval::Trial& t = plan.trials[i];
      const fs::path dir = out / "trials" / t.id;
      fs::remove_all(dir);  // a partial folder of an interrupted run
      fs::create_directories(dir);
      const std::vector<std::string> args =
          eval::TrialArgv(t, ConfigPath(out, t).string(), fs::absolute(dir).string());
      running.push_back(
          {i, Spawn(exe, args, dir / "stdout.txt", dir / "stderr.txt"), Clock::now()});
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      const auto now = Clock::now();
      for (Running& r : running) {
        if (!r.timed_out && o.timeout_s > 0 &&
            std::chrono::duration<double>(now - r.start).count() > o.timeout_s) {
          kill(-r.pid, SIGKILL);  // the whole process group
          r.timed_out = true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const auto it = std::find_if(running.begin(), running.end(),
                                 [&](const Running& r) { return r.pid == pid; });
    if (it == running.end()) continue;  // not one of ours
    const Running r = *it;
    running.erase(it);
    kill(-r.pid, SIGKILL);  // anything the trial left behind in its group
    const eval::Trial& t = plan.trials[r.index];
    const fs::path dir = out / "trials" / t.id;
    const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
    std::string reason;
    if (r.timed_out) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "timeout after %g s (process group killed)", o.timeout_s);
      reason = buf;
    } else if (WIFSIGNALED(status)) {
      reason = "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
               strsignal(WTERMSIG(status)) + ")";
    } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
      reason = "exit code " + std::to_string(WEXITSTATUS(status));
      const std::string msg = LastLine(dir / "stderr.txt");
      if (!msg.empty()) reason += ": " + msg;
    } else {
      try {
        results[r.index] = eval::ResultFromSummary(t.id, ReadFile(dir / "summary.json"),
                                                   (dir / "summary.json").string());
      } catch (const std::exception& e) {
        reason = std::string("exit code 0 but ") + e.what();
      }
    }
    if (!reason.empty()) {
      eval::TrialResult f = eval::FailedResult(t.id, reason);
      f.scenario = t.scenario;
      f.camera = o.camera;
      results[r.index] = f;
      WriteTextFile(dir / kFailureFile, reason + "\n");
      ++stats->failed;
    }
    ++stats->ran;
    ++done;
    run_seconds += seconds;
    char last[400];
    std::snprintf(last, sizeof last, "%s %s (%.0f s)", t.id.c_str(),
                  reason.empty() ? "ok" : ("FAILED: " + reason).c_str(), seconds);
    progress.Show(done, total, stats->failed, stats->reused, static_cast<int>(running.size()),
                  eta(), last);
  }
  progress.End();
  std::vector<eval::TrialResult> out_results;
  for (auto& r : results) out_results.push_back(*r);
  return out_results;
}

int BenchFrames(const EvalOptions& o, const std::string& camera) {
  if (o.bench_frames > 0) return o.bench_frames;
  return static_cast<int>(std::lround(30.0 * sim::CameraPreset(camera).fps));  // 30 s of frames
}

std::vector<std::string> BenchArgs(const EvalOptions& o, const std::string& camera) {
  return {"bench", "--camera", camera, "--frames", std::to_string(BenchFrames(o, camera)),
          "--json"};
}

// E3: one `pushgrasp bench --json` per camera, alone (no trial running), bench/<camera>.json.
void RunBench(const EvalOptions& o, const fs::path& out, const std::string& exe,
              std::vector<std::string>* notes) {
  const InterruptGuard interrupts;
  const fs::path dir = out / "bench";
  fs::create_directories(dir);
  for (const std::string& camera : sim::CameraPresetNames()) {
    const fs::path file = dir / (camera + ".json");
    if (fs::exists(file)) {
      try {
        eval::TimingRowsFromBench(json::parse(ReadFile(file)), file.string());
        continue;  // finished before: resume
      } catch (const std::exception&) {
      }
    }
    if (!o.quiet) {
      std::fprintf(stderr, "eval: E3 bench, camera %s, %d frames\n", camera.c_str(),
                   BenchFrames(o, camera));
    }
    const fs::path tmp = dir / (camera + ".json.tmp");
    const pid_t pid = Spawn(exe, BenchArgs(o, camera), tmp, dir / (camera + ".stderr.txt"));
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (g_interrupted) {
        kill(-pid, SIGKILL);
        while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
        }
        fs::remove(tmp);
        throw std::runtime_error(kInterrupted);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(-pid, SIGKILL);  // anything the bench left behind in its group
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      fs::rename(tmp, file);
    } else {
      notes->push_back("E3 bench of camera " + camera + " failed (" +
                       (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                            : "exit code " + std::to_string(WEXITSTATUS(status))) +
                       "): " + LastLine(dir / (camera + ".stderr.txt")));
    }
  }
}

// Table I rows of every bench/<camera>.json under `dirs`; `frames` is the largest frame count.
std::vector<eval::TimingRow> ReadBench(const std::vector<fs::path>& dirs, int* frames) {
  std::vector<eval::TimingRow> rows;
  *frames = 0;
  for (const fs::path& d : dirs) {
    for (const std::string& camera : sim::CameraPresetNames()) {
      const fs::path file = d / "bench" / (camera + ".json");
      if (!fs::exists(file)) continue;
      json j;
      try {
        j = json::parse(ReadFile(file));
      } catch (const json::parse_error& e) {
        throw IoError(file.string() + ": not valid JSON (" + e.what() + ")");
      }
      for (const eval::TimingRow& r : eval::TimingRowsFromBench(j, file.string())) {
        rows.push_back(r);
        *frames = std::max(*frames, r.frames);
      }
    }
  }
  return rows;
}

std::string Label(const std::string& experiment, const std::string& variant) {
  std::string s = (experiment == "ablations" ? "" : experiment + " ") + variant;
  for (char& c : s)
    c = c == '_' ? ' ' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> WritePlots(const fs::path& out,
                                    const std::vector<eval::TrialResult>& results,
                                    const std::vector<eval::TimingRow>& timing) {
  const std::vector<eval::GroupSummary> groups = eval::Aggregate(results);
  std::vector<std::string> written;
  const fs::path dir = out / "plots";
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const RgbImage& img) {
    WritePngRgb(dir / name, img);
    written.push_back("plots/" + name);
  };
  // Stones collected and actions per trial, E1 and the ablations, beside the paper.
  std::vector<std::string> cats;
  viz::BarSeries stones{"MEASURED", viz::kBlue, {}, {}, {}};
  viz::BarSeries stones_paper{"PAPER", viz::kRed, {}, {}, {}};
  viz::BarSeries grasps{"GRASPS", viz::kBlue, {}, {}, {}},
      pushes{"PUSHES", viz::kGreen, {}, {}, {}};
  viz::BarSeries grasps_paper{"PAPER GRASPS", viz::kRed, {}, {}, {}};
  viz::BarSeries pushes_paper{"PAPER PUSHES", viz::kYellow, {}, {}, {}};
  for (const eval::GroupSummary& g : groups) {
    if (g.experiment != "e1" && g.experiment != "ablations") continue;
    cats.push_back(Label(g.experiment, g.variant));
    stones.values.push_back(g.stones_collected.mean);
    stones.low.push_back(g.stones_collected.ci_low);
    stones.high.push_back(g.stones_collected.ci_high);
    const bool e1_push = g.experiment == "e1" && g.variant == "push";
    const bool e1_no_push = g.experiment == "e1" && g.variant == "no_push";
    stones_paper.values.push_back(e1_push ? 5.0 : e1_no_push ? 1.4 : eval::kNaN);
    grasps.values.push_back(g.grasps.mean);
    pushes.values.push_back(g.pushes.mean);
    grasps_paper.values.push_back(e1_push ? 11.0 : eval::kNaN);
    pushes_paper.values.push_back(e1_push ? 1.6 : e1_no_push ? 0.0 : eval::kNaN);
  }
  if (!cats.empty()) {
    viz::PlotParams p;
    p.width = std::max(800, 150 * static_cast<int>(cats.size()));
    p.title = "E1 AND ABLATIONS: STONES COLLECTED PER TRIAL - MEAN AND 95 % CI";
    p.y_label = "STONES";
    write("e1_stones.png", viz::RenderBarChart(cats, {stones, stones_paper}, p));
    p.title = "E1 AND ABLATIONS: ACTIONS PER TRIAL - MEAN";
    p.y_label = "ACTIONS";
    write("e1_actions.png",
          viz::RenderBarChart(cats, {grasps, grasps_paper, pushes, pushes_paper}, p));
  }
  // Stones collected by seed, one line per variant.
  std::map<std::string, viz::PlotSeries> by_seed;
  const viz::Rgb colours[] = {viz::kBlue,      viz::kRed,      viz::kGreen,
                              viz::kYellow,    {140, 60, 200}, {0, 160, 160},
                              {120, 120, 120}, {200, 110, 0},  {0, 0, 0}};
  for (const eval::TrialResult& r : results) {
    if (!r.ok) continue;
    const std::string name = Label(r.experiment, r.variant);
    auto [it, fresh] = by_seed.try_emplace(name);
    if (fresh) {
      it->second.name = name;
      it->second.colour = colours[(by_seed.size() - 1) % std::size(colours)];
    }
    it->second.x.push_back(static_cast<double>(r.seed));
    it->second.y.push_back(r.stones_collected);
  }
  if (!by_seed.empty()) {
    std::vector<viz::PlotSeries> series;
    for (auto& [_, s] : by_seed) series.push_back(s);
    viz::PlotParams p;
    p.title = "STONES COLLECTED BY SEED";
    p.x_label = "SEED";
    p.y_label = "STONES";
    write("stones_by_seed.png", viz::RenderLinePlot(series, p));
  }
  // E2: rates per side.
  std::vector<std::string> sides;
  viz::BarSeries success{"SUCCESS", viz::kGreen, {}, {}, {}};
  viz::BarSeries border{"BORDER PUSH USED", viz::kBlue, {}, {}, {}};
  viz::BarSeries heavy{"MARKED TOO HEAVY", viz::kRed, {}, {}, {}};
  for (const eval::GroupSummary& g : groups) {
    if (g.experiment != "e2") continue;
    sides.push_back(Label("", g.variant).substr(1));
    success.values.push_back(100 * g.completion_rate);
    border.values.push_back(100 * g.border_push_rate);
    heavy.values.push_back(100 * g.too_heavy_rate);
  }
  if (!sides.empty()) {
    viz::PlotParams p;
    p.title = "E2 BOULDER: SHARE OF TRIALS";
    p.y_label = "% OF TRIALS";
    write("e2_boulder.png", viz::RenderBarChart(sides, {success, border, heavy}, p));
  }
  // E3: per-hypothesis time per camera, both backends and the paper's PC.
  if (!timing.empty()) {
    static const std::map<std::string, double> kPaper = {
        {"A", 3.00}, {"S_H", 3.49}, {"S_M", 2.25}, {"S_L", 2.50}};
    std::vector<std::string> cams;
    viz::BarSeries org{"ORGANIZED", viz::kBlue, {}, {}, {}}, pcl{"PCL", viz::kGreen, {}, {}, {}};
    viz::BarSeries paper{"PAPER PC", viz::kRed, {}, {}, {}};
    for (const eval::TimingRow& t : timing) {
      auto c = std::find(cams.begin(), cams.end(), t.camera);
      if (c == cams.end()) {
        cams.push_back(t.camera);
        org.values.push_back(eval::kNaN);
        pcl.values.push_back(eval::kNaN);
        const auto p = kPaper.find(t.camera);
        paper.values.push_back(p == kPaper.end() ? eval::kNaN : p->second);
        c = cams.end() - 1;
      }
      const std::size_t k = static_cast<std::size_t>(c - cams.begin());
      (t.backend == "pcl" ? pcl : org).values[k] = t.per_hypothesis_ms;
    }
    for (std::string& c : cams) std::replace(c.begin(), c.end(), '_', '-');
    viz::PlotParams p;
    p.title = "E3: S1 AND S2 TIME PER GRASP HYPOTHESIS";
    p.y_label = "MS PER HYPOTHESIS";
    write("e3_per_hypothesis.png", viz::RenderBarChart(cams, {org, pcl, paper}, p));
  }
  return written;
}

std::string EvalCommandLine(const EvalOptions& o) {
  std::vector<std::string> w = {"pushgrasp", "eval"};
  for (const std::string& e : o.experiments) w.insert(w.end(), {"--experiment", e});
  if (!o.seeds.empty()) w.insert(w.end(), {"--seeds", o.seeds});
  if (o.seeds.empty() || o.trials_given) w.insert(w.end(), {"--trials", std::to_string(o.trials)});
  w.insert(w.end(), {"--jobs", std::to_string(o.jobs), "--camera", o.camera});
  if (o.backend != "organized") w.insert(w.end(), {"--backend", o.backend});
  if (o.seeds.empty() && o.first_seed != 1) {
    w.insert(w.end(), {"--first-seed", std::to_string(o.first_seed)});
  }
  if (o.max_actions) w.insert(w.end(), {"--max-actions", std::to_string(*o.max_actions)});
  if (!o.scenario.empty()) w.insert(w.end(), {"--scenario", o.scenario});
  if (o.bench_frames > 0) w.insert(w.end(), {"--bench-frames", std::to_string(o.bench_frames)});
  char t[32];
  std::snprintf(t, sizeof t, "%g", o.timeout_s);
  w.insert(w.end(), {"--timeout", t, "--out", o.out});
  return eval::JoinCommand(w);
}

// The source tree's version when the eval started (read once: the tree may change during a long
// eval).
const std::string& StartVersion() {
  static const std::string version = SourceVersion();
  return version;
}

// The failure analysis (eval/failures.h) of every trial that ran, from the log.jsonl in its folder
// (trial_dirs: trial id -> folder); a trial without an analysable log gets a note.
std::vector<eval::AnalysedTrial> AnalyseTrials(const std::vector<eval::TrialResult>& results,
                                               const std::map<std::string, fs::path>& trial_dirs,
                                               std::vector<std::string>* notes) {
  std::vector<eval::AnalysedTrial> analysed;
  std::vector<std::string> skipped;
  for (const eval::TrialResult& r : results) {
    const auto it = trial_dirs.find(r.id);
    if (!r.ok || it == trial_dirs.end()) continue;
    const fs::path log = it->second / "log.jsonl";
    try {
      eval::AnalysedTrial t{
          r.id, r.experiment, r.variant, r.seed,
          eval::AnalyseLog(ReadTextFile(log, std::uintmax_t{512} << 20), log.string())};
      analysed.push_back(std::move(t));
    } catch (const std::exception& e) {
      skipped.push_back(r.id + " (" + e.what() + ")");
    }
  }
  if (!skipped.empty()) {
    std::string n = "failure analysis: " + std::to_string(skipped.size()) +
                    " trial(s) left out, their log cannot be analysed: " + skipped.front();
    if (skipped.size() > 1) n += " and " + std::to_string(skipped.size() - 1) + " more";
    notes->push_back(n);
  }
  return analysed;
}

void WriteOutputs(const fs::path& out, std::vector<eval::TrialResult> results,
                  const std::vector<eval::TimingRow>& timing, int bench_frames,
                  const std::vector<std::string>& commands, std::vector<std::string> notes,
                  const std::map<std::string, fs::path>& trial_dirs) {
  eval::SortResults(&results);
  fs::create_directories(out);
  WriteTextFile(out / "results.csv", eval::WriteResultsCsv(results));
  const std::vector<eval::AnalysedTrial> analysed = AnalyseTrials(results, trial_dirs, &notes);
  WriteTextFile(out / "failures.csv", eval::WriteFailuresCsv(analysed));
  eval::ReportInput in;
  in.results = results;
  in.timing = timing;
  in.bench_frames = bench_frames;
  in.machine = Machine();
  in.version = StartVersion();
  in.commands = commands;
  in.plots = WritePlots(out, results, timing);
  in.failure_tables = eval::RenderFailureTables(analysed);
  std::string md = eval::RenderReport(in);
  if (!notes.empty()) {
    md += "## Notes\n\n";
    for (const std::string& n : notes) md += "- " + n + "\n";
  }
  WriteTextFile(out / "report.md", md);
}

eval::PlanParams ToPlanParams(const EvalOptions& o) {
  eval::PlanParams p;
  p.experiments = o.experiments;
  p.trials = o.trials;
  p.first_seed = o.first_seed;
  p.camera = o.camera;
  p.backend = o.backend;
  p.max_actions = o.max_actions.value_or(0);
  return p;
}

eval::Plan MakeEvalPlan(const EvalOptions& o) {
  if (o.jobs < 1) throw std::invalid_argument("--jobs must be >= 1, got " + std::to_string(o.jobs));
  if (!(o.timeout_s >= 0)) throw std::invalid_argument("--timeout must be >= 0 (0: none)");
  if (o.bench_frames < 0) throw std::invalid_argument("--bench-frames must be >= 0 (0: 30 s)");
  if (o.max_actions && *o.max_actions < 1) {
    throw std::invalid_argument("--max-actions must be >= 1, got " +
                                std::to_string(*o.max_actions));
  }
  if (!o.scenario.empty()) {  // refused now, not by every trial
    try {
      sim::ResolveScenario(o.scenario);
    } catch (const sim::ScenarioError& e) {
      throw std::invalid_argument(std::string("--scenario: ") + e.what());
    }
  }
  eval::Plan plan = eval::MakePlan(ToPlanParams(o));
  if (!o.scenario.empty()) {
    for (eval::Trial& t : plan.trials) {
      t.scenario = o.scenario;
      const auto it = std::find(t.run_args.begin(), t.run_args.end(), "--scenario");
      *(it + 1) = o.scenario;
    }
  }
  return plan;
}

int WritePlan(const EvalOptions& o) {
  const eval::Plan plan = MakeEvalPlan(o);
  const fs::path out = fs::absolute(o.out);
  const std::string exe = o.run_command.empty() ? SelfExe() : fs::absolute(o.run_command).string();
  fs::create_directories(out / "trials");
  WriteConfigs(out, plan);
  std::string text;
  for (const eval::Trial& t : plan.trials) {
    const fs::path dir = out / "trials" / t.id;
    std::vector<std::string> words;
    if (o.timeout_s > 0) {
      char s[32];
      std::snprintf(s, sizeof s, "%g", o.timeout_s);
      words = {"timeout", "-k", "10", s};
    }
    words.push_back(exe);
    for (const std::string& a : eval::TrialArgv(t, ConfigPath(out, t).string(), dir.string())) {
      words.push_back(a);
    }
    const std::string d = eval::ShellQuote(dir.string());
    text += "mkdir -p " + d + " && " + eval::JoinCommand(words) + " > " + d + "/stdout.txt 2> " +
            d + "/stderr.txt\n";
  }
  if (plan.bench) {
    for (const std::string& camera : sim::CameraPresetNames()) {
      std::vector<std::string> words = {exe};
      for (const std::string& a : BenchArgs(o, camera)) words.push_back(a);
      const std::string f = eval::ShellQuote((out / "bench" / camera).string());
      text += "mkdir -p " + eval::ShellQuote((out / "bench").string()) + " && " +
              eval::JoinCommand(words) + " > " + f + ".json.tmp 2> " + f + ".stderr.txt && mv " +
              f + ".json.tmp " + f + ".json\n";
    }
  }
  WriteTextFile(o.plan_file, text);
  std::printf(
      "wrote %zu command lines to %s; run them (e.g. `parallel -j %d < %s`), then\n"
      "pushgrasp eval --collect %s\n",
      plan.trials.size() + (plan.bench ? sim::CameraPresetNames().size() : 0), o.plan_file.c_str(),
      o.jobs, o.plan_file.c_str(), out.string().c_str());
  return kExitOk;
}

void PrintSummary(const std::vector<eval::TrialResult>& results, const RunStats& stats,
                  bool collected, const fs::path& out) {
  for (const eval::GroupSummary& g : eval::Aggregate(results)) {
    std::printf("%-28s %2d trials%s: all collected %s, stones %s, grasps %s, pushes %s\n",
                (g.experiment + "/" + g.variant).c_str(), g.trials,
                g.failed ? (" (" + std::to_string(g.failed) + " failed)").c_str() : "",
                eval::Percent(g.completion_rate).c_str(),
                eval::MeanCi(g.stones_collected, 2).c_str(), eval::Fixed(g.grasps.mean, 1).c_str(),
                eval::Fixed(g.pushes.mean, 1).c_str());
  }
  if (collected) {
    std::printf("trials: %zu collected (%d failed)\n", results.size(), stats.failed);
  } else {
    std::printf("trials: %zu (%d reused, %d run, %d failed)\n", results.size(), stats.reused,
                stats.ran, stats.failed);
  }
  std::printf("results: %s\nreport: %s\n", (out / "results.csv").string().c_str(),
              (out / "report.md").string().c_str());
}

// Option errors are usage errors (exit code 2), found before anything runs.
void ValidateOptions(const EvalOptions& o) {
  if (!o.collect.empty()) {
    if (!o.plan_file.empty())
      throw std::invalid_argument("--collect and --plan exclude each other");
    return;
  }
  if (o.out.empty()) throw std::invalid_argument("--out is required (the eval's folder)");
  MakeEvalPlan(o);
  CheckOutputDir("--out", o.out);
  if (!o.plan_file.empty()) {
    const fs::path plan = fs::absolute(o.plan_file);
    CheckOutputDir("--plan's folder", plan.parent_path());
  }
}

// The options with --seeds resolved into --first-seed and --trials (--trials N: the set's first
// N seeds).
EvalOptions WithSeeds(EvalOptions o) {
  if (o.seeds.empty()) return o;
  if (!o.collect.empty()) throw std::invalid_argument("--seeds and --collect exclude each other");
  if (o.first_seed_given)
    throw std::invalid_argument("--seeds and --first-seed exclude each other");
  const eval::SeedSet set = eval::ResolveSeedSet(o.seeds);
  if (o.trials_given && o.trials > set.count) {
    throw std::invalid_argument("--trials " + std::to_string(o.trials) + " is more than the " +
                                std::to_string(set.count) + " seeds of --seeds " + o.seeds);
  }
  o.first_seed = set.first;
  if (!o.trials_given) o.trials = set.count;
  return o;
}

int RunEval(const EvalOptions& options) {
  StartVersion();
  EvalOptions o;
  try {
    o = WithSeeds(options);
    ValidateOptions(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pushgrasp eval: %s\n", e.what());
    return kExitUsage;
  }
  if (!o.collect.empty()) {
    std::vector<eval::TrialResult> results;
    std::map<std::string, fs::path> seen, analyse_dirs;
    std::vector<fs::path> dirs;
    for (const std::string& d : o.collect) {
      const fs::path dir(d);
      if (fs::is_regular_file(dir) && dir.extension() == ".csv") {  // an eval's results.csv
        for (eval::TrialResult& r : eval::ReadResultsCsv(ReadFile(dir), dir.string())) {
          eval::ParseTrialId(r.id);
          if (const auto [it, fresh] = seen.emplace(r.id, dir); !fresh) {
            throw std::invalid_argument("trial " + r.id + " is in both " + it->second.string() +
                                        " and " + dir.string());
          }
          results.push_back(std::move(r));
        }
        continue;
      }
      if (!fs::is_directory(dir)) {
        throw IoError(d + ": no such directory or results.csv file (--collect)");
      }
      dirs.push_back(dir);
      std::vector<fs::path> trial_dirs;
      if (fs::exists(dir / "summary.json")) {
        trial_dirs.push_back(dir);
      } else {
        const fs::path base = fs::is_directory(dir / "trials") ? dir / "trials" : dir;
        for (const auto& e : fs::directory_iterator(base)) {
          if (e.is_directory()) trial_dirs.push_back(e.path());
        }
      }
      std::sort(trial_dirs.begin(), trial_dirs.end());
      for (const fs::path& t : trial_dirs) {
        const std::string id = fs::absolute(t).lexically_normal().filename().string();
        try {
          eval::ParseTrialId(id);
        } catch (const std::invalid_argument&) {
          if (t == dir) throw;
          continue;  // not a trial folder (plots, configs, bench)
        }
        if (const auto [it, fresh] = seen.emplace(id, t); !fresh) {
          throw std::invalid_argument("trial " + id + " is in both " + it->second.string() +
                                      " and " + t.string());
        }
        analyse_dirs[id] = t;
        const fs::path summary = t / "summary.json";
        if (fs::exists(summary)) {
          results.push_back(eval::ResultFromSummary(id, ReadFile(summary), summary.string()));
        } else {
          std::string reason = fs::exists(t / kFailureFile)
                                   ? LastLine(t / kFailureFile)
                                   : "no summary.json (not run, still running or interrupted)";
          results.push_back(eval::FailedResult(id, reason));
        }
      }
    }
    if (results.empty()) {
      throw std::invalid_argument(
          "--collect: no trial folders (<experiment>-<variant>-s<seed>) in " + o.collect.front());
    }
    int frames = 0;
    const std::vector<eval::TimingRow> timing = ReadBench(dirs, &frames);
    if (o.out.empty() && !fs::is_directory(o.collect.front())) {
      throw std::invalid_argument("--out is required when the first --collect is a file");
    }
    const fs::path out = o.out.empty() ? fs::path(o.collect.front()) : fs::path(o.out);
    std::vector<std::string> cmd = {"pushgrasp", "eval", "--collect"};
    cmd.insert(cmd.end(), o.collect.begin(), o.collect.end());
    if (!o.out.empty()) cmd.insert(cmd.end(), {"--out", o.out});
    WriteOutputs(out, results, timing, frames, {eval::JoinCommand(cmd)}, {}, analyse_dirs);
    RunStats stats;
    stats.reused = static_cast<int>(results.size());
    for (const eval::TrialResult& r : results) stats.failed += !r.ok;
    PrintSummary(results, stats, true, out);
    return stats.failed ? kExitFailure : kExitOk;
  }
  if (!o.plan_file.empty()) return WritePlan(o);

  const eval::Plan plan = MakeEvalPlan(o);
  const fs::path out(o.out);
  const std::string exe = o.run_command.empty() ? SelfExe() : fs::absolute(o.run_command).string();
  if (access(exe.c_str(), X_OK) != 0) throw IoError(exe + ": not an executable (--run-command)");
  fs::create_directories(out / "trials");
  WriteConfigs(out, plan);
  RunStats stats;
  std::vector<eval::TrialResult> results = RunTrials(o, plan, out, exe, &stats);
  std::vector<std::string> notes;
  std::vector<eval::TimingRow> timing;
  int frames = 0;
  if (plan.bench) {
    RunBench(o, out, exe, &notes);
    timing = ReadBench({out}, &frames);
  }
  std::map<std::string, fs::path> trial_dirs;
  for (const eval::Trial& t : plan.trials) trial_dirs[t.id] = out / "trials" / t.id;
  WriteOutputs(out, results, timing, frames, {EvalCommandLine(o)}, notes, trial_dirs);
  PrintSummary(results, stats, false, out);
  if (stats.failed || !notes.empty()) {
    std::fprintf(stderr, "pushgrasp eval: %d trial(s) failed%s; see %s\n", stats.failed,
                 notes.empty() ? "" : ", the bench failed", (out / "report.md").c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "The paper's experiments (section IV) as `pushgrasp run` trials, one process per trial,\n"
      "up to --jobs at a time, each seeded from its index (seed = --first-seed + index, or the\n"
      "--seeds set: tuning 1-20 for tuning, validation 1001-1020 for claims), each in\n"
      "DIR/trials/<experiment>-<variant>-s<seed>/, with a per-trial --timeout. Writes\n"
      "DIR/results.csv (one row per trial), DIR/report.md (the measured tables beside the\n"
      "paper's, every failed grasp and push by cause), DIR/failures.csv (one row per failed\n"
      "action, from each trial's log.jsonl and the simulator's truth) and DIR/plots/*.png.\n"
      "Rerunning the same command resumes: trials with a complete\n"
      "summary.json are not run again.\n"
      "  e1         5-stone pile, with and without pushing\n"
      "  e2         a stone beside a boulder: near, far, line\n"
      "  e3         Table I: `pushgrasp bench --json` for A, S_H, S_M, S_L, both backends\n"
      "  ablations  no trimming, no temporal filter, no failure memory, no border push, no closer\n"
      "             look, the hand not turned toward the centre, and the full system (E1 with\n"
      "             pushing)\n"
      "  faults     the pile with faults injected into the simulated robot (run --faults), per\n"
      "             fault class and all at once, against the same seeds without faults\n"
      "  field      12 stones on a 2.4 m x 1.2 m bed, more than one view: stones collected (those\n"
      "             not beside a boulder apart), relocations, metres driven, views, times\n"
      "  all        e1, e2, e3 and ablations\n"
      "--plan FILE writes one self-contained shell command per trial instead (GNU parallel,\n"
      "Slurm); --collect DIR... aggregates trial folders into results.csv and report.md.\n"
      "Exit codes: 0 every trial ran, 1 a trial failed (crash, timeout, no summary; recorded in\n"
      "results.csv, the eval goes on) or another failure, 2 bad options, 3 unreadable input.");
  cmd->add_option("--experiment", o->experiments,
                  "e1, e2, e3, ablations, faults, field or all (repeatable)")
      ->capture_default_str();
  CLI::Option* trials =
      cmd->add_option("--trials", o->trials,
                      "seeds per variant, >= 1 (with --seeds: the set's first N seeds)")
          ->capture_default_str();
  cmd->add_option("--jobs,-j", o->jobs, "trials run at the same time, >= 1")->capture_default_str();
  cmd->add_option("--camera", o->camera, "head camera of every trial: A, S_H, S_M or S_L")
      ->capture_default_str();
  cmd->add_option("--backend", o->backend, "S1 backend of every trial: organized or pcl")
      ->capture_default_str();
  cmd->add_option("--timeout", o->timeout_s,
                  "seconds a trial may take before its process group is killed (0: no limit)")
      ->capture_default_str();
  CLI::Option* first_seed =
      cmd->add_option("--first-seed", o->first_seed, "seed of trial index 0, >= 0")
          ->check(kNonNegativeSeed)
          ->capture_default_str();
  cmd->add_option("--seeds", o->seeds,
                  "a named seed set instead of --first-seed and --trials: tuning (seeds 1-20, "
                  "the parameters are tuned on these), validation (1001-1020, for claims) or "
                  "A-B; results.csv and report.md name the set of every seed");
  cmd->add_option("--max-actions", o->max_actions,
                  "action budget of every trial, >= 1 (default: the run's)");
  cmd->add_option("--scenario", o->scenario,
                  "run every trial on this scenario instead of the experiment's (quick checks)");
  cmd->add_option("--bench-frames", o->bench_frames,
                  "E3 frames per camera (default: 30 s of frames at the camera's rate)");
  cmd->add_option("--out", o->out, "the eval's folder (for --collect: default the first DIR)");
  cmd->add_option("--plan", o->plan_file,
                  "write the trials as command lines to FILE (one per line) instead of running");
  cmd->add_option("--collect", o->collect,
                  "aggregate these folders (eval folders, their trials/, or trial folders) and "
                  "results.csv files")
      ->expected(1, -1);
  cmd->add_option("--run-command", o->run_command,
                  "executable started for each trial instead of this pushgrasp (for tests)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->callback([o, trials, first_seed] {
    o->trials_given = trials->count() > 0;
    o->first_seed_given = first_seed->count() > 0;
    RunCommand("eval", [&] { return RunEval(*o); });
  });
}

}  // namespace pushgrasp::apps
