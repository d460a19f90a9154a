#pragma once
// The failure analysis of a trial: every grasp and push of a `pushgrasp run` log (log.jsonl)
// classified by its cause, from what the log says the robot did and what the simulator's truth
// says the stones did (scoring only: nothing here feeds the pipeline). Per action the log holds
// the stones' poses and the touching pairs at the decision, the grasp box or push stroke, the
// skill's outcome, and after the action each stone's place and how high it rose during it
// (apps/run.cc). failures.csv and report.md's failure tables come from here. Pure: text in,
// structs and text out.

#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/eval/results.h"

namespace pushgrasp::eval {

/// The cause of an action's outcome. The successes are kCollected and kMoved; everything else is
/// a failure.
enum class ActionCause {
  kCollected,          ///< grasp: at least one stone went into the container
  kUnreachable,        ///< grasp or push: the arm could not get there (IK, timeout)
  kNoContact,          ///< grasp: the descent touched nothing
  kMissedSegment,      ///< grasp: no stone in the grasped box (gravel, or a box off its stone)
  kMergedSegment,      ///< grasp: the grasped box covered two or more stones, none lifted
  kStoneTooLow,        ///< grasp: the one stone in the box stands too little out of the gravel
  kClosedOnNeighbour,  ///< grasp: the fingers moved or lifted a stone beside the box instead
  kPushedAside,        ///< grasp: the fingers shoved the stone away instead of closing on it
  kSlippedInLift,      ///< grasp: the stone rose with the hand and was out of it at the verdict
  kJudgedEmpty,        ///< grasp: held to the top of the lift, fingers on it, verdict not lifted
  kDroppedInCarry,     ///< grasp: lifted, then lost on the way to the container
  kCountedNotInBox,    ///< grasp: the sensors said delivered, the container holds nothing new
  kNotLifted,          ///< grasp: one graspable stone in the box, not lifted, nothing else seen
  kMoved,              ///< push: a stone on the stroke moved
  kStoppedOnBoulder,   ///< push: stopped on force near the boulder
  kStoppedAtWall,      ///< push: stopped on force near a wall of the bed
  kStoppedOnStones,    ///< push: stopped on force with stones at the rod
  kStoppedOther,       ///< push: stopped on force with nothing near (the gravel)
  kMovedNothing,       ///< push: ran its stroke, no stone moved
  kPushedOffBed,       ///< push: a stone left the bed
};
std::string_view ToString(ActionCause c);
/// A few words on what the cause means (the report's legend).
std::string_view Describe(ActionCause c);
bool IsFailure(ActionCause c);

struct FailureParams {
  /// A stone is in a grasp box when its centre is within the box's footprint grown by this, m,
  /// >= 0.
  double box_margin_m = 0.01;
  /// A stone that rose at least this much during the action was lifted, m, > 0 (the lift is
  /// 12 cm; the gravel's bumps and a shove move stones by a few millimetres).
  double lifted_m = 0.03;
  /// A stone that moved at least this much (its centre, in 3D) was moved by the action, m, > 0.
  double moved_m = 0.01;
  /// A stone the fingers moved at least this far horizontally without lifting it was shoved
  /// aside, m, > moved_m.
  double shoved_m = 0.03;
  /// A stone that rose at least this much went up with the hand to the top of the lift, m, >
  /// lifted_m (3/4 of the skill's 12 cm lift).
  double top_of_lift_m = 0.09;
  /// The fingers were blocked by something at the verdict when their angle sum was below the
  /// empty-closed sum less this, rad, > 0 (the skill's finger_margin_rad).
  double finger_margin_rad = 0.3;
  /// A stone whose top stands less than this out of the gravel is too low to grasp, m, > 0 (the
  /// issue's 2.2 cm: the 3 cm stones standing 2 cm out of it).
  double low_top_m = 0.022;
  /// Stones beside a grasp box are its neighbours up to this distance of their centre from the
  /// grasp point, m, > 0.
  double neighbour_m = 0.08;
  /// A stone is on a push's stroke when its centre is within this of the stroke, m, > 0 (the
  /// rod's radius and half a stone).
  double stroke_reach_m = 0.04;
  /// A push that stopped on force stopped on the boulder, a wall or stones when its rod tip was
  /// within this of them (boulder box, wall, stone centre), m, > 0.
  double obstacle_m = 0.06;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

/// One grasp or push.
struct ActionAnalysis {
  int action = 0;       ///< the log's action index
  std::string skill;    ///< "grasp" or "push"
  std::string outcome;  ///< what the robot's sensors said: "grasped/delivered", "too_heavy"
  ActionCause cause = ActionCause::kNotLifted;
  int stones_into_container = 0;  ///< truth: the container's count after less before
  std::vector<int> targets;       ///< truth: stones in the grasp box / on the push stroke
  std::string detail;             ///< the evidence, a few words
};

struct TrialAnalysis {
  std::vector<ActionAnalysis> actions;  ///< every grasp and push, in order
};

/// Classifies every grasp and push of a log.jsonl text. Throws std::invalid_argument naming
/// `source`, the line and the field for a malformed line or a log without the per-stone truth
/// (written by run since the failure analysis: older logs cannot be analysed).
TrialAnalysis AnalyseLog(const std::string& log_jsonl, const std::string& source,
                         const FailureParams& params = {});

/// A trial's analysis with its identity, for the tables.
struct AnalysedTrial {
  std::string id, experiment, variant;
  std::uint64_t seed = 0;
  TrialAnalysis analysis;
};

/// failures.csv: one row per failed action (trial, seed set, action, skill, the robot's outcome,
/// cause, targets, detail), in the given order.
std::string WriteFailuresCsv(const std::vector<AnalysedTrial>& trials);

/// report.md's section: per experiment a table of the failed actions' causes (rows, most
/// frequent first) by variant (columns), with the attempts; "" without trials.
std::string RenderFailureTables(const std::vector<AnalysedTrial>& trials);

}  // namespace pushgrasp::eval
