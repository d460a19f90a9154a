// pushgrasp view: a run folder's 3D replay (one self-contained HTML page, viz/replay.h), or an eval
// folder's report page (eval/report_page.h) linking every trial's replay, which it writes too.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "pushgrasp/eval/report_page.h"
#include "pushgrasp/eval/results.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/text_file.h"
#include "pushgrasp/viz/replay.h"

namespace pushgrasp::apps {
namespace {

namespace fs = std::filesystem;

// log.jsonl of a full run is a few MB (a decision line with theta' is some kilobytes).
constexpr std::uintmax_t kMaxLogBytes = std::uintmax_t{256} << 20;
constexpr std::uintmax_t kMaxSummaryBytes = std::uintmax_t{16} << 20;

struct ViewOptions {
  std::string dir;
  std::string out;  // empty: DIR/replay.html or DIR/report.html
  bool quiet = false;
};

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// The page's path, checked before any work: its folder can be made and written (exit code 2).
void CheckPage(const fs::path& page) {
  std::error_code ec;
  if (fs::is_directory(page, ec)) {
    throw ConfigError("--out " + page.string() + ": is a folder, not a file");
  }
  const fs::path parent = fs::absolute(page, ec).parent_path();
  CheckOutputDir("--out", parent);
}

void WritePage(const fs::path& page, const std::string& html) {
  std::error_code ec;
  const fs::path parent = fs::absolute(page, ec).parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw ConfigError("--out " + page.string() + ": " + ec.message());
  WriteTextFile(page, html);
}

// Steps whose files are missing or unreadable are shown as such; returns how many.
int LoadFrames(const fs::path& run_dir, viz::Replay* replay, bool quiet) {
  int missing = 0;
  bool any_labels = false, any_frame = false;
  for (int i = 0; i < replay->num_steps(); ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%03d", replay->step_action(i));
    const std::string stem = std::string("steps/") + name;
    const fs::path depth_file = run_dir / (stem + ".depth.png");
    const fs::path camera_file = run_dir / (stem + ".camera.yaml");
    const fs::path labels_file = run_dir / (stem + ".labels.png");
    std::string why;
    if (!IsFile(depth_file)) {
      why = stem + ".depth.png is missing";
    } else if (!IsFile(camera_file)) {
      why = stem + ".camera.yaml is missing";
    } else {
      try {
        viz::ReplayFrame f;
        const CameraInfo info = ReadInput([&] { return ReadCameraInfo(camera_file); });
        if (!info.X_WC) throw IoError(camera_file.string() + ": no X_WC (the camera pose in W)");
        f.intrinsics = info.intrinsics;
        f.X_WC = *info.X_WC;
        f.depth = ReadInput([&] { return ReadDepthImage(depth_file, info.depth_scale); });
        if (IsFile(labels_file)) {
          int w = 0, h = 0;
          f.labels = ReadInput([&] { return ReadPng16(labels_file, &w, &h); });
          if (w != f.depth.width || h != f.depth.height) {
            throw IoError(labels_file.string() + ": " + std::to_string(w) + "x" +
                          std::to_string(h) + ", the depth image is " +
                          std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height));
          }
          any_labels = true;
        }
        replay->SetFrame(i, f);
        any_frame = true;
        continue;
      } catch (const std::exception& e) {  // IoError, or the frame's own inconsistency
        why = stem + " cannot be read: " + e.what();
      }
    }
    ++missing;
    replay->SetFrameMissing(i, why);
    if (!quiet) std::fprintf(stderr, "pushgrasp view: step %d: %s\n", i + 1, why.c_str());
  }
  if (any_frame && !any_labels) {
    replay->AddNote(
        "No steps/NNN.labels.png (a run from before they were written): the points "
        "are not coloured by segment.");
  }
  return missing;
}

struct ReplayStats {
  int steps = 0;
  int missing = 0;
  std::uintmax_t bytes = 0;
};

ReplayStats BuildRunReplay(const fs::path& run_dir, const fs::path& page, bool quiet) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw IoError(run_dir.string() + ": no such folder");
  const fs::path log = run_dir / "log.jsonl";
  if (!IsFile(log)) throw IoError(log.string() + ": missing (not a run folder)");
  const std::string text = ReadInput([&] { return ReadTextFile(log, kMaxLogBytes); });
  std::optional<viz::Replay> replay;
  try {
    replay.emplace(text, log.string());
  } catch (const std::invalid_argument& e) {
    throw IoError(e.what());
  }
  replay->SetTitle("pushgrasp replay: " +
                   fs::absolute(run_dir).lexically_normal().filename().string());
  const fs::path summary = run_dir / "summary.json";
  if (IsFile(summary)) {
    const std::string s = ReadInput([&] { return ReadTextFile(summary, kMaxSummaryBytes); });
    try {
      replay->SetSummary(s, summary.string());
    } catch (const std::invalid_argument& e) {
      throw IoError(e.what());
    }
  } else {
    replay->AddNote("No summary.json: the run did not finish (or is still running).");
  }
  ReplayStats stats;
  stats.steps = replay->num_steps();
  stats.missing = LoadFrames(run_dir, &*replay, quiet);
  const std::string html = replay->Html();
  WritePage(page, html);
  stats.bytes = html.size();
  return stats;
}

std::string Megabytes(std::uintmax_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return b;
}

int ViewRun(const ViewOptions& o) {
  const fs::path dir(o.dir);
  const fs::path page = o.out.empty() ? dir / "replay.html" : fs::path(o.out);
  CheckPage(page);
  const ReplayStats s = BuildRunReplay(dir, page, o.quiet);
  std::printf("replay: %s (%d steps%s, %s)\n", page.string().c_str(), s.steps,
              s.missing ? (", " + std::to_string(s.missing) + " without their frame").c_str() : "",
              Megabytes(s.bytes).c_str());
  return kExitOk;
}

int ViewEval(const ViewOptions& o) {
  const fs::path dir(o.dir);
  const fs::path page = o.out.empty() ? dir / "report.html" : fs::path(o.out);
  CheckPage(page);
  const fs::path csv = dir / "results.csv";
  std::vector<eval::TrialResult> results;
  if (IsFile(csv)) {
    const std::string text = ReadInput([&] { return ReadTextFile(csv, std::uintmax_t{64} << 20); });
    try {
      results = eval::ReadResultsCsv(text, csv.string());
    } catch (const std::invalid_argument& e) {
      throw IoError(e.what());
    }
  }
  eval::ReportPageInput in;
  in.title = "pushgrasp eval: " + fs::absolute(dir).lexically_normal().filename().string();
  std::error_code ec;
  const fs::path page_dir = fs::absolute(page).parent_path();
  const auto href = [&](const fs::path& target) {
    return fs::relative(fs::absolute(target), page_dir, ec).generic_string();
  };
  if (IsFile(dir / "report.md")) {
    in.report_md = ReadInput([&] { return ReadTextFile(dir / "report.md"); });
    const std::string base = href(dir);
    in.report_md_base = base == "." || base.empty() ? "" : base + "/";
  }
  if (fs::is_directory(dir / "plots", ec)) {
    std::vector<fs::path> plots;
    for (const auto& e : fs::directory_iterator(dir / "plots", ec)) {
      if (e.path().extension() == ".png") plots.push_back(e.path());
    }
    std::sort(plots.begin(), plots.end());
    for (const fs::path& p : plots) in.plot_hrefs.push_back(href(p));
  }
  int failed = 0;
  for (const eval::TrialResult& r : results) {
    eval::ReportPageTrial t;
    t.result = r;
    const fs::path trial = dir / "trials" / r.id;
    if (!IsFile(trial / "log.jsonl")) {
      t.replay_note = "no log.jsonl";
    } else {
      try {
        const ReplayStats s = BuildRunReplay(trial, trial / "replay.html", true);
        t.replay_href = href(trial / "replay.html");
        if (s.missing) t.replay_note = std::to_string(s.missing) + " steps without their frame";
      } catch (const IoError& e) {
        ++failed;
        t.replay_note = std::string("no replay: ") + e.what();
        std::fprintf(stderr, "pushgrasp view: trial %s: %s\n", r.id.c_str(), e.what());
      }
    }
    in.trials.push_back(std::move(t));
  }
  const std::string html = eval::RenderReportPage(in);
  WritePage(page, html);
  std::printf(
      "report: %s (%zu trials, %d replays written)\n", page.string().c_str(), results.size(),
      static_cast<int>(std::count_if(in.trials.begin(), in.trials.end(),
                                     [](const auto& t) { return !t.replay_href.empty(); })));
  if (failed) {
    throw IoError(std::to_string(failed) + " trial" + (failed == 1 ? "" : "s") +
                  " without a replay (malformed log or summary; the report says which)");
  }
  return kExitOk;
}

int View(const ViewOptions& o) {
  const fs::path dir(o.dir);
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw IoError(dir.string() + ": " + ec.message());
  }
  if (!fs::exists(status)) throw IoError(dir.string() + ": no such folder");
  if (!fs::is_directory(status)) throw IoError(dir.string() + ": not a folder");
  if (IsFile(dir / "log.jsonl")) return ViewRun(o);
  if (IsFile(dir / "results.csv") || fs::is_directory(dir / "trials", ec)) return ViewEval(o);
  throw IoError(dir.string() +
                ": neither a run folder (log.jsonl) nor an eval folder (results.csv, trials/)");
}

}  // namespace

void WriteRunReplay(const fs::path& run_dir, const fs::path& page) {
  CheckPage(page);
  BuildRunReplay(run_dir, page, false);
}

void AddViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write an HTML page to look at a run or an eval, offline in a browser.\n"
      "A run folder (pushgrasp run): RUN_DIR/replay.html, a self-contained 3D replay, one step a\n"
      "decision: the point cloud of the frame it saw (in W, 1 mm, every pixel over the workspace\n"
      "up to 60000 points, every 4th elsewhere), the segments, their boxes and verdicts, theta' "
      "as\n"
      "grippers, the chosen grasp, the push and its corridor, failure memory and too-heavy marks,\n"
      "the robot base, camera, bed and container, the true stones (sim, a toggle); a timeline "
      "with\n"
      "the reason, the outcome and the running counts; mouse orbit, pan and zoom.\n"
      "An eval folder (pushgrasp eval): EVAL_DIR/report.html with report.md's tables, the plots\n"
      "and one row per trial linking to its replay (written to trials/<id>/replay.html).\n"
      "Exit codes: 0 written (steps whose frame files are missing are shown as missing), 2 bad\n"
      "options or an --out that cannot be written, 3 a missing folder, a malformed log.jsonl "
      "line,\n"
      "summary.json or results.csv (the message names the file and the line).");
  cmd->add_option("DIR", o->dir, "a run folder (log.jsonl) or an eval folder (results.csv)")
      ->required();
  cmd->add_option("--out", o->out,
                  "the page to write (default: DIR/replay.html for a run, DIR/report.html for an "
                  "eval)");
  cmd->add_flag("--quiet", o->quiet, "no line per step whose frame is missing");
  cmd->callback([o] { RunCommand("view", [&] { return View(*o); }); });
}

}  // namespace pushgrasp::apps
