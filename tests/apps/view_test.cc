// End-to-end test of `pushgrasp view` on run and eval folders the test writes itself (a small log
// with its step files), and every bad input with the exit code of README's table. The replay in a
// browser is tested by tests/viz/browser (ctest -L browser).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "pushgrasp/eval/results.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/image.h"
#include "testing/cli.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

const std::string kCli = PUSHGRASP_CLI;

pushgrasp::testing::CliRun View(const std::string& args) {
  return pushgrasp::testing::RunCli("(" + kCli + " view " + args + " 2>&1)");
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The replay's data (the JSON the page embeds).
json PageData(const fs::path& page) {
  const std::string html = Slurp(page);
  const std::string open = "id=\"replay-data\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) return nullptr;
  const std::size_t end = html.find("</script>", begin);
  return json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

// A run folder as `pushgrasp run` writes it: a grasp (collected), a push, the stop, each with its
// frame (a flat bed 1 m below a camera looking down, a 3 x 3 pixel segment) and a summary.
fs::path MakeRun(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp_view_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "steps");
  std::ofstream(dir / "log.jsonl")
      << R"({"type":"trial","log_version":2,"scenario":"pile","seed":1,"camera":"S_M","stones_total":2,)"
         R"("bed":{"centre_W":[0.75,0,0.75],"length_m":0.6,"width_m":0.8,"wall_height_m":0.06,"wall_thickness_m":0.02},)"
         R"("workspace":{"min_W":[0.47,-0.38],"max_W":[1.03,0.38],"floor_z_W":0.75}})"
         "\n"
         R"({"type":"perception","frame":1,"segments":1,"boxes":[]})"
         "\n"
         R"({"type":"decision","action":0,"decision":"grasp","reason":"theta_exec non-empty"})"
         "\n"
         R"({"type":"outcome","action":0,"skill":"grasp","grasp":"grasped","collected":true,"truth":{"stones_in_container":1}})"
         "\n"
         R"({"type":"decision","action":1,"decision":"push","reason":"case 2"})"
         "\n"
         R"({"type":"outcome","action":1,"skill":"push","push":"done","truth":{"stones_in_container":1}})"
         "\n"
         R"({"type":"decision","action":2,"decision":"stop","stop":"workspace_empty","reason":"empty"})"
         "\n";
  std::ofstream(dir / "summary.json")
      << R"({"stones_total":2,"stones_collected":1,"grasps":1,"pushes":1,"stop_reason":"workspace_empty"})";
  pushgrasp::DepthImage depth;
  depth.width = 16;
  depth.height = 12;
  depth.depth_m.assign(16 * 12, 1.0f);
  std::vector<std::uint16_t> labels(16 * 12, 0);
  for (int v = 4; v < 7; ++v) {
    for (int u = 6; u < 9; ++u) labels[v * 16 + u] = 1, depth.depth_m[v * 16 + u] = 0.97f;
  }
  pushgrasp::CameraInfo info;
  info.intrinsics = {16, 12, 100.0, 100.0, 7.5, 5.5};  // 0.16 m across: inside the bed
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(0.75, 0.0, 1.75);
  X_WC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  info.X_WC = X_WC;
  for (const char* stem : {"000", "001", "002"}) {
    pushgrasp::WriteDepthPng(dir / "steps" / (std::string(stem) + ".depth.png"), depth);
    pushgrasp::WriteCameraInfoYaml(dir / "steps" / (std::string(stem) + ".camera.yaml"), info);
    pushgrasp::WritePng16(dir / "steps" / (std::string(stem) + ".labels.png"), 16, 12, labels);
  }
  return dir;
}

TEST(ViewTest, WritesTheReplayOfARunFolder) {
  const fs::path dir = MakeRun("run");
  const auto r = View(dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("replay: " + (dir / "replay.html").string() + " (3 steps"));
  const json d = PageData(dir / "replay.html");
  ASSERT_EQ(d["steps"].size(), 3u);
  EXPECT_EQ(d["summary"]["stones_collected"], 1);
  EXPECT_EQ(d["steps"][2]["counts"]["grasps"], 1);
  EXPECT_EQ(d["steps"][2]["counts"]["pushes"], 1);
  EXPECT_EQ(d["steps"][2]["counts"]["stones"], 1);
  EXPECT_EQ(d["steps"][0]["points"]["count"], 16 * 12);
  ASSERT_EQ(d["steps"][0]["segment_colours"].size(), 1u);
  EXPECT_EQ(d["steps"][0]["segment_colours"][0]["points"], 9);
  EXPECT_TRUE(d["notes"].empty()) << d["notes"];
  // --out elsewhere, in a folder that does not exist yet.
  const fs::path page = dir / "elsewhere" / "page.html";
  ASSERT_EQ(View(dir.string() + " --out " + page.string()).code, 0);
  EXPECT_EQ(PageData(page)["steps"].size(), 3u);
}

TEST(ViewTest, AMissingStepFileIsShownAsMissing) {
  const fs::path dir = MakeRun("missing");
  fs::remove(dir / "steps" / "001.depth.png");
  fs::remove(dir / "steps" / "002.camera.yaml");
  fs::remove(dir / "summary.json");
  const auto r = View(dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("step 2: steps/001.depth.png is missing"));
  EXPECT_THAT(r.out, HasSubstr("2 without their frame"));
  const json d = PageData(dir / "replay.html");
  EXPECT_EQ(d["steps"][1]["missing"], "steps/001.depth.png is missing");
  EXPECT_EQ(d["steps"][2]["missing"], "steps/002.camera.yaml is missing");
  EXPECT_FALSE(d["steps"][0].contains("missing"));
  EXPECT_TRUE(d["summary"].is_null());
  EXPECT_THAT(d["notes"].dump(), HasSubstr("No summary.json"));
  // A corrupt frame is shown the same way, with the reader's reason.
  std::ofstream(dir / "steps" / "000.depth.png") << "not a png";
  const auto c = View(dir.string());
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_THAT(PageData(dir / "replay.html")["steps"][0]["missing"].get<std::string>(),
              HasSubstr("steps/000 cannot be read"));
}

TEST(ViewTest, AnOlderRunWithoutTrialLineOrLabelsStillOpens) {
  const fs::path dir = MakeRun("old");
  std::string log = Slurp(dir / "log.jsonl");
  log = log.substr(log.find('\n') + 1);  // no trial line
  std::ofstream(dir / "log.jsonl") << log;
  for (const char* stem : {"000", "001", "002"})
    fs::remove(dir / "steps" / (std::string(stem) + ".labels.png"));
  ASSERT_EQ(View(dir.string()).code, 0);
  const json d = PageData(dir / "replay.html");
  EXPECT_TRUE(d["scene"].is_null());
  EXPECT_THAT(d["notes"].dump(), HasSubstr("labels"));
  EXPECT_EQ(d["steps"][0]["points"]["labels"], false);
}

TEST(ViewTest, AMalformedLogLineIsABadInputNamingTheLine) {
  const fs::path dir = MakeRun("malformed");
  std::string log = Slurp(dir / "log.jsonl");
  const std::size_t third = log.find('\n', log.find('\n', log.find('\n') + 1) + 1);
  log.insert(third + 1, "{\"type\": \"decision\", \"action\": 1, \"decis\n");
  std::ofstream(dir / "log.jsonl") << log;
  const auto r = View(dir.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr((dir / "log.jsonl").string() + " line 4: not a JSON object"));
  EXPECT_FALSE(fs::exists(dir / "replay.html"));
  std::ofstream(dir / "log.jsonl") << "{\"type\":\"outcome\",\"action\":0,\"skill\":\"grasp\"}\n";
  EXPECT_THAT(View(dir.string()).out, HasSubstr("line 1: the outcome of action 0"));
  // A malformed summary.json too.
  const fs::path run = MakeRun("bad_summary");
  std::ofstream(run / "summary.json") << "{\"stones\": ";
  const auto s = View(run.string());
  EXPECT_EQ(s.code, 3);
  EXPECT_THAT(s.out, HasSubstr("summary.json: not JSON"));
}

TEST(ViewTest, BadFoldersAreBadInputAndBadOutputsBadOptions) {
  const fs::path missing = fs::temp_directory_path() / "pushgrasp_view_test_nothing_here";
  fs::remove_all(missing);
  auto r = View(missing.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.out, HasSubstr("no such folder"));
  const fs::path run = MakeRun("outputs");
  r = View((run / "log.jsonl").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.out, HasSubstr("not a folder"));
  r = View((run / "steps").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.out, HasSubstr("neither a run folder"));
  // --out below a file, --out a folder, --out under /proc: 2, and nothing written.
  r = View(run.string() + " --out " + (run / "summary.json" / "page.html").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--out"));
  r = View(run.string() + " --out " + (run / "steps").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("is a folder"));
  EXPECT_EQ(View(run.string() + " --out /proc/pushgrasp/page.html").code, 2);
  EXPECT_EQ(View("").code, 2);  // no DIR
  EXPECT_EQ(View(run.string() + " --bogus").code, 2);
  EXPECT_FALSE(fs::exists(run / "replay.html"));
  const auto help = View("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_THAT(help.out, HasSubstr("replay.html"));
  EXPECT_THAT(help.out, HasSubstr("report.html"));
}

TEST(ViewTest, AnEvalFolderGetsAReportLinkingEveryTrialsReplay) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_view_test_eval";
  fs::remove_all(dir);
  fs::create_directories(dir / "trials");
  fs::create_directories(dir / "plots");
  const fs::path run = MakeRun("eval_trial");
  fs::copy(run, dir / "trials" / "e1-push-s001", fs::copy_options::recursive);
  fs::create_directories(dir / "trials" / "e1-no_push-s001");  // a trial that left no log
  std::vector<pushgrasp::eval::TrialResult> rows(2);
  rows[0].id = "e1-push-s001", rows[0].experiment = "e1", rows[0].variant = "push";
  rows[0].ok = true, rows[0].stones_total = 2, rows[0].stones_collected = 1;
  rows[1].id = "e1-no_push-s001", rows[1].experiment = "e1", rows[1].variant = "no_push";
  rows[1].reason = "timeout after 300 s";
  std::ofstream(dir / "results.csv") << pushgrasp::eval::WriteResultsCsv(rows);
  std::ofstream(dir / "report.md")
      << "# pushgrasp eval report\n\n| a | b |\n|---|---:|\n| 1 | 2 |\n\n"
         "![plots/x.png](plots/x.png)\n";
  pushgrasp::WritePngRgb(dir / "plots" / "x.png", {2, 2, std::vector<std::uint8_t>(12, 200)});
  auto r = View(dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("2 trials, 1 replays written"));
  const std::string html = Slurp(dir / "report.html");
  EXPECT_THAT(html, HasSubstr("<a class=\"replay\" href=\"trials/e1-push-s001/replay.html\">"));
  EXPECT_THAT(html, HasSubstr("no log.jsonl"));
  EXPECT_THAT(html, HasSubstr("failed: timeout after 300 s"));
  EXPECT_THAT(html, HasSubstr("<th>a</th><th>b</th>"));
  EXPECT_THAT(html, HasSubstr("<img src=\"plots/x.png\""));
  EXPECT_EQ(PageData(dir / "trials" / "e1-push-s001" / "replay.html")["steps"].size(), 3u);
  // Written elsewhere, the links point back into the eval folder.
  ASSERT_EQ(View(dir.string() + " --out " + (dir / "sub" / "r.html").string()).code, 0);
  EXPECT_THAT(Slurp(dir / "sub" / "r.html"),
              HasSubstr("href=\"../trials/e1-push-s001/replay.html\""));
  EXPECT_THAT(Slurp(dir / "sub" / "r.html"), HasSubstr("<img src=\"../plots/x.png\""));
  // A trial with a malformed log: the report is written, the command says so with 3.
  std::ofstream(dir / "trials" / "e1-push-s001" / "log.jsonl") << "{oops\n";
  r = View(dir.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("trial e1-push-s001"));
  EXPECT_THAT(Slurp(dir / "report.html"), HasSubstr("no replay: "));
  // A malformed results.csv is a bad input.
  std::ofstream(dir / "results.csv") << "id,nonsense\n1,2\n";
  EXPECT_EQ(View(dir.string()).code, 3);
}

}  // namespace
