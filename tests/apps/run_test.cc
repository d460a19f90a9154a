// End-to-end test of `pushgrasp run`: the trial harness writes its run folder and reports a
// summary whatever the trial collects.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "testing/cli.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The seed of the field test's scene: one whose grasps need the base closer than the view.
constexpr int kFieldSeed = 1;

int RunTrial(const std::string& args, std::string* out = nullptr) {
  const pushgrasp::testing::CliRun r =
      pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) + " run " + args);
  if (out) *out = r.out;
  return r.code;
}

TEST(RunTest, WritesTheRunFolderAndASummary) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_test";
  fs::remove_all(dir);
  std::string out;
  ASSERT_EQ(
      RunTrial("--scenario single --seed 1 --max-actions 2 --quiet --out " + dir.string(), &out),
      0);
  EXPECT_NE(out.find("stones collected"), std::string::npos) << out;
  EXPECT_NE(out.find("run folder: " + dir.string()), std::string::npos) << out;
  std::ifstream summary_file(dir / "summary.json");
  const json summary = json::parse(summary_file);
  for (const char* key : {"stones_total",
                          "stones_collected",
                          "grasps",
                          "grasp_failures",
                          "pushes",
                          "push_failures",
                          "actions",
                          "stop_reason",
                          "sim_time_s",
                          "wall_time_s",
                          "planning_ms_per_action",
                          "border_pushes",
                          "too_heavy",
                          "border_push",
                          "failure_memory",
                          "decision_ms",
                          "views",
                          "views_status",
                          "relocations",
                          "looks",
                          "metres_driven",
                          "driving_s",
                          "wall_fits",
                          "crop_offset_W",
                          "stones_beside_boulder",
                          "beside_boulder_collected"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["stones_total"], 1);
  EXPECT_LE(summary["actions"].get<int>(), 2);
  // The single stone's bed is one view, and the same from the other side, on demand only.
  EXPECT_EQ(summary["views"], 2);
  EXPECT_EQ(summary["scans"], 0);
  EXPECT_EQ(summary["metres_driven"], 0.0);
  EXPECT_EQ(summary["wall_fits"], 0);  // the crop follows the walls only after a drive
  EXPECT_EQ(summary["stones_beside_boulder"], 0);
  EXPECT_GT(summary["sim_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir / "config.yaml"));
  // Every log line is JSON; there are perception lines and at least one decision.
  std::ifstream log(dir / "log.jsonl");
  std::string line;
  int perception = 0, decisions = 0, boxes = 0, lines = 0, collected_marks = 0;
  while (std::getline(log, line)) {
    const json j = json::parse(line);
    if (lines++ == 0) {  // the trial line first: what the replay needs that stays fixed
      EXPECT_EQ(j["type"], "trial") << line;
      EXPECT_EQ(j["log_version"], 2);
      for (const char* key :
           {"bed", "workspace", "views", "container_B", "rod_radius_m", "stones"}) {
        EXPECT_TRUE(j.contains(key)) << key;
      }
      EXPECT_EQ(j["stones"].size(), 1u);
    }
    perception += j["type"] == "perception";
    decisions += j["type"] == "decision";
    if (j["type"] == "decision") {  // what the replay shows of a decision
      for (const char* key : {"frame", "base", "boxes_W", "candidates", "chosen", "failed_W",
                              "too_heavy_W", "truth_stones"}) {
        EXPECT_TRUE(j.contains(key)) << key << " in " << line;
      }
      for (const json& b : j["boxes_W"]) EXPECT_EQ(b["corners_W"].size(), 8u);
      // Whether S4 turned the hand toward the centre (close_toward_centre).
      for (const json& c : j["candidates"]) EXPECT_TRUE(c["flipped"].is_boolean()) << line;
      // The site memory: the stone's segment is noted at every decision, its spot once
      // collected.
      ASSERT_TRUE(j.contains("site")) << line;
      int segments = 0;
      for (const json& m : j["site"]) {
        segments += m["kind"] == "segment";
        collected_marks += m["kind"] == "collected";
      }
      EXPECT_GE(segments, 1) << line;
    }
    if (j["type"] != "perception") continue;
    // One entry per segment, with its box verdict (and the box size when it has a box).
    ASSERT_EQ(j["boxes"].size(), j["segments"].get<std::size_t>()) << line;
    for (const json& b : j["boxes"]) {
      boxes += b["verdict"] == "graspable" && b["size_m"].size() == 3 && b["centre_W"].size() == 3;
    }
  }
  EXPECT_GE(perception, 10);  // a decision waits for kappa fresh frames
  EXPECT_GE(boxes, 10);       // the stone, in every frame before its grasp
  EXPECT_GE(decisions, 1);
  // The decision after the grasp that collected the stone (the stop) holds its spot.
  if (summary["stones_collected"] == 1) {
    EXPECT_GE(collected_marks, 1);
  }
  // Per decision: a picture, the depth frame it saw, that frame's camera file and its segments.
  int pictures = 0, depths = 0, cameras = 0, labels = 0;
  for (const auto& e : fs::directory_iterator(dir / "steps")) {
    const std::string name = e.path().filename().string();
    depths += name.ends_with(".depth.png");
    cameras += name.ends_with(".camera.yaml");
    labels += name.ends_with(".labels.png");
    pictures +=
        name.ends_with(".png") && !name.ends_with(".depth.png") && !name.ends_with(".labels.png");
  }
  EXPECT_EQ(pictures, decisions);
  EXPECT_EQ(depths, decisions);
  EXPECT_EQ(cameras, decisions);
  EXPECT_EQ(labels, decisions);
  // The recorded frame reads back as a detect input.
  const pushgrasp::testing::CliRun detect = pushgrasp::testing::RunCli(
      std::string(PUSHGRASP_CLI) + " detect " + (dir / "steps" / "000.depth.png").string() +
      " --intrinsics " + (dir / "steps" / "000.camera.yaml").string());
  EXPECT_EQ(detect.code, 0) << detect.out;
  // Every stone not collected is listed with where it ended up (scoring only).
  ASSERT_TRUE(summary.contains("stones_left"));
  EXPECT_EQ(summary["stones_left"].size(),
            summary["stones_total"].get<std::size_t>() - summary["stones_collected"].get<int>());
  // So is every stone that fell off the bed or out of the container: none in this trial.
  ASSERT_TRUE(summary.contains("stones_lost"));
  EXPECT_TRUE(summary["stones_lost"].is_array());
  EXPECT_TRUE(summary["stones_lost"].empty()) << summary["stones_lost"].dump();
  EXPECT_NE(out.find("stones lost                0 (0 off the bed, 0 out of the container"),
            std::string::npos)
      << out;
}

TEST(RunTest, ThePipelineSectionOfTheConfigSetsTheLoop) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_test_pipeline";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "c.yaml") << "pipeline:\n  max_actions: 1\n  border_push: false\n"
                                   "  allow_push: false\n";
  ASSERT_EQ(RunTrial("--scenario single --seed 3 --quiet --config " + (dir / "c.yaml").string() +
                     " --out " + (dir / "run").string()),
            0);
  std::ifstream summary_file(dir / "run" / "summary.json");
  const json summary = json::parse(summary_file);
  EXPECT_LE(summary["actions"].get<int>(), 1);
  EXPECT_EQ(summary["push"], false);
  EXPECT_EQ(summary["border_push"], false);
  EXPECT_EQ(summary["failure_memory"], true);
  std::ifstream config(dir / "run" / "config.yaml");
  const std::string text((std::istreambuf_iterator<char>(config)), {});
  EXPECT_NE(text.find("max_actions: 1"), std::string::npos) << text;
  // An out-of-range value in the pipeline section is a usage error naming it.
  std::ofstream(dir / "bad.yaml") << "pipeline:\n  max_actions: 0\n";
  EXPECT_EQ(RunTrial("--scenario single --quiet --config " + (dir / "bad.yaml").string() +
                     " --out " + (dir / "bad").string()),
            2);
}

json ReadSummary(const fs::path& dir) {
  std::ifstream f(dir / "summary.json");
  return json::parse(f);
}

TEST(RunTest, SingleCollectsItsStoneWithOneGrasp) {
  for (const char* seed : {"1", "2"}) {
    const fs::path dir = fs::temp_directory_path() / (std::string("pushgrasp_run_single") + seed);
    fs::remove_all(dir);
    ASSERT_EQ(RunTrial(std::string("--scenario single --seed ") + seed + " --quiet --out " +
                       dir.string()),
              0);
    const json summary = ReadSummary(dir);
    EXPECT_EQ(summary["stones_collected"], 1) << "seed " << seed;
    EXPECT_EQ(summary["grasps"], 1) << "seed " << seed;
    EXPECT_EQ(summary["grasp_failures"], 0) << "seed " << seed;
    EXPECT_EQ(summary["stop_reason"], "workspace_empty") << "seed " << seed;
  }
}

// The paper's E2 near case: the stone beside the boulder is collected (the pushes toward the
// centre that hit the boulder stop on force and mark it too heavy).
TEST(RunTest, BoulderNearSideCollectsItsStone) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_boulder_near";
  fs::remove_all(dir);
  ASSERT_EQ(RunTrial("--scenario boulder_near --seed 1 --quiet --out " + dir.string()), 0);
  const json summary = ReadSummary(dir);
  EXPECT_EQ(summary["stones_total"], 1);
  EXPECT_EQ(summary["stones_collected"], 1);
}

// The far side (the paper fails it: the boulder hides the stone): with the boulder marked too
// heavy and nothing else to do from the front, the robot drives round the bed to the view behind
// it, its crop follows the walls there (the odometry drifted on the way), and the stone is
// collected. Seed 1; the eval's validation seeds make the claim (docs/RESULTS.md).
TEST(RunTest, BoulderFarSideIsSeenAndCollectedFromBehind) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_boulder_far";
  fs::remove_all(dir);
  ASSERT_EQ(RunTrial("--scenario boulder_far --seed 1 --quiet --out " + dir.string()), 0);
  const json summary = ReadSummary(dir);
  EXPECT_EQ(summary["stones_collected"], 1);
  EXPECT_EQ(summary["views"], 2);
  EXPECT_GE(summary["scans"], 1);
  EXPECT_GT(summary["metres_driven"].get<double>(), 2.5);  // round the bed, not through it
  EXPECT_GT(summary["wall_fits"].get<int>(), 0);
  const json offset = summary["crop_offset_W"];
  EXPECT_LT(std::hypot(offset[0].get<double>(), offset[1].get<double>()), 0.1);
  EXPECT_EQ(summary["too_heavy"], 1);  // the boulder, marked once, seen again from behind
}

// The paper's E1 and its ablation, ten pile trials, two at a time: within the 40-action budget the
// robot collects most of the 25 stones of seeds 1-5, and fewer on the same seeds with pushing
// forbidden. A mechanism with a margin; the claims are the eval's, on validation seeds
// (docs/RESULTS.md).
TEST(RunTest, ThePileIsMostlyCollectedAndLessWithoutPushing) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_pile_e1";
  fs::remove_all(dir);
  const pushgrasp::testing::CliRun r =
      pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) +
                                 " eval --experiment e1 --trials 5 --jobs 2 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  int with_push = 0, without_push = 0, all_five = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    const std::string s = "-s00" + std::to_string(seed);
    const json push = ReadSummary(dir / "trials" / ("e1-push" + s));
    const json no_push = ReadSummary(dir / "trials" / ("e1-no_push" + s));
    EXPECT_EQ(push["stones_total"], 5) << s;
    EXPECT_LE(push["actions"], 40) << s;
    EXPECT_EQ(no_push["pushes"], 0) << s;
    with_push += push["stones_collected"].get<int>();
    without_push += no_push["stones_collected"].get<int>();
    all_five += push["stones_collected"] == 5;
  }
  EXPECT_GT(with_push, without_push);
  EXPECT_GE(with_push, 20);
  EXPECT_GE(all_five, 2);
}

TEST(RunTest, AKilledRunLeavesALogWhoseLinesAllParse) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_killed";
  fs::remove_all(dir);
  // SIGKILL as soon as the log holds a dozen lines: in the middle of the pile's first frames.
  const std::string log_path = (dir / "log.jsonl").string();
  pushgrasp::testing::RunCli(
      "sh -c '" + std::string(PUSHGRASP_CLI) + " run --scenario pile --seed 1 --quiet --out " +
      dir.string() + " & p=$!; for i in $(seq 600); do [ -f " + log_path + " ] && [ $(wc -l < " +
      log_path + ") -ge 12 ] && break; sleep 0.1; done; kill -9 $p; wait $p'");
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  std::ifstream log(dir / "log.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(log, line)) {
    ++lines;
    EXPECT_NO_THROW(json::parse(line)) << "line " << lines << ": " << line;
  }
  EXPECT_GE(lines, 10);  // the first decision's frames at least
}

TEST(RunTest, BadOptionsAreUsageErrors) {
  EXPECT_EQ(RunTrial("--scenario no_such_scenario --quiet --out /tmp/pushgrasp_run_test_bad"), 2);
  EXPECT_EQ(RunTrial("--camera X --quiet"), 2);
  EXPECT_EQ(RunTrial("--max-actions 0 --quiet --out /tmp/pushgrasp_run_test_bad"), 2);
  // --seed -5 quietly ran seed 1.
  EXPECT_EQ(RunTrial("--seed -5 --quiet --out /tmp/pushgrasp_run_test_bad"), 2);
}

TEST(RunTest, ExitCodesFollowTheReadmeTable) {
  // 2 for everything about the command line and the files it configures the run with, found
  // before the simulation starts; an unusable --out (a file, under /proc) included.
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_codes";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  EXPECT_EQ(RunTrial("--quiet --out " + (dir / "file").string()), 2);
  EXPECT_EQ(RunTrial("--quiet --out /proc/pushgrasp_run"), 2);
  std::ofstream(dir / "syntax.yaml") << "pipeline: {max_actions: [\n";
  EXPECT_EQ(RunTrial("--quiet --config " + (dir / "syntax.yaml").string() + " --out " +
                     (dir / "out").string()),
            2);
  EXPECT_EQ(RunTrial("--quiet --config /dev/zero --out " + (dir / "out").string()), 2);
  std::ofstream(dir / "slow.yaml") << "settle_time_s: 1e9\nmax_settle_time_s: 1e9\n";
  EXPECT_EQ(RunTrial("--quiet --scenario " + (dir / "slow.yaml").string() + " --out " +
                     (dir / "out").string()),
            2);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunTest, AnUnreadableTeachInFailsBeforeTheRunFolderIsMade) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_bad_teach_in";
  fs::remove_all(dir);
  EXPECT_EQ(RunTrial("--quiet --teach-in /nonexistent/sweep.yaml --out " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir));
}

TEST(RunTest, WithFaultsTheLoopCountsOnlyWhatItHoldsAndLosesNothingFromTheContainer) {
  // Every fault class of config/faults/all.yaml, and every lifted stone slipping out of the hand:
  // the robot must see each slip (nothing counted), and the log says what was injected.
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_faults";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream all(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "faults" / "all.yaml");
  std::string yaml((std::istreambuf_iterator<char>(all)), std::istreambuf_iterator<char>());
  const std::string slip = "slip: {probability: 0.5,";
  ASSERT_NE(yaml.find(slip), std::string::npos);
  yaml.replace(yaml.find(slip), slip.size(), "slip: {probability: 1.0,");
  std::ofstream(dir / "faults.yaml") << yaml;
  const fs::path out = dir / "run";
  ASSERT_EQ(RunTrial("--scenario single --seed 1001 --max-actions 2 --quiet --faults " +
                     (dir / "faults.yaml").string() + " --out " + out.string()),
            0);
  std::ifstream summary_file(out / "summary.json");
  const json summary = json::parse(summary_file);
  EXPECT_LE(summary["stones_collected_sensed"].get<int>(), summary["stones_collected"].get<int>());
  EXPECT_FALSE(summary["stop_reason"].get<std::string>().empty());
  EXPECT_TRUE(summary["stop_detail"].is_string());
  for (const json& l : summary["stones_lost"]) EXPECT_NE(l["from"], "container") << l;
  EXPECT_EQ(summary["faults"], (dir / "faults.yaml").string());
  std::ifstream log(out / "log.jsonl");
  std::string line;
  int slips = 0, dropouts = 0, grasped = 0, counted = 0, in_container = 0;
  while (std::getline(log, line)) {
    const json j = json::parse(line);
    if (j["type"] == "fault") {
      EXPECT_TRUE(j["injected"].get<bool>()) << line;
      slips += j["fault"] == "slip";
      dropouts += j["fault"] == "depth_dropout";
    }
    if (j["type"] == "outcome") {
      const int now = j["truth"]["stones_in_container"].get<int>();
      EXPECT_GE(now, in_container) << line;  // nothing leaves the container
      in_container = now;
      grasped += j.value("grasp", "") == "grasped";
      counted += j.value("collected", false);
    }
  }
  EXPECT_GT(dropouts, 0);
  EXPECT_EQ(slips, grasped);  // every lift slipped ...
  EXPECT_EQ(counted, 0);      // ... and none was counted
  EXPECT_EQ(summary["faults_injected"]["slip"].get<int>(), slips);
}

TEST(RunTest, ABadFaultsFileIsAUsageErrorNamingTheKey) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_bad_faults";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "faults.yaml") << "slip: {probability: 0.5, chance: 1}\n";
  // RunCli discards stderr: the group sends the message to stdout first.
  const pushgrasp::testing::CliRun r = pushgrasp::testing::RunCli(
      "{ " + std::string(PUSHGRASP_CLI) + " run --quiet --faults " +
      (dir / "faults.yaml").string() + " --out " + (dir / "out").string() + " 2>&1; }");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("slip.chance: unknown key"), std::string::npos) << r.out;
  EXPECT_EQ(RunTrial("--quiet --faults nosuch --out " + (dir / "out").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunTest, ABadRobotProfileIsAUsageErrorNamingTheKey) {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_bad_robot";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto message = [&](const std::string& yaml) {
    std::ofstream(dir / "robot.yaml") << yaml;
    // RunCli discards stderr: the group sends the message to stdout first.
    const pushgrasp::testing::CliRun r = pushgrasp::testing::RunCli(
        "{ " + std::string(PUSHGRASP_CLI) + " run --quiet --robot " +
        (dir / "robot.yaml").string() + " --out " + (dir / "out").string() + " 2>&1; }");
    EXPECT_EQ(r.code, 2) << r.out;
    return r.out;
  };
  EXPECT_NE(message("reach_m: 1\nwings: 2\n").find("wings: unknown key"), std::string::npos);
  EXPECT_NE(message("base: {step_m: -1}\n").find("base.step_m"), std::string::npos);
  // A valid profile the simulated robot is not: its hand is on the right arm.
  EXPECT_NE(message("arms: {hand: left, rod: right}\n").find("--robot: arms:"), std::string::npos);
  EXPECT_EQ(RunTrial("--quiet --robot " + (dir / "nosuch.yaml").string() + " --out " +
                     (dir / "out").string()),
            2);
  EXPECT_FALSE(fs::exists(dir / "out"));
  const std::string help =
      pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) + " run --help").out;
  EXPECT_NE(help.find("--robot"), std::string::npos) << help;
  EXPECT_NE(help.find("built-in"), std::string::npos) << help;
}

TEST(RunTest, AFieldLargerThanOneViewIsScannedAndTheBaseRelocatesForAGrasp) {
  // Three stones on a 1.2 m long field (two views), the robot scanning from 0.25 m further back
  // than its default profile: stones far in the band are out of the arm's reach from the view and
  // need the base to move closer (up to base.advance_m).
  const fs::path dir = fs::temp_directory_path() / "pushgrasp_run_field";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "field.yaml")
      << "name: small_field\ntype: field\nsettle_time_s: 1.0\nstones: {count: 3}\n"
         "field: {length_m: 1.2, piles: 0, boulders: 0, beside_boulder: 0}\n";
  std::ofstream(dir / "robot.yaml") << "name: far_back\nbase: {standoff_m: 0.7, advance_m: 0.3}\n";
  ASSERT_EQ(RunTrial("--scenario " + (dir / "field.yaml").string() + " --robot " +
                     (dir / "robot.yaml").string() + " --seed " + std::to_string(kFieldSeed) +
                     " --quiet --out " + (dir / "out").string()),
            0);
  std::ifstream summary_file(dir / "out" / "summary.json");
  const json summary = json::parse(summary_file);
  EXPECT_EQ(summary["views"], 2);
  EXPECT_GE(summary["scans"].get<int>(), 1);        // it moved to the second view
  EXPECT_GE(summary["relocations"].get<int>(), 1);  // and relocated for a grasp
  EXPECT_GT(summary["metres_driven"].get<double>(), 0.2);
  EXPECT_GT(summary["driving_s"].get<double>(), 0.0);
  EXPECT_GE(summary["stones_collected"].get<int>(), 1);
  // Every decision line says which view it was made in, and both views had one.
  std::ifstream log(dir / "out" / "log.jsonl");
  std::string line;
  std::set<int> views;
  while (std::getline(log, line)) {
    const json j = json::parse(line);
    if (j["type"] == "decision") views.insert(j["view"].get<int>());
  }
  EXPECT_EQ(views, (std::set<int>{0, 1}));
}

}  // namespace
