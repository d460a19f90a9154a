#include "pushgrasp/eval/failures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pushgrasp::eval {
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Hand-made log lines in run's format (apps/run.cc): a bed centred at (0.75, 0) of 0.6 x 0.8 m,
// stones whose vertex box is centred on their body origin, a boulder at x 0.9-1.0 m.
struct Stone {
  double x, y, z = 0.77;
  double top = 0.04;
  bool on_bed = true;
};

json TrialLine(int stones, bool boulder = true) {
  json s = json::array();
  for (int i = 0; i < stones; ++i) {
    s.push_back({{"stone", i}, {"min_S", {-0.02, -0.02, -0.02}}, {"max_S", {0.02, 0.02, 0.02}}});
  }
  json j = {{"type", "trial"},
            {"bed", {{"centre_W", {0.75, 0.0, 0.75}}, {"length_m", 0.6}, {"width_m", 0.8}}},
            {"stones", s}};
  j["boulders"] = json::array();
  if (boulder)
    j["boulders"].push_back({{"min_W", {0.9, -0.05, 0.72}}, {"max_W", {1.0, 0.05, 0.9}}});
  return j;
}

json Before(const std::vector<Stone>& stones) {
  json t = json::array();
  for (std::size_t i = 0; i < stones.size(); ++i) {
    const Stone& s = stones[i];
    t.push_back({{"stone", i},
                 {"position_W", {s.x, s.y, s.z}},
                 {"quaternion_W", {1, 0, 0, 0}},
                 {"top_above_bed_m", s.top},
                 {"in_workspace", s.on_bed},
                 {"in_container", false}});
  }
  return t;
}

// A grasp at (x, y) closing along x_W over `opening` m, the box `across` m wide along y_W.
json GraspDecision(int action, const std::vector<Stone>& stones, double x, double y,
                   double opening = 0.04, double across = 0.04) {
  return {{"type", "decision"},
          {"action", action},
          {"decision", "grasp"},
          {"grasp",
           {{"position", {x, y, 0.77}},
            {"closing_W", {1, 0, 0}},
            {"opening_m", opening},
            {"box_m", {opening, across, 0.04}},
            {"segment", 1}}},
          {"truth_stones", Before(stones)}};
}

json PushDecision(int action, const std::vector<Stone>& stones, double x0, double y0, double x1,
                  double y1) {
  return {{"type", "decision"},
          {"action", action},
          {"decision", "push"},
          {"push", {{"kind", "move_object"}, {"start", {x0, y0, 0.76}}, {"end", {x1, y1, 0.76}}}},
          {"truth_stones", Before(stones)}};
}

// After the action: each stone's position and highest rise.
struct After {
  double x, y, z = 0.77;
  double rise = 0.0;
  bool on_bed = true;
};

json Truth(const std::vector<After>& after, int in_container) {
  json s = json::array();
  for (std::size_t i = 0; i < after.size(); ++i) {
    s.push_back({{"stone", i},
                 {"position_W", {after[i].x, after[i].y, after[i].z}},
                 {"max_rise_m", after[i].rise},
                 {"in_workspace", after[i].on_bed},
                 {"in_container", false}});
  }
  return {{"stones_in_container", in_container}, {"stones", s}};
}

json GraspOutcome(int action, const std::string& grasp, const std::string& transport,
                  bool collected, const std::vector<After>& after, int in_container) {
  return {{"type", "outcome"},      {"action", action},
          {"skill", "grasp"},       {"grasp", grasp},
          {"transport", transport}, {"load_N", 0.3},
          {"collected", collected}, {"truth", Truth(after, in_container)}};
}

json PushOutcome(int action, const std::string& push, double pushed_m,
                 const std::vector<After>& after, int in_container) {
  return {{"type", "outcome"},
          {"action", action},
          {"skill", "push"},
          {"push", push},
          {"pushed_m", pushed_m},
          {"too_heavy", false},
          {"truth", Truth(after, in_container)}};
}

std::string Log(const std::vector<json>& lines) {
  std::string out;
  for (const json& j : lines) out += j.dump() + "\n";
  return out;
}

// One grasp of a scene of stones and its outcome: the cause.
ActionAnalysis OneGrasp(const std::vector<Stone>& stones, double x, double y,
                        const std::string& grasp, const std::string& transport, bool collected,
                        const std::vector<After>& after, int in_container) {
  const TrialAnalysis a =
      AnalyseLog(Log({TrialLine(static_cast<int>(stones.size())), GraspDecision(0, stones, x, y),
                      GraspOutcome(0, grasp, transport, collected, after, in_container)}),
                 "log.jsonl");
  EXPECT_EQ(a.actions.size(), 1u);
  return a.actions.empty() ? ActionAnalysis{} : a.actions[0];
}

TEST(FailuresTest, AGraspThatFilledTheContainerIsCollectedWithItsCount) {
  const ActionAnalysis a = OneGrasp({{0.7, 0.0}, {0.72, 0.01}}, 0.71, 0.0, "grasped", "delivered",
                                    true, {{0.1, -0.3, 0.85, 0.2}, {0.1, -0.3, 0.86, 0.2}}, 2);
  EXPECT_EQ(a.cause, ActionCause::kCollected);
  EXPECT_FALSE(IsFailure(a.cause));
  EXPECT_EQ(a.stones_into_container, 2);
  EXPECT_EQ(a.outcome, "grasped/delivered");
  EXPECT_THAT(a.detail, HasSubstr("2 stones into the container"));
}

TEST(FailuresTest, NotLiftedGraspsByWhatTheStonesDid) {
  // No stone in the box: the nearest is 6 cm away.
  ActionAnalysis a =
      OneGrasp({{0.76, 0.0}}, 0.7, 0.0, "not_lifted", "none", false, {{0.76, 0.0}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kMissedSegment);
  EXPECT_TRUE(a.targets.empty());
  // Two stones in a 4 cm box (grown by the 1 cm margin): merged.
  a = OneGrasp({{0.69, 0.0}, {0.715, 0.0}}, 0.7, 0.0, "not_lifted", "none", false,
               {{0.69, 0.0}, {0.715, 0.0}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kMergedSegment);
  EXPECT_THAT(a.targets, ElementsAre(0, 1));
  // One stone standing 1.5 cm out of the gravel.
  a = OneGrasp({{0.7, 0.0, 0.77, 0.015}}, 0.7, 0.0, "not_lifted", "none", false, {{0.7, 0.0}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kStoneTooLow);
  EXPECT_THAT(a.detail, HasSubstr("top 1.5 cm"));
  // A 4 cm tall stone that rose 6 cm with the hand and was back on the bed at the verdict.
  a = OneGrasp({{0.7, 0.0}}, 0.7, 0.0, "not_lifted", "none", false, {{0.7, 0.0, 0.77, 0.06}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kSlippedInLift);
  // Carried to the top of the 12 cm lift with the fingers blocked at the verdict (the log's
  // finger angles 0.5 rad below the empty-closed sum): the sensors missed it. Fingers closed on
  // nothing: it slipped out.
  const std::vector<Stone> one = {{0.7, 0.0}};
  for (const double sum : {2.5, 2.9}) {
    json out = GraspOutcome(0, "not_lifted", "none", false, {{0.7, 0.0, 0.77, 0.12}}, 0);
    out["finger_sum_rad"] = sum;
    out["empty_closed_sum_rad"] = 3.0;
    const TrialAnalysis t =
        AnalyseLog(Log({TrialLine(1), GraspDecision(0, one, 0.7, 0.0), out}), "log.jsonl");
    EXPECT_EQ(t.actions.at(0).cause,
              sum < 2.7 ? ActionCause::kJudgedEmpty : ActionCause::kSlippedInLift);
    EXPECT_THAT(t.actions.at(0).detail, HasSubstr("load 0.30 N"));
  }
  // A stone shoved 5 cm sideways.
  a = OneGrasp({{0.7, 0.0}}, 0.7, 0.0, "not_lifted", "none", false, {{0.7, 0.05, 0.77, 0.005}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kPushedAside);
  // The stone in the box stayed; its neighbour 5 cm away moved 3 cm.
  a = OneGrasp({{0.7, 0.0}, {0.7, 0.05}}, 0.7, 0.0, "not_lifted", "none", false,
               {{0.7, 0.001}, {0.7, 0.08}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kClosedOnNeighbour);
  EXPECT_THAT(a.detail, HasSubstr("neighbour stone 1"));
  // The same with the neighbour lifted 5 cm.
  a = OneGrasp({{0.7, 0.0}, {0.7, 0.05}}, 0.7, 0.0, "not_lifted", "none", false,
               {{0.7, 0.0}, {0.7, 0.05, 0.77, 0.05}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kClosedOnNeighbour);
  // Nothing moved, nothing rose, the stone stands 4 cm out: no cause the log can tell.
  a = OneGrasp({{0.7, 0.0}}, 0.7, 0.0, "not_lifted", "none", false, {{0.7, 0.0}}, 0);
  EXPECT_EQ(a.cause, ActionCause::kNotLifted);
  EXPECT_TRUE(IsFailure(a.cause));
}

TEST(FailuresTest, SkillOutcomesComeFirst) {
  const std::vector<Stone> one = {{0.7, 0.0}};
  EXPECT_EQ(OneGrasp(one, 0.7, 0.0, "unreachable", "none", false, {{0.7, 0.0}}, 0).cause,
            ActionCause::kUnreachable);
  EXPECT_EQ(OneGrasp(one, 0.7, 0.0, "grasped", "unreachable", false, {{0.7, 0.0}}, 0).cause,
            ActionCause::kUnreachable);
  EXPECT_EQ(OneGrasp(one, 0.7, 0.0, "no_contact", "none", false, {{0.7, 0.0}}, 0).cause,
            ActionCause::kNoContact);
  EXPECT_EQ(OneGrasp(one, 0.7, 0.0, "grasped", "dropped", false, {{0.4, -0.1, 0.77, 0.2}}, 0).cause,
            ActionCause::kDroppedInCarry);
  // The sensors said delivered; the container did not grow.
  EXPECT_EQ(OneGrasp(one, 0.7, 0.0, "grasped", "delivered", true, {{0.3, -0.2, 0.6, 0.2}}, 0).cause,
            ActionCause::kCountedNotInBox);
}

TEST(FailuresTest, ALostStoneMakesTheGraspADrop) {
  const std::vector<Stone> one = {{0.7, 0.0}};
  const json lost = {{"type", "stone_lost"}, {"stone", 0}, {"from", "bed"}, {"action", 0}};
  const TrialAnalysis a = AnalyseLog(
      Log({TrialLine(1), GraspDecision(0, one, 0.7, 0.0), lost,
           GraspOutcome(0, "not_lifted", "none", false, {{0.2, 0.6, 0.1, 0.15, false}}, 0)}),
      "log.jsonl");
  ASSERT_EQ(a.actions.size(), 1u);
  EXPECT_EQ(a.actions[0].cause, ActionCause::kDroppedInCarry);
  EXPECT_THAT(a.actions[0].detail, HasSubstr("lost off the bed: stone 0"));
}

TEST(FailuresTest, PushesByWhereTheRodStoppedAndWhatMoved) {
  const std::vector<Stone> stones = {{0.8, 0.0}, {0.6, 0.3}};
  const auto push = [&](const std::string& outcome, double pushed, const std::vector<After>& after,
                        double x1 = 0.95, double y1 = 0.0) {
    const TrialAnalysis a = AnalyseLog(Log({TrialLine(2), PushDecision(3, stones, 0.7, 0.0, x1, y1),
                                            PushOutcome(3, outcome, pushed, after, 0)}),
                                       "log.jsonl");
    EXPECT_EQ(a.actions.size(), 1u);
    return a.actions.empty() ? ActionAnalysis{} : a.actions[0];
  };
  ActionAnalysis a = push("done", 0.25, {{0.9, 0.0}, {0.6, 0.3}});
  EXPECT_EQ(a.cause, ActionCause::kMoved);
  EXPECT_EQ(a.action, 3);
  EXPECT_THAT(a.targets, ElementsAre(0));  // the stone on the stroke, not the one off it
  EXPECT_EQ(push("done", 0.25, {{0.8, 0.0}, {0.6, 0.3}}).cause, ActionCause::kMovedNothing);
  // Stopped 18 cm along, its tip at x 0.88 m: 2 cm short of the boulder.
  a = push("too_heavy", 0.18, {{0.86, 0.0}, {0.6, 0.3}});
  EXPECT_EQ(a.cause, ActionCause::kStoppedOnBoulder);
  EXPECT_THAT(a.detail, HasSubstr("boulder 2.0 cm"));
  // Toward the wall at y -0.4 (no boulder there): stopped 2 cm from the wall.
  a = push("too_heavy", 0.38, {{0.8, 0.0}, {0.6, 0.3}}, 0.7, -0.5);
  EXPECT_EQ(a.cause, ActionCause::kStoppedAtWall);
  // Stopped 5 cm along, beside the stone it pushed, far from walls and boulder.
  a = push("too_heavy", 0.05, {{0.79, 0.0}, {0.6, 0.3}});
  EXPECT_EQ(a.cause, ActionCause::kStoppedOnStones);
  a = push("too_heavy", 0.01, {{0.8, 0.0}, {0.6, 0.3}}, 0.7, 0.25);
  EXPECT_EQ(a.cause, ActionCause::kStoppedOther);
  EXPECT_EQ(push("unreachable", 0.0, {{0.8, 0.0}, {0.6, 0.3}}).cause, ActionCause::kUnreachable);
  // The nearest of several boulders counts, and a log from before the field scenario (one
  // "boulder" box, or null) reads as a list of one (or none).
  json two = TrialLine(2);
  two["boulders"].push_back({{"min_W", {0.2, 0.9, 0.72}}, {"max_W", {0.3, 1.0, 0.9}}});
  json single = TrialLine(2);
  single["boulder"] = single["boulders"][0];
  single.erase("boulders");
  json none = TrialLine(2);
  none["boulder"] = nullptr;
  none.erase("boulders");
  const auto stopped_near = [&](const json& trial) {
    const TrialAnalysis t =
        AnalyseLog(Log({trial, PushDecision(3, stones, 0.7, 0.0, 0.95, 0.0),
                        PushOutcome(3, "too_heavy", 0.18, {{0.86, 0.0}, {0.6, 0.3}}, 0)}),
                   "log.jsonl");
    return t.actions.empty() ? ActionCause{} : t.actions[0].cause;
  };
  EXPECT_EQ(stopped_near(two), ActionCause::kStoppedOnBoulder);
  EXPECT_EQ(stopped_near(single), ActionCause::kStoppedOnBoulder);
  EXPECT_NE(stopped_near(none), ActionCause::kStoppedOnBoulder);
  const json lost = {{"type", "stone_lost"}, {"stone", 0}, {"from", "bed"}, {"action", 3}};
  const TrialAnalysis off =
      AnalyseLog(Log({TrialLine(2), PushDecision(3, stones, 0.7, 0.0, 0.95, 0.0), lost,
                      PushOutcome(3, "done", 0.25, {{1.2, 0.0, 0.6, 0.0, false}, {0.6, 0.3}}, 0)}),
                 "log.jsonl");
  EXPECT_EQ(off.actions.at(0).cause, ActionCause::kPushedOffBed);
}

TEST(FailuresTest, TheContainerCountCarriesFromActionToAction) {
  const std::vector<Stone> two = {{0.7, 0.0}, {0.6, 0.2}};
  const TrialAnalysis a = AnalyseLog(
      Log({TrialLine(2), GraspDecision(0, two, 0.7, 0.0),
           GraspOutcome(0, "grasped", "delivered", true, {{0.1, -0.3, 0.85, 0.2}, {0.6, 0.2}}, 1),
           json{{"type", "perception"}, {"frame", 9}},
           GraspDecision(1, {{0.1, -0.3, 0.85, 0.0, false}, {0.6, 0.2}}, 0.6, 0.2),
           GraspOutcome(1, "grasped", "delivered", true,
                        {{0.1, -0.3, 0.85, 0.0}, {0.3, -0.3, 0.6, 0.2, false}}, 1)}),
      "log.jsonl");
  ASSERT_EQ(a.actions.size(), 2u);
  EXPECT_EQ(a.actions[0].cause, ActionCause::kCollected);
  EXPECT_EQ(a.actions[1].cause, ActionCause::kCountedNotInBox);
  EXPECT_EQ(a.actions[1].stones_into_container, 0);
}

TEST(FailuresTest, BadLogsNameTheLineAndTheField) {
  const std::vector<Stone> one = {{0.7, 0.0}};
  const auto error = [](const std::string& log) {
    try {
      AnalyseLog(log, "t/log.jsonl");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error(""), HasSubstr("t/log.jsonl: no trial line"));
  EXPECT_THAT(error("{\"type\": \"trial\"\n"), HasSubstr("t/log.jsonl:1: not valid JSON"));
  json old = TrialLine(1);
  old.erase("boulders");
  EXPECT_THAT(error(Log({old})), HasSubstr("t/log.jsonl:1: missing field 'boulders'"));
  json decision = GraspDecision(0, one, 0.7, 0.0);
  decision["grasp"].erase("box_m");
  EXPECT_THAT(error(Log({TrialLine(1), decision,
                         GraspOutcome(0, "not_lifted", "none", false, {{0.7, 0.0}}, 0)})),
              HasSubstr("t/log.jsonl:2: missing field 'box_m'"));
  json outcome = GraspOutcome(0, "not_lifted", "none", false, {{0.7, 0.0}}, 0);
  outcome["truth"]["stones"][0]["max_rise_m"] = "high";
  EXPECT_THAT(error(Log({TrialLine(1), GraspDecision(0, one, 0.7, 0.0), outcome})),
              HasSubstr("t/log.jsonl:3: field 'max_rise_m' is not a number"));
  EXPECT_THAT(
      error(Log({TrialLine(1), GraspOutcome(0, "not_lifted", "none", false, {{0.7, 0.0}}, 0)})),
      HasSubstr("t/log.jsonl:2: an outcome of action 0 without its decision line"));
  for (const json& action : {json(1e300), json(-1), json(0.5), json("0")}) {
    json bad = GraspDecision(0, one, 0.7, 0.0);
    bad["action"] = action;
    EXPECT_THAT(error(Log({TrialLine(1), bad})),
                HasSubstr("t/log.jsonl:2: field 'action' is not a whole number"))
        << action;
  }
  json stranger = GraspDecision(0, {{0.7, 0.0}, {0.6, 0.0}}, 0.7, 0.0);
  EXPECT_THAT(error(Log({TrialLine(1), stranger})), HasSubstr("not a stone of the trial line"));
  FailureParams p;
  p.shoved_m = p.moved_m;
  EXPECT_THROW(AnalyseLog(Log({TrialLine(1)}), "x", p), std::invalid_argument);
}

TEST(FailuresTest, CsvAndTablesCountTheFailedActionsByVariant) {
  const std::vector<Stone> one = {{0.7, 0.0, 0.77, 0.015}};
  const std::string log =
      Log({TrialLine(1), GraspDecision(0, one, 0.7, 0.0),
           GraspOutcome(0, "not_lifted", "none", false, {{0.7, 0.0}}, 0),
           GraspDecision(1, one, 0.7, 0.0),
           GraspOutcome(1, "grasped", "delivered", true, {{0.1, -0.3, 0.85, 0.2}}, 1)});
  const TrialAnalysis a = AnalyseLog(log, "log.jsonl");
  const std::vector<AnalysedTrial> trials = {{"e1-push-s001", "e1", "push", 1, a},
                                             {"e1-push-s1001", "e1", "push", 1001, a},
                                             {"e1-no_push-s001", "e1", "no_push", 1, a}};
  const std::string csv = WriteFailuresCsv(trials);
  EXPECT_THAT(csv, HasSubstr("e1-push-s001,e1,push,1,tuning,0,grasp,not_lifted/none,"
                             "stone_too_low,0,0,\"stone 0: top 1.5 cm"));
  EXPECT_THAT(csv, HasSubstr("e1-push-s1001,e1,push,1001,validation,0,"));
  EXPECT_THAT(csv, ::testing::Not(HasSubstr("collected,")));  // successes are no rows
  const std::string md = RenderFailureTables(trials);
  EXPECT_THAT(md, HasSubstr("### e1"));
  EXPECT_THAT(md, HasSubstr("| cause | what it means | push | no_push |"));
  EXPECT_THAT(md, HasSubstr("| trials analysed | | 2 | 1 |"));
  EXPECT_THAT(md, HasSubstr("| grasps (failed) | | 4 (2) | 2 (1) |"));
  EXPECT_THAT(md, HasSubstr("| grasp: stone_too_low | "));
  EXPECT_THAT(md, HasSubstr(" | 2 | 1 |\n"));
  EXPECT_EQ(RenderFailureTables({}), "");
}

}  // namespace
}  // namespace pushgrasp::eval
