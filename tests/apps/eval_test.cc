// End-to-end tests of `pushgrasp eval`: trials as processes, resuming, determinism, failed trials,
// --plan and --collect. Real trials use the fast `single` scenario with one action; the failure
// cases use a fake trial command (fake_trial.cc).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/eval/results.h"
#include "testing/cli.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kCli = PUSHGRASP_CLI;
const std::string kFake = PUSHGRASP_FAKE_TRIAL;
// Two seeds of E1 (with and without pushing) on the one-stone scene, one action each.
const std::string kQuick = " eval --experiment e1 --scenario single --max-actions 1 --trials 2 ";

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp_eval_test_" + name);
  fs::remove_all(dir);
  return dir;
}

// results.csv without the measured-time columns (wall clock, planning time), which differ
// between two runs of the same trial; every other column must match.
std::string Deterministic(const fs::path& csv) {
  std::vector<eval::TrialResult> rows = eval::ReadResultsCsv(Read(csv), csv.string());
  for (eval::TrialResult& r : rows) r = eval::WithoutMeasuredTimes(r);
  return eval::WriteResultsCsv(rows);
}

// Whether process `pid` still runs (not gone, not a zombie) after up to a second: SIGKILL and the
// reaping of an orphan take a moment.
bool AliveAfterASecond(int pid) {
  for (int i = 0; i < 50; ++i) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string pid_s, comm, state;
    if (!(stat >> pid_s >> comm >> state) || state == "Z") return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// With stderr on stdout.
testing::CliRun RunAll(const std::string& args) {
  return testing::RunCli("(" + kCli + args + " 2>&1)");
}

class EvalTest : public ::testing::Test {
 protected:
  // One uninterrupted eval of real trials, shared by the tests of this process that compare
  // against it (CTest runs each test in its own process, maybe at the same time: one folder each).
  static void SetUpTestSuite() {
    reference_ = new fs::path(Fresh("reference_" + std::to_string(getpid())));
    reference_run_ = new testing::CliRun(
        testing::RunCli(kCli + kQuick + "--jobs 2 --quiet --out " + reference_->string()));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*reference_);
    delete reference_;
    delete reference_run_;
  }
  static fs::path* reference_;
  static testing::CliRun* reference_run_;
};
fs::path* EvalTest::reference_ = nullptr;
testing::CliRun* EvalTest::reference_run_ = nullptr;

TEST_F(EvalTest, RunsEveryTrialAsAProcessAndWritesTheResults) {
  ASSERT_EQ(reference_run_->code, 0) << reference_run_->out;
  EXPECT_THAT(reference_run_->out, HasSubstr("trials: 4 (0 reused, 4 run, 0 failed)"));
  const std::vector<eval::TrialResult> rows =
      eval::ReadResultsCsv(Read(*reference_ / "results.csv"), "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const eval::TrialResult& r : rows) {
    EXPECT_TRUE(r.ok) << r.id << ": " << r.reason;
    EXPECT_EQ(r.scenario, "single");
    EXPECT_EQ(r.stones_total, 1);
    EXPECT_LE(r.actions, 1);
    EXPECT_TRUE(fs::exists(*reference_ / "trials" / r.id / "log.jsonl")) << r.id;
  }
  EXPECT_EQ(rows[0].id, "e1-push-s001");
  EXPECT_EQ(rows[3].id, "e1-no_push-s002");
  // The no-push variant ran with pushing off.
  EXPECT_THAT(Read(*reference_ / "trials/e1-no_push-s001/config.yaml"), HasSubstr("push: false"));
  const std::string report = Read(*reference_ / "report.md");
  EXPECT_THAT(report, HasSubstr("## E1 collection"));
  EXPECT_THAT(report, HasSubstr("e1-no_push-s002"));
  EXPECT_TRUE(fs::exists(*reference_ / "plots/e1_stones.png"));
  // Every trial's log was analysed: a table of the four trials' actions (one each at most), no
  // note of a log left out, and failures.csv with its header.
  EXPECT_THAT(report, HasSubstr("## Failure analysis"));
  EXPECT_THAT(report, HasSubstr("| trials analysed | | 2 | 2 |"));
  EXPECT_THAT(report, ::testing::Not(HasSubstr("left out")));
  EXPECT_THAT(Read(*reference_ / "failures.csv"), ::testing::StartsWith("id,experiment,variant,"));
}

TEST_F(EvalTest, TwoEvalsWithTheSameSeedsGiveIdenticalPerTrialResults) {
  ASSERT_EQ(reference_run_->code, 0) << reference_run_->out;
  const fs::path again = Fresh("again");
  ASSERT_EQ(testing::RunCli(kCli + kQuick + "--jobs 1 --quiet --out " + again.string()).code, 0);
  EXPECT_EQ(Deterministic(again / "results.csv"), Deterministic(*reference_ / "results.csv"));
}

TEST_F(EvalTest, ResumingAnInterruptedEvalRunsOnlyTheMissingTrials) {
  ASSERT_EQ(reference_run_->code, 0) << reference_run_->out;
  const fs::path dir = Fresh("resume");
  // Interrupt it (SIGINT, as ^C) while trials are running.
  const testing::CliRun interrupted = testing::RunCli("timeout -s INT 6 " + kCli + kQuick +
                                                      "--jobs 1 --quiet --out " + dir.string());
  EXPECT_NE(interrupted.code, 0);
  EXPECT_FALSE(fs::exists(dir / "results.csv"));
  // And one trial cut off half way: a folder without a summary.
  fs::create_directories(dir / "trials/e1-no_push-s002");
  std::ofstream(dir / "trials/e1-no_push-s002/log.jsonl") << "{\"type\": \"perception\"}\n";
  std::vector<fs::path> finished;
  for (const auto& e : fs::directory_iterator(dir / "trials")) {
    if (fs::exists(e.path() / "summary.json")) finished.push_back(e.path() / "summary.json");
  }
  ASSERT_LT(finished.size(), 4u);
  std::vector<fs::file_time_type> times;
  for (const fs::path& f : finished) times.push_back(fs::last_write_time(f));

  const testing::CliRun resumed =
      testing::RunCli(kCli + kQuick + "--jobs 2 --quiet --out " + dir.string());
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  const int n = static_cast<int>(finished.size());
  EXPECT_THAT(resumed.out, HasSubstr("trials: 4 (" + std::to_string(n) + " reused, " +
                                     std::to_string(4 - n) + " run, 0 failed)"));
  for (std::size_t i = 0; i < finished.size(); ++i) {
    EXPECT_EQ(fs::last_write_time(finished[i]), times[i]) << finished[i] << " was run again";
  }
  EXPECT_EQ(Deterministic(dir / "results.csv"), Deterministic(*reference_ / "results.csv"));
  // Nothing left to do: a third run reuses everything.
  EXPECT_THAT(testing::RunCli(kCli + kQuick + "--quiet --out " + dir.string()).out,
              HasSubstr("trials: 4 (4 reused, 0 run, 0 failed)"));
}

TEST(EvalFailureTest, CrashedHungAndFailingTrialsAreRecordedAndTheEvalGoesOn) {
  const fs::path dir = Fresh("failures");
  const testing::CliRun r = testing::RunCli(
      "PUSHGRASP_FAKE_CRASH_SEED=2 PUSHGRASP_FAKE_HANG_SEED=3 PUSHGRASP_FAKE_FAIL_SEED=4 " + kCli +
      " eval --experiment e1 --trials 5 --jobs 2 --timeout 2 --quiet --run-command " + kFake +
      " --out " + dir.string());
  EXPECT_EQ(r.code, 1) << r.out;  // the eval finished, with failed trials
  EXPECT_THAT(r.out, HasSubstr("trials: 10 (0 reused, 10 run, 6 failed)"));
  const std::vector<eval::TrialResult> rows =
      eval::ReadResultsCsv(Read(dir / "results.csv"), "results.csv");
  ASSERT_EQ(rows.size(), 10u);
  for (const eval::TrialResult& row : rows) {
    SCOPED_TRACE(row.id);
    switch (row.seed) {
      case 2:
        EXPECT_FALSE(row.ok);
        EXPECT_THAT(row.reason, HasSubstr("killed by signal 6"));
        break;
      case 3:
        EXPECT_FALSE(row.ok);
        EXPECT_THAT(row.reason, HasSubstr("timeout after 2 s"));
        break;
      case 4:
        EXPECT_FALSE(row.ok);
        EXPECT_THAT(row.reason, HasSubstr("exit code 1: fake trial: seed 4 fails on purpose"));
        break;
      default:
        EXPECT_TRUE(row.ok) << row.reason;
        EXPECT_EQ(row.stones_collected, static_cast<int>(row.seed % 6));
    }
  }
  // The hung trial's whole process group was killed, its child too.
  for (const char* id : {"e1-push-s003", "e1-no_push-s003"}) {
    std::ifstream pid_file(dir / "trials" / id / "child.pid");
    int pid = 0;
    ASSERT_TRUE(pid_file >> pid) << id;
    EXPECT_FALSE(AliveAfterASecond(pid)) << "child " << pid << " of " << id << " still alive";
  }
  EXPECT_THAT(Read(dir / "report.md"), HasSubstr("failed: timeout after 2 s"));
  EXPECT_THAT(Read(dir / "trials/e1-push-s002/eval_failure.txt"), HasSubstr("signal 6"));
}

// The pids the fake bench wrote (itself and its child), after up to five seconds for it to start.
std::vector<int> FakeBenchPids(const fs::path& file) {
  for (int i = 0; i < 250; ++i) {
    std::ifstream in(file);
    int bench = 0, child = 0;
    if (in >> bench >> child) return {bench, child};
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return {};
}

TEST(EvalInterruptTest, CtrlCDuringTheE3BenchStopsTheBenchAndItsGroup) {
  const fs::path dir = Fresh("bench_interrupt");
  const fs::path pids = Fresh("bench_interrupt_pids");
  // SIGINT to the eval alone, as ^C does (the bench runs in its own process group); SIGKILL ten
  // seconds later if it went on waiting.
  const auto start = std::chrono::steady_clock::now();
  const testing::CliRun interrupted = testing::RunCli(
      "(PUSHGRASP_FAKE_BENCH_PIDS=" + pids.string() + " timeout --preserve-status -k 10 -s INT 3 " +
      kCli + " eval --experiment e3 --trials 1 --quiet --run-command " + kFake + " --out " +
      dir.string() + " 2>&1)");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 10.0) << "the eval did not stop on SIGINT";
  EXPECT_NE(interrupted.code, 0);
  EXPECT_THAT(interrupted.out, HasSubstr("interrupted"));
  const std::vector<int> p = FakeBenchPids(pids);
  ASSERT_EQ(p.size(), 2u) << "the fake bench never started";
  EXPECT_FALSE(AliveAfterASecond(p[0])) << "bench " << p[0] << " still alive";
  EXPECT_FALSE(AliveAfterASecond(p[1])) << "the bench's child " << p[1] << " still alive";
  for (const auto& e : fs::directory_iterator(dir / "bench")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path() << " left behind";
  }
}

TEST(EvalInterruptTest, AKilledEvalTakesItsBenchWithIt) {
  const fs::path dir = Fresh("bench_killed");
  const fs::path pids = Fresh("bench_killed_pids");
  testing::RunCli("PUSHGRASP_FAKE_BENCH_PIDS=" + pids.string() + " timeout -s KILL 3 " + kCli +
                  " eval --experiment e3 --trials 1 --quiet --run-command " + kFake + " --out " +
                  dir.string());
  const std::vector<int> p = FakeBenchPids(pids);
  ASSERT_EQ(p.size(), 2u) << "the fake bench never started";
  // SIGKILL cannot be caught: the bench dies with its parent (PR_SET_PDEATHSIG). The bench's own
  // child is the bench's business (the real one has none); the test cleans it up.
  EXPECT_FALSE(AliveAfterASecond(p[0])) << "bench " << p[0] << " outlived the killed eval";
  kill(p[1], SIGKILL);
}

TEST(EvalPlanTest, PlanLinesRunInTheShellAndCollectGivesTheSameResults) {
  const fs::path direct = Fresh("plan_direct"), planned = Fresh("plan_planned");
  const std::string args =
      " eval --experiment e1 --experiment ablations --trials 2 --quiet "
      "--run-command " +
      kFake;
  ASSERT_EQ(testing::RunCli(kCli + args + " --out " + direct.string()).code, 0);
  const fs::path plan = planned.string() + ".txt";
  const testing::CliRun p =
      testing::RunCli(kCli + args + " --plan " + plan.string() + " --out " + planned.string());
  ASSERT_EQ(p.code, 0);
  EXPECT_THAT(p.out, HasSubstr("wrote 16 command lines"));
  const std::string lines = Read(plan);
  EXPECT_THAT(lines, HasSubstr("no_trim.yaml"));
  EXPECT_FALSE(fs::exists(planned / "trials/e1-push-s001/summary.json"));  // not run yet
  // Every line on its own, as GNU parallel or a Slurm array task would.
  std::istringstream in(lines);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(testing::RunCli("sh -c " + std::string("'") + line + "'").code, 0) << line;
    ++n;
  }
  EXPECT_EQ(n, 16);
  const testing::CliRun c = testing::RunCli(kCli + " eval --collect " + planned.string());
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(Read(planned / "results.csv"), Read(direct / "results.csv"));
  EXPECT_THAT(Read(planned / "report.md"), HasSubstr("## Ablations on E1"));
  // Collecting the trial folders themselves, into another folder, gives the same table.
  const fs::path again = Fresh("plan_again");
  ASSERT_EQ(testing::RunCli(kCli + " eval --collect " + (planned / "trials").string() + " --out " +
                            again.string())
                .code,
            0);
  EXPECT_EQ(Read(again / "results.csv"), Read(direct / "results.csv"));
  // So does a results.csv merged with nothing else; and twice is a duplicate.
  const fs::path merged = Fresh("plan_merged");
  ASSERT_EQ(testing::RunCli(kCli + " eval --collect " + (direct / "results.csv").string() +
                            " --out " + merged.string())
                .code,
            0);
  EXPECT_EQ(Read(merged / "results.csv"), Read(direct / "results.csv"));
  const testing::CliRun twice = RunAll(" eval --collect " + (direct / "results.csv").string() +
                                       " " + planned.string() + " --out " + merged.string());
  EXPECT_EQ(twice.code, 3);
  EXPECT_THAT(twice.out, HasSubstr("is in both"));
}

TEST(EvalSeedsTest, NamedSeedSetsRunTheirSeedsAndTheReportNamesTheSet) {
  const fs::path dir = Fresh("seeds");
  const std::string args = " eval --experiment e1 --quiet --run-command " + kFake;
  testing::CliRun r = testing::RunCli(kCli + args + " --seeds validation --trials 3 --out " +
                                      (dir / "validation").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<eval::TrialResult> rows =
      eval::ReadResultsCsv(Read(dir / "validation/results.csv"), "results.csv");
  ASSERT_EQ(rows.size(), 6u);  // push and no_push, the set's first three seeds
  EXPECT_EQ(rows[0].seed, 1001u);
  EXPECT_EQ(rows[2].seed, 1003u);
  EXPECT_THAT(Read(dir / "validation/results.csv"), HasSubstr(",validation"));
  const std::string report = Read(dir / "validation/report.md");
  EXPECT_THAT(report, HasSubstr("validation seeds 1001–1003"));
  EXPECT_THAT(report, HasSubstr("--seeds validation --trials 3"));
  EXPECT_THAT(report, ::testing::Not(HasSubstr("no claim")));
  // A range, and the tuning set's warning.
  r = testing::RunCli(kCli + args + " --seeds 19-22 --out " + (dir / "range").string());
  ASSERT_EQ(r.code, 0) << r.out;
  rows = eval::ReadResultsCsv(Read(dir / "range/results.csv"), "results.csv");
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[3].seed, 22u);
  EXPECT_THAT(Read(dir / "range/report.md"),
              HasSubstr("tuning seeds 19–20 and seeds 21–22 (neither set)"));
  EXPECT_THAT(Read(dir / "range/report.md"), HasSubstr("no claim"));
}

TEST(EvalErrorsTest, BadInputGivesAClearErrorAndAnExitCode) {
  const fs::path dir = Fresh("errors");
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {" eval --experiment e5 --out " + dir.string(), 2, "unknown experiment 'e5'"},
      {" eval --trials 0 --out " + dir.string(), 2, "--trials must be >= 1"},
      {" eval --jobs 0 --out " + dir.string(), 2, "--jobs must be >= 1"},
      {" eval --camera X --out " + dir.string(), 2, "--camera"},
      {" eval --trials 1", 2, "--out is required"},
      {" eval --collect " + dir.string() + "/missing", 3, "no such directory"},
      {" eval --trials 1 --run-command /nonexistent --out " + dir.string(), 3, "/nonexistent"},
      {" eval --trials abc --out " + dir.string(), 2, "--trials"},
      // --max-actions 0 meant 40, --first-seed -1 wrapped to 2^64-1, an unknown --scenario
      // failed every trial: refused at once now.
      {" eval --trials 1 --max-actions 0 --out " + dir.string(), 2, "--max-actions must be >= 1"},
      {" eval --trials 1 --first-seed -1 --out " + dir.string(), 2, "--first-seed"},
      {" eval --trials 1 --scenario nosuch --out " + dir.string(), 2, "--scenario"},
      {" eval --seeds holdout --out " + dir.string(), 2, "--seeds: 'holdout' is not a seed set"},
      {" eval --seeds 9-3 --out " + dir.string(), 2, "ends before it starts"},
      {" eval --seeds tuning --first-seed 3 --out " + dir.string(), 2,
       "--seeds and --first-seed exclude each other"},
      {" eval --seeds tuning --trials 21 --out " + dir.string(), 2,
       "--trials 21 is more than the 20 seeds"},
      {" eval --trials 1 --out /proc/pushgrasp_eval", 2, "--out /proc/pushgrasp_eval"},
      {" eval --trials 1 --out " + dir.string() + "/file/sub", 2, "Not a directory"},
      {" eval --trials 1 --plan /proc/plan.txt --out " + dir.string(), 2, "--plan"},
  };
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  for (const Case& c : cases) {
    const testing::CliRun r = RunAll(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.message)) << c.args;
  }
  // A corrupt summary.json in a collected folder names the file and the field.
  fs::create_directories(dir / "trials/e1-push-s001");
  std::ofstream(dir / "trials/e1-push-s001/summary.json") << "{\"scenario\": \"pile\"}";
  testing::CliRun r = RunAll(" eval --collect " + dir.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("summary.json: missing field 'seed'"));
  std::ofstream(dir / "trials/e1-push-s001/summary.json") << "{\"scenario\": ";
  r = RunAll(" eval --collect " + dir.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("not valid JSON"));
  // A corrupt results.csv names the line and the column.
  // (The second row as the writer writes it, with every column, but its status 'maybe'.)
  const std::string two = eval::WriteResultsCsv(
      {eval::FailedResult("e1-push-s001", "x"), eval::FailedResult("e1-push-s002", "x")});
  std::string rows = two.substr(0, two.rfind("e1-push-s002"));
  std::string bad_row = two.substr(rows.size());
  bad_row.replace(bad_row.find(",failed,"), 8, ",maybe,");
  std::ofstream(dir / "bad.csv") << rows << bad_row;
  r = RunAll(" eval --collect " + (dir / "bad.csv").string() + " --out " + dir.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("bad.csv:3: column 'status': malformed value 'maybe'"));
  // Resuming into a folder whose trials ran another camera is an error, not a silent mix.
  const fs::path mixed = Fresh("errors_mixed");
  ASSERT_EQ(testing::RunCli(kCli + " eval --trials 1 --quiet --run-command " + kFake + " --out " +
                            mixed.string())
                .code,
            0);
  r = RunAll(" eval --trials 1 --camera S_L --quiet --run-command " + kFake + " --out " +
             mixed.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("with camera 'S_M', this eval asks for 'pile' with 'S_L'"));
  // A folder of no trials.
  const fs::path empty = Fresh("errors_empty");
  fs::create_directories(empty);
  r = RunAll(" eval --collect " + empty.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("no trial folders"));
  // Help answers.
  EXPECT_THAT(testing::RunCli(kCli + " eval --help").out, HasSubstr("--collect"));
}

}  // namespace
}  // namespace pushgrasp
