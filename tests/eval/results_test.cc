#include "pushgrasp/eval/results.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace pushgrasp::eval {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr const char* kSummary = R"({
  "scenario": "pile", "seed": 3, "camera": "S_M", "backend": "organized", "push": true,
  "stones_total": 5, "stones_collected": 4, "stones_collected_sensed": 4, "grasps": 7,
  "stones_lost": [{"stone": 2, "from": "container", "action": 6}],
  "grasp_failures": 3, "pushes": 2, "push_failures": 1, "border_pushes": 1, "too_heavy": 1,
  "scans": 0, "actions": 9, "frames": 123, "stop_reason": "workspace_empty", "stop_detail": "",
  "sim_time_s": 81.25, "wall_time_s": 33.5, "planning_ms_per_action": 1.75,
  "decision_ms": {"action_selection": 1.5, "grasp_selection": 0.125, "push_generation": 0.25}})";

template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ResultsTest, ReadsASummary) {
  const TrialResult r = ResultFromSummary("e1-push-s003", kSummary, "summary.json");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.experiment, "e1");
  EXPECT_EQ(r.variant, "push");
  EXPECT_EQ(r.seed, 3u);
  EXPECT_EQ(r.stones_collected, 4);
  EXPECT_EQ(r.stones_sensed, 4);
  EXPECT_EQ(r.stones_lost, 1);
  EXPECT_EQ(r.grasp_failures, 3);
  EXPECT_EQ(r.border_pushes, 1);
  EXPECT_EQ(r.too_heavy, 1);
  EXPECT_EQ(r.frames, 123);
  EXPECT_EQ(r.stop_reason, "workspace_empty");
  EXPECT_EQ(r.sim_time_s, 81.25);
  EXPECT_EQ(r.planning_ms_per_action, 1.75);
  EXPECT_EQ(r.action_selection_ms, 1.5);
  EXPECT_EQ(r.grasp_selection_ms, 0.125);
  EXPECT_EQ(r.push_generation_ms, 0.25);
  EXPECT_EQ(r.stones_lost_container, 1);
  EXPECT_EQ(r.faults_injected, 0);  // a summary from before the faults has none
}

TEST(ResultsTest, ReadsTheInjectedFaultsAndWhereStonesWereLost) {
  std::string s = kSummary;
  s.replace(s.find("\"stones_lost\": [{"), 17,
            "\"faults_injected\": {\"slip\": 2, \"ft_spike\": 5},\n"
            "  \"stones_lost\": [{\"stone\": 1, \"from\": \"bed\"}, {");
  const TrialResult r = ResultFromSummary("faults-all-s003", s, "summary.json");
  EXPECT_EQ(r.variant, "all");
  EXPECT_EQ(r.stones_lost, 2);
  EXPECT_EQ(r.stones_lost_container, 1);
  EXPECT_EQ(r.faults_injected, 7);
  std::string bad = s;
  bad.replace(bad.find("\"slip\": 2"), 9, "\"slip\": \"x\"");
  EXPECT_THAT(ErrorOf([&] { ResultFromSummary("faults-all-s003", bad, "x.json"); }),
              AllOf(HasSubstr("x.json"), HasSubstr("'slip'")));
}

TEST(ResultsTest, ACsvFromBeforeTheFaultColumnsStillReads) {
  const std::string csv = WriteResultsCsv({ResultFromSummary("e1-push-s003", kSummary, "s")});
  const std::size_t header_end = csv.find('\n');
  std::string header = csv.substr(0, header_end), row = csv.substr(header_end + 1);
  // The optional columns, the faults', the field's and the seed set, are the last ones.
  const std::string tail =
      ",stones_lost_container,faults_injected,views,scans,looks,relocations,metres_driven,"
      "driving_s,stones_beside_boulder,beside_boulder_collected,seed_set";
  ASSERT_EQ(header.substr(header.size() - tail.size()), tail);
  header.resize(header.size() - tail.size());
  for (int i = 0; i < 11; ++i) row = row.substr(0, row.rfind(','));
  row += "\n";
  const std::vector<TrialResult> back = ReadResultsCsv(header + "\n" + row, "old.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].stones_lost_container, 0);
  EXPECT_EQ(back[0].grasps, 7);
}

TEST(ResultsTest, AFieldSummaryGivesScanningAndDriving) {
  std::string field = kSummary;
  field.replace(field.find("\"scans\": 0"), 10,
                "\"scans\": 3, \"views\": 4, \"looks\": 1, \"relocations\": 2, "
                "\"metres_driven\": 2.5, \"driving_s\": 10.25, \"stones_beside_boulder\": 1, "
                "\"beside_boulder_collected\": 0");
  const TrialResult r = ResultFromSummary("field-push-s003", field, "summary.json");
  EXPECT_EQ(r.views, 4);
  EXPECT_EQ(r.scans, 3);
  EXPECT_EQ(r.looks, 1);
  EXPECT_EQ(r.relocations, 2);
  EXPECT_EQ(r.metres_driven, 2.5);
  EXPECT_EQ(r.driving_s, 10.25);
  EXPECT_EQ(r.stones_beside_boulder, 1);
  const std::vector<TrialResult> back = ReadResultsCsv(WriteResultsCsv({r}), "r.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].relocations, 2);
  EXPECT_EQ(back[0].metres_driven, 2.5);
  EXPECT_EQ(back[0].stones_beside_boulder, 1);
  // A summary from before the field has none of them.
  EXPECT_EQ(ResultFromSummary("e1-push-s003", kSummary, "s").relocations, 0);
  // With relocations, the rest is required.
  std::string partial = kSummary;
  partial.replace(partial.find("\"scans\": 0"), 10, "\"scans\": 0, \"relocations\": 1");
  EXPECT_THAT(ErrorOf([&] { ResultFromSummary("field-push-s003", partial, "x.json"); }),
              HasSubstr("missing field 'views'"));
}

TEST(ResultsTest, BadSummariesNameTheField) {
  EXPECT_THAT(ErrorOf([] { ResultFromSummary("e1-push-s003", "{\"scenario\": ", "x.json"); }),
              AllOf(HasSubstr("x.json"), HasSubstr("not valid JSON")));
  std::string missing = kSummary;
  missing.replace(missing.find("\"grasps\""), 8, "\"grosps\"");
  EXPECT_THAT(ErrorOf([&] { ResultFromSummary("e1-push-s003", missing, "x.json"); }),
              AllOf(HasSubstr("x.json"), HasSubstr("missing field 'grasps'")));
  std::string no_lost = kSummary;
  no_lost.replace(no_lost.find("\"stones_lost\""), 13, "\"stones_left\"");
  EXPECT_THAT(ErrorOf([&] { ResultFromSummary("e1-push-s003", no_lost, "x.json"); }),
              HasSubstr("missing field 'stones_lost'"));
  std::string lost_count = kSummary;
  lost_count.replace(lost_count.find("[{\"stone\": 2, \"from\": \"container\", \"action\": 6}]"),
                     48, "1");
  EXPECT_THAT(ErrorOf([&] { ResultFromSummary("e1-push-s003", lost_count, "x.json"); }),
              HasSubstr("field 'stones_lost' has the wrong type"));
  std::string typed = kSummary;
  typed.replace(typed.find("\"actions\": 9"), 12, "\"actions\": \"9\"");
  EXPECT_THAT(ErrorOf([&] { ResultFromSummary("e1-push-s003", typed, "x.json"); }),
              HasSubstr("field 'actions' has the wrong type"));
  EXPECT_THAT(ErrorOf([] { ResultFromSummary("e1-push-s004", kSummary, "x.json"); }),
              HasSubstr("field 'seed' is 3"));
  EXPECT_THAT(ErrorOf([] { ResultFromSummary("nonsense", kSummary, "x.json"); }),
              HasSubstr("trial id 'nonsense'"));
}

TEST(ResultsTest, CsvRoundTripsEveryField) {
  std::vector<TrialResult> rows = {
      ResultFromSummary("e1-push-s003", kSummary, "s.json"),
      FailedResult("e2-near-s001", "exit code 1: \"bad\", really\nyes")};
  rows[1].scenario = "boulder_near";
  const std::string csv = WriteResultsCsv(rows);
  const std::vector<TrialResult> back = ReadResultsCsv(csv, "r.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(WriteResultsCsv(back), csv);
  EXPECT_EQ(back[0].planning_ms_per_action, 1.75);
  EXPECT_EQ(back[0].stones_total, 5);
  EXPECT_FALSE(back[1].ok);
  EXPECT_EQ(back[1].reason, "exit code 1: \"bad\", really\nyes");
  EXPECT_EQ(back[1].scenario, "boulder_near");
}

TEST(ResultsTest, EveryRowNamesTheSeedSetOfItsSeed) {
  const std::string csv =
      WriteResultsCsv({FailedResult("e1-push-s003", "x"), FailedResult("e1-push-s1003", "x"),
                       FailedResult("e1-push-s300", "x")});
  EXPECT_THAT(csv, HasSubstr(",seed_set\n"));
  EXPECT_THAT(csv, HasSubstr(",tuning\n"));
  EXPECT_THAT(csv, HasSubstr(",validation\n"));
  EXPECT_THAT(csv, HasSubstr(",other\n"));
  EXPECT_EQ(ReadResultsCsv(csv, "r.csv").size(), 3u);
  std::string bad = csv;
  bad.replace(bad.find(",tuning\n"), 8, ",tunin\n");
  EXPECT_THAT(ErrorOf([&] { ReadResultsCsv(bad, "r.csv"); }), HasSubstr("seed_set"));
}

TEST(ResultsTest, CorruptCsvNamesLineAndColumn) {
  const std::string good = WriteResultsCsv({ResultFromSummary("e1-push-s003", kSummary, "s")});
  EXPECT_THAT(ErrorOf([] { ReadResultsCsv("", "r.csv"); }), HasSubstr("r.csv: empty"));
  std::string bad_number = good;
  bad_number.replace(bad_number.find(",7,3,"), 5, ",x7,3,");
  EXPECT_THAT(ErrorOf([&] { ReadResultsCsv(bad_number, "r.csv"); }),
              AllOf(HasSubstr("r.csv:2"), HasSubstr("column 'grasps'"), HasSubstr("'x7'")));
  std::string short_row = good.substr(0, good.size() - 1);
  short_row = short_row.substr(0, short_row.rfind(',')) + "\n";
  EXPECT_THAT(ErrorOf([&] { ReadResultsCsv(short_row, "r.csv"); }),
              AllOf(HasSubstr("r.csv:2"), HasSubstr("37 fields, the header has 38")));
  std::string no_column = good;
  no_column.replace(no_column.find("too_heavy"), 9, "too_light");
  EXPECT_THAT(ErrorOf([&] { ReadResultsCsv(no_column, "r.csv"); }),
              HasSubstr("unknown column 'too_light'"));
  EXPECT_THAT(ErrorOf([&] { ReadResultsCsv(good + "\"open", "r.csv"); }),
              HasSubstr("unterminated"));
  std::string bad_status = good;
  bad_status.replace(bad_status.find(",ok,"), 4, ",fine,");
  EXPECT_THAT(ErrorOf([&] { ReadResultsCsv(bad_status, "r.csv"); }), HasSubstr("'status'"));
}

TEST(ResultsTest, SortsInReportOrder) {
  std::vector<TrialResult> rows = {
      FailedResult("ablations-no_trim-s001", "x"), FailedResult("e1-no_push-s001", "x"),
      FailedResult("e1-push-s010", "x"), FailedResult("e1-push-s002", "x")};
  SortResults(&rows);
  EXPECT_EQ(rows[0].id, "e1-push-s002");
  EXPECT_EQ(rows[1].id, "e1-push-s010");
  EXPECT_EQ(rows[2].id, "e1-no_push-s001");
  EXPECT_EQ(rows[3].id, "ablations-no_trim-s001");
}

}  // namespace
}  // namespace pushgrasp::eval
