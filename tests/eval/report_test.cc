#include "pushgrasp/eval/report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace pushgrasp::eval {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TrialResult Ok(const std::string& id, int stones, int grasps, int pushes) {
  TrialResult r = FailedResult(id, "");
  r.ok = true;
  r.reason.clear();
  r.stones_total = 5;
  r.stones_collected = stones;
  r.stones_sensed = stones - 1;
  r.grasps = grasps;
  r.pushes = pushes;
  r.actions = grasps + pushes;
  r.stop_reason = "workspace_empty";
  r.scenario = "pile";
  r.planning_ms_per_action = 2.5;
  return r;
}

TEST(ReportTest, E1TableBesideThePaper) {
  ReportInput in;
  in.results = {Ok("e1-push-s001", 5, 10, 2), Ok("e1-push-s002", 3, 6, 0),
                Ok("e1-no_push-s001", 1, 4, 0),
                FailedResult("e1-no_push-s002", "timeout after 9 s")};
  in.results[1].stones_lost = 1;
  in.machine = "Test CPU";
  in.version = "abc123";
  in.commands = {"pushgrasp eval --experiment e1"};
  const std::string md = RenderReport(in);
  EXPECT_THAT(md, HasSubstr("machine: Test CPU"));
  EXPECT_THAT(md, HasSubstr("abc123"));
  EXPECT_THAT(md, HasSubstr("## E1 collection"));
  EXPECT_THAT(md, HasSubstr("scenario of these trials: pile"));
  EXPECT_THAT(md, HasSubstr("11 (CV 42 %, 6–18)"));  // the paper's column
  EXPECT_THAT(md, HasSubstr("| all stones collected | 5/5 (100 %) | 1/2 (50 %) | – | 0/2 (0 %) |"));
  EXPECT_THAT(md, HasSubstr("8.0 (CV 35 %, 6–10)"));  // grasps 10, 6: sd 2.83
  EXPECT_THAT(md, HasSubstr("2 (1 failed)"));
  EXPECT_THAT(md, HasSubstr("failed: timeout after 9 s"));
  EXPECT_THAT(md, HasSubstr("| e1-push-s002 | ok | 3/5 (2) | 1 |"));  // truth (robot's), lost
  // Ok() counts one stone fewer than the container holds.
  EXPECT_THAT(md, HasSubstr("| robot's count = container's (trials) | – | 0/2 (2 stones "
                            "uncounted, 0 counted not held) | – | 0/1 (1 stones uncounted"));
  EXPECT_THAT(md, Not(HasSubstr("## E2")));
  EXPECT_THAT(md, Not(HasSubstr("## E3")));
  EXPECT_EQ(RenderReport(in), md);  // deterministic
}

TEST(ReportTest, NamesTheSeedSetOfEveryExperiment) {
  ReportInput in;
  in.results = {Ok("e1-push-s001", 5, 10, 2), Ok("e1-push-s002", 3, 6, 0),
                Ok("e1-push-s004", 3, 6, 0),  Ok("e2-near-s1001", 1, 2, 0),
                Ok("e2-near-s1002", 1, 2, 0), Ok("e2-near-s1500", 1, 2, 0)};
  const std::string md = RenderReport(in);
  EXPECT_THAT(md, HasSubstr("- seeds: tuning seeds 1–2, 4 and validation seeds 1001–1002 and "
                            "seeds 1500 (neither set)"));
  EXPECT_THAT(md, HasSubstr("Seeds: tuning seeds 1–2, 4. The parameters were tuned on the tuning "
                            "seeds: their figures are no claim. Claims come from the validation"));
  EXPECT_THAT(md, HasSubstr("Seeds: validation seeds 1001–1002 and seeds 1500 (neither set).\n"));
  EXPECT_EQ(DescribeSeeds(in.results, "e3"), "–");
}

TEST(ReportTest, FieldTableCountsTheStonesNotBesideABoulder) {
  ReportInput in;
  in.results = {Ok("field-push-s1001", 11, 12, 1), Ok("field-push-s1002", 10, 12, 0),
                FailedResult("field-push-s1003", "timeout after 900 s")};
  for (int i : {0, 1}) {
    TrialResult& r = in.results[i];
    r.scenario = "field";
    r.stones_total = 12;
    r.stones_beside_boulder = 1;
    r.views = 4;
    r.scans = 3;
    r.relocations = 2 + i;
    r.metres_driven = 2.0 + i;
    r.driving_s = 8.0;
  }
  in.results[0].beside_boulder_collected = 1;  // 10 of 11 free stones, and the boulder's
  const std::string md = RenderReport(in);
  EXPECT_THAT(md, HasSubstr("## Field: a site larger than one view"));
  EXPECT_THAT(md, HasSubstr("Scenario field"));
  // 10 + 10 of 11 + 11 free stones; per trial 0.909 both times; one failed trial.
  EXPECT_THAT(md, HasSubstr("| 3 (1 failed) | 20/22 (91 %) | 0.909 [0.909, 0.909] | 1/2 |"));
  EXPECT_THAT(md, HasSubstr("| field-push-s1001 | 10/11 | 1/1 | 13 | 2 | 2.00 | 4 | 3 |"));
  EXPECT_THAT(md, HasSubstr("| field-push-s1003 |"));
  EXPECT_THAT(md, Not(HasSubstr("## E1")));
}

TEST(ReportTest, FaultsTablePerClassAgainstNoFaults) {
  ReportInput in;
  in.results = {Ok("faults-none-s1001", 5, 5, 0), Ok("faults-none-s1002", 5, 6, 0),
                Ok("faults-slip-s1001", 4, 9, 0), Ok("faults-slip-s1002", 3, 8, 1),
                FailedResult("faults-all-s1001", "exit code 1: boom")};
  in.results[2].faults_injected = 3;
  in.results[3].faults_injected = 5;
  in.results[3].stones_sensed = 4;  // counted more than the container holds
  in.results[3].stones_lost = 2;
  in.results[3].stones_lost_container = 1;
  in.results[3].stop_reason = "robot_fault";
  const std::string md = RenderReport(in);
  EXPECT_THAT(md, HasSubstr("## Faults injected into the simulated robot"));
  EXPECT_THAT(md, HasSubstr("| none | 2 | 2/2 | 2/2 (100 %) | 5.00 [5.00, 5.00] (5–5) | – | 0 | 0 "
                            "| 0 | 0.0 | workspace_empty 2 |"));
  EXPECT_THAT(md, HasSubstr("| slip | 2 | 2/2 | 0/2 (0 %) |"));
  EXPECT_THAT(md, HasSubstr("| -1.50 | 1 | 1 | 1 | 4.0 | robot_fault 1, workspace_empty 1 |"));
  EXPECT_THAT(md, HasSubstr("| all | 1 (1 failed) | 0/1 |"));
  EXPECT_THAT(md, Not(HasSubstr("## Ablations")));
}

TEST(ReportTest, TableOneFromBenchJson) {
  const nlohmann::json bench = nlohmann::json::parse(R"({"cameras": [
    {"camera": "S_M", "width": 320, "height": 240, "frames": 4,
     "organized": {"outlier_ms": 0.5, "s1s2_cpu_ms": 2.0, "per_hypothesis_ms": 0.1, "hypotheses": 20},
     "pcl": {"outlier_ms": 30.0, "s1s2_cpu_ms": 60.0, "per_hypothesis_ms": 3.0, "hypotheses": 20}}]})");
  const std::vector<TimingRow> rows = TimingRowsFromBench(bench, "bench.json");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].backend, "organized");
  EXPECT_DOUBLE_EQ(rows[0].generate_filter_ms(), 1.5);
  EXPECT_DOUBLE_EQ(rows[0].per_hypothesis_outlier_ms(), 0.025);
  EXPECT_DOUBLE_EQ(rows[1].per_hypothesis_generate_filter_ms(), 1.5);
  ReportInput in;
  in.timing = rows;
  in.bench_frames = 4;
  const std::string md = RenderReport(in);
  EXPECT_THAT(md, HasSubstr("## E3 computation"));
  EXPECT_THAT(md, HasSubstr("| S_M | pcl | 320x240 | 20 | 30.000 | 30.000 | 60.000 | 1.5000 | "
                            "1.5000 | 3.0000 | 2.25 (0.66 / 1.59); PITX 8.81 (3.03 / 5.78) |"));
  nlohmann::json broken = bench;
  broken["cameras"][0]["pcl"].erase("outlier_ms");
  try {
    TimingRowsFromBench(broken, "bench.json");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("bench.json: cameras[0].pcl: missing field 'outlier_ms'"));
  }
}

TEST(ReportTest, NumberFormats) {
  EXPECT_EQ(Fixed(kNaN, 2), "–");
  EXPECT_EQ(Fixed(1.256, 2), "1.26");
  EXPECT_EQ(Percent(0.4166), "42 %");
  const std::vector<double> v = {1.0, 3.0};
  EXPECT_EQ(MeanCi(Describe(v), 1), "2.0 [-10.7, 14.7]");
}

}  // namespace
}  // namespace pushgrasp::eval
