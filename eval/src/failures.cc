#include "pushgrasp/eval/failures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "pushgrasp/eval/plan.h"
#include "pushgrasp/eval/results.h"

namespace pushgrasp::eval {
namespace {

using nlohmann::json;
using V3 = std::array<double, 3>;

constexpr ActionCause kAllCauses[] = {
    ActionCause::kCollected,         ActionCause::kUnreachable,     ActionCause::kNoContact,
    ActionCause::kMissedSegment,     ActionCause::kMergedSegment,   ActionCause::kStoneTooLow,
    ActionCause::kClosedOnNeighbour, ActionCause::kPushedAside,     ActionCause::kSlippedInLift,
    ActionCause::kJudgedEmpty,       ActionCause::kDroppedInCarry,  ActionCause::kCountedNotInBox,
    ActionCause::kNotLifted,         ActionCause::kMoved,           ActionCause::kStoppedOnBoulder,
    ActionCause::kStoppedAtWall,     ActionCause::kStoppedOnStones, ActionCause::kStoppedOther,
    ActionCause::kMovedNothing,      ActionCause::kPushedOffBed};

V3 Sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Norm(const V3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
double NormXy(const V3& a) { return std::hypot(a[0], a[1]); }

// v rotated by the unit quaternion q = (w, x, y, z).
V3 Rotate(const std::array<double, 4>& q, const V3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const V3 t = {2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])};
  return {v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]),
          v[2] + w * t[2] + (x * t[1] - y * t[0])};
}

// Distance in the plane from p to the segment a-b.
double DistanceToSegmentXy(const V3& p, const V3& a, const V3& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

std::string Fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string Cm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f cm", 100.0 * m);
  return buf;
}

// Reads fields of one log line, naming the line in its errors.
class Line {
 public:
  Line(const json& j, std::string where) : j_(j), where_(std::move(where)) {}
  const json& Get(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) {
      throw std::invalid_argument(where_ + ": missing field '" + key + "'");
    }
    return j[key];
  }
  const json& Get(const char* key) const { return Get(j_, key); }
  double Number(const json& j, const char* key) const {
    const json& v = Get(j, key);
    if (!v.is_number()) throw Bad(key, "is not a number");
    return v.get<double>();
  }
  // A whole number in [0, 10^6] (stone and action indices, counts).
  int Int(const json& j, const char* key) const {
    const json& v = Get(j, key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > 1000000) {
      throw Bad(key, "is not a whole number in [0, 1000000]");
    }
    return static_cast<int>(v.get<std::int64_t>());
  }
  std::string String(const json& j, const char* key) const {
    const json& v = Get(j, key);
    if (!v.is_string()) throw Bad(key, "is not a string");
    return v.get<std::string>();
  }
  bool Bool(const json& j, const char* key) const {
    const json& v = Get(j, key);
    if (!v.is_boolean()) throw Bad(key, "is not true or false");
    return v.get<bool>();
  }
  template <std::size_t N>
  std::array<double, N> Vector(const json& j, const char* key) const {
    const json& v = Get(j, key);
    if (!v.is_array() || v.size() != N) {
      throw Bad(key, "is not a list of " + std::to_string(N) + " numbers");
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      if (!v[i].is_number()) throw Bad(key, "is not a list of numbers");
      out[i] = v[i].get<double>();
    }
    return out;
  }
  const json& Array(const json& j, const char* key) const {
    const json& v = Get(j, key);
    if (!v.is_array()) throw Bad(key, "is not a list");
    return v;
  }
  std::invalid_argument Bad(const std::string& key, const std::string& what) const {
    return std::invalid_argument(where_ + ": field '" + key + "' " + what);
  }
  const std::string& where() const { return where_; }

 private:
  const json& j_;
  std::string where_;
};

struct StoneBefore {
  V3 origin{};  // body origin, W
  V3 centre{};  // centre of its vertices' box, W
  double top_m = 0.0;
  bool on_bed = false;
};
struct StoneAfter {
  V3 origin{};
  double rise_m = 0.0;
  bool on_bed = false;
};

struct TrialLog {
  std::vector<V3> centre_S;  // per stone, the centre of its box in its body frame
  V3 bed_centre{};
  double bed_half_x = 0.0, bed_half_y = 0.0;
  std::vector<std::pair<V3, V3>> boulders;  // min, max in W
};

struct Decision {
  std::string where;  // its line, for errors
  int action = -1;
  std::string type;
  json body;
  std::vector<StoneBefore> stones;
};

std::vector<StoneAfter> ReadAfter(const Line& l, const json& truth) {
  std::vector<StoneAfter> out;
  const json& stones = l.Array(truth, "stones");
  for (const json& s : stones) {
    const int i = l.Int(s, "stone");
    if (i > 10000) throw l.Bad("stone", "is out of range (at most 10000 stones)");
    if (static_cast<std::size_t>(i) >= out.size()) out.resize(static_cast<std::size_t>(i) + 1);
    StoneAfter& a = out[static_cast<std::size_t>(i)];
    a.origin = l.Vector<3>(s, "position_W");
    a.rise_m = l.Number(s, "max_rise_m");
    a.on_bed = l.Bool(s, "in_workspace");
  }
  return out;
}

std::vector<StoneBefore> ReadBefore(const Line& l, const json& truth, const TrialLog& trial) {
  std::vector<StoneBefore> out;
  for (const json& s : truth) {
    const int i = l.Int(s, "stone");
    if (i < 0 || static_cast<std::size_t>(i) >= trial.centre_S.size()) {
      throw l.Bad("stone", "is not a stone of the trial line");
    }
    if (static_cast<std::size_t>(i) >= out.size()) out.resize(static_cast<std::size_t>(i) + 1);
    StoneBefore& b = out[static_cast<std::size_t>(i)];
    b.origin = l.Vector<3>(s, "position_W");
    const std::array<double, 4> q = l.Vector<4>(s, "quaternion_W");
    const V3 c = Rotate(q, trial.centre_S[static_cast<std::size_t>(i)]);
    b.centre = {b.origin[0] + c[0], b.origin[1] + c[1], b.origin[2] + c[2]};
    b.top_m = l.Number(s, "top_above_bed_m");
    b.on_bed = l.Bool(s, "in_workspace");
  }
  return out;
}

std::string TargetsText(const std::vector<int>& t) {
  std::string out;
  for (const int i : t) out += (out.empty() ? "" : " ") + std::to_string(i);
  return out;
}

ActionAnalysis ClassifyGrasp(const Line& l, const json& outcome, const Decision& d,
                             const std::vector<StoneAfter>& after, const std::vector<int>& lost,
                             int into_container, const FailureParams& p) {
  ActionAnalysis a;
  a.skill = "grasp";
  const std::string g = l.String(outcome, "grasp"), t = l.String(outcome, "transport");
  a.outcome = g + "/" + t;
  a.stones_into_container = into_container;
  const Line dl(d.body, d.where);
  const json& grasp = dl.Get("grasp");
  const V3 at = dl.Vector<3>(grasp, "position");
  V3 closing = dl.Vector<3>(grasp, "closing_W");
  const double opening = dl.Number(grasp, "opening_m");
  const V3 box = dl.Vector<3>(grasp, "box_m");
  const double cn = std::hypot(closing[0], closing[1]);
  closing = cn > 1e-9 ? V3{closing[0] / cn, closing[1] / cn, 0.0} : V3{1.0, 0.0, 0.0};
  const V3 across = {-closing[1], closing[0], 0.0};
  const double half_open = 0.5 * opening + p.box_margin_m;
  const double half_across = 0.5 * std::max(0.0, box[0] + box[1] - opening) + p.box_margin_m;
  std::vector<int> neighbours;
  for (std::size_t i = 0; i < d.stones.size() && i < after.size(); ++i) {
    const StoneBefore& s = d.stones[i];
    if (!s.on_bed) continue;
    const V3 r = Sub(s.centre, at);
    const double u = r[0] * closing[0] + r[1] * closing[1];
    const double v = r[0] * across[0] + r[1] * across[1];
    if (std::abs(u) <= half_open && std::abs(v) <= half_across) {
      a.targets.push_back(static_cast<int>(i));
    } else if (NormXy(r) <= p.neighbour_m) {
      neighbours.push_back(static_cast<int>(i));
    }
  }
  const auto moved = [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    return Norm(Sub(after[k].origin, d.stones[k].origin));
  };
  const auto moved_xy = [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    return NormXy(Sub(after[k].origin, d.stones[k].origin));
  };
  const auto rise = [&](int i) { return after[static_cast<std::size_t>(i)].rise_m; };
  const auto most = [&](const std::vector<int>& v, auto f) {
    int best = -1;
    for (const int i : v) {
      if (best < 0 || f(i) > f(best)) best = i;
    }
    return best;
  };
  const auto stone_text = [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    return "stone " + std::to_string(i) + ": top " + Cm(d.stones[k].top_m) + ", moved " +
           Cm(moved(i)) + ", rose " + Cm(after[k].rise_m);
  };
  const int target = most(a.targets, rise);
  const int neighbour = most(neighbours, moved);
  std::string detail = a.targets.empty() ? "no stone in the box" : stone_text(target);
  if (neighbour >= 0) detail += "; neighbour " + stone_text(neighbour);
  a.detail = detail;
  const bool sensed_collected = l.Bool(outcome, "collected");
  if (into_container > 0) {
    a.cause = ActionCause::kCollected;
    a.detail = std::to_string(into_container) + " stone" + (into_container > 1 ? "s" : "") +
               " into the container";
    if (!sensed_collected) a.detail += " (the sensors said it failed)";
    return a;
  }
  if (g == "unreachable" || g == "timeout" || t == "unreachable") {
    a.cause = ActionCause::kUnreachable;
  } else if (g == "no_contact") {
    a.cause = ActionCause::kNoContact;
  } else if (sensed_collected) {
    a.cause = ActionCause::kCountedNotInBox;
  } else if (t == "dropped" || g == "grasped" || !lost.empty()) {
    a.cause = ActionCause::kDroppedInCarry;
    if (!lost.empty()) a.detail += "; lost off the bed: stone " + TargetsText(lost);
  } else if (target >= 0 && rise(target) >= p.lifted_m) {
    // Fingers still blocked at the verdict after a stone rode the whole lift: the sensors missed
    // a stone in the hand (old logs hold no finger angles: slipped).
    const bool blocked = outcome.contains("finger_sum_rad") &&
                         outcome.contains("empty_closed_sum_rad") &&
                         l.Number(outcome, "finger_sum_rad") <
                             l.Number(outcome, "empty_closed_sum_rad") - p.finger_margin_rad;
    a.cause = rise(target) >= p.top_of_lift_m && blocked ? ActionCause::kJudgedEmpty
                                                         : ActionCause::kSlippedInLift;
    a.detail += "; load " + Fixed2(l.Number(outcome, "load_N")) + " N" +
                (blocked ? ", fingers blocked" : "");
  } else if (neighbour >= 0 && rise(neighbour) >= p.lifted_m) {
    a.cause = ActionCause::kClosedOnNeighbour;
  } else if (a.targets.empty()) {
    a.cause = ActionCause::kMissedSegment;
  } else if (a.targets.size() >= 2) {
    a.cause = ActionCause::kMergedSegment;
    a.detail = "stones " + TargetsText(a.targets) + " in the box; " + detail;
  } else if (neighbour >= 0 && moved(neighbour) >= p.moved_m && moved(neighbour) > moved(target)) {
    a.cause = ActionCause::kClosedOnNeighbour;
  } else if (d.stones[static_cast<std::size_t>(target)].top_m < p.low_top_m) {
    a.cause = ActionCause::kStoneTooLow;
  } else if (moved_xy(target) >= p.shoved_m) {
    a.cause = ActionCause::kPushedAside;
  } else {
    a.cause = ActionCause::kNotLifted;
  }
  return a;
}

ActionAnalysis ClassifyPush(const Line& l, const json& outcome, const Decision& d,
                            const std::vector<StoneAfter>& after, const std::vector<int>& lost,
                            const TrialLog& trial, const FailureParams& p) {
  ActionAnalysis a;
  a.skill = "push";
  a.outcome = l.String(outcome, "push");
  const Line dl(d.body, d.where);
  const json& push = dl.Get("push");
  const V3 start = dl.Vector<3>(push, "start"), end = dl.Vector<3>(push, "end");
  const double pushed = l.Number(outcome, "pushed_m");
  std::vector<int> moved;
  for (std::size_t i = 0; i < d.stones.size() && i < after.size(); ++i) {
    if (!d.stones[i].on_bed) continue;
    if (DistanceToSegmentXy(d.stones[i].centre, start, end) <= p.stroke_reach_m) {
      a.targets.push_back(static_cast<int>(i));
    }
    if (Norm(Sub(after[i].origin, d.stones[i].origin)) >= p.moved_m) {
      moved.push_back(static_cast<int>(i));
    }
  }
  a.detail = "stroke " + Cm(NormXy(Sub(end, start))) + ", pushed " + Cm(pushed) +
             (moved.empty() ? ", nothing moved" : ", moved stone " + TargetsText(moved));
  if (a.outcome == "unreachable" || a.outcome == "timeout") {
    a.cause = ActionCause::kUnreachable;
  } else if (!lost.empty()) {
    a.cause = ActionCause::kPushedOffBed;
    a.detail += "; lost off the bed: stone " + TargetsText(lost);
  } else if (a.outcome == "too_heavy") {
    const V3 dir = Sub(end, start);
    const double len = NormXy(dir);
    const V3 tip =
        len > 0 ? V3{start[0] + dir[0] / len * pushed, start[1] + dir[1] / len * pushed, start[2]}
                : start;
    double boulder = INFINITY;
    for (const auto& [lo, hi] : trial.boulders) {
      const double dx = std::max({lo[0] - tip[0], 0.0, tip[0] - hi[0]});
      const double dy = std::max({lo[1] - tip[1], 0.0, tip[1] - hi[1]});
      boulder = std::min(boulder, std::hypot(dx, dy));
    }
    const double wall = std::min(trial.bed_half_x - std::abs(tip[0] - trial.bed_centre[0]),
                                 trial.bed_half_y - std::abs(tip[1] - trial.bed_centre[1]));
    double stone = INFINITY;
    for (std::size_t i = 0; i < after.size(); ++i) {
      if (after[i].on_bed) stone = std::min(stone, NormXy(Sub(after[i].origin, tip)));
    }
    a.detail += "; at the stop: boulder " + (std::isfinite(boulder) ? Cm(boulder) : "none") +
                ", wall " + Cm(wall) + ", nearest stone " +
                (std::isfinite(stone) ? Cm(stone) : "none");
    if (boulder <= p.obstacle_m) {
      a.cause = ActionCause::kStoppedOnBoulder;
    } else if (wall <= p.obstacle_m) {
      a.cause = ActionCause::kStoppedAtWall;
    } else if (stone <= p.obstacle_m) {
      a.cause = ActionCause::kStoppedOnStones;
    } else {
      a.cause = ActionCause::kStoppedOther;
    }
  } else if (moved.empty()) {
    a.cause = ActionCause::kMovedNothing;
  } else {
    a.cause = ActionCause::kMoved;
  }
  return a;
}

}  // namespace

std::string_view ToString(ActionCause c) {
  switch (c) {
    case ActionCause::kCollected:
      return "collected";
    case ActionCause::kUnreachable:
      return "unreachable";
    case ActionCause::kNoContact:
      return "no_contact";
    case ActionCause::kMissedSegment:
      return "missed_segment";
    case ActionCause::kMergedSegment:
      return "merged_segment";
    case ActionCause::kStoneTooLow:
      return "stone_too_low";
    case ActionCause::kClosedOnNeighbour:
      return "closed_on_neighbour";
    case ActionCause::kPushedAside:
      return "pushed_aside";
    case ActionCause::kSlippedInLift:
      return "slipped_in_lift";
    case ActionCause::kJudgedEmpty:
      return "judged_empty_while_held";
    case ActionCause::kDroppedInCarry:
      return "dropped_in_carry";
    case ActionCause::kCountedNotInBox:
      return "counted_not_in_container";
    case ActionCause::kNotLifted:
      return "not_lifted";
    case ActionCause::kMoved:
      return "moved";
    case ActionCause::kStoppedOnBoulder:
      return "stopped_on_boulder";
    case ActionCause::kStoppedAtWall:
      return "stopped_at_wall";
    case ActionCause::kStoppedOnStones:
      return "stopped_on_stones";
    case ActionCause::kStoppedOther:
      return "stopped_other";
    case ActionCause::kMovedNothing:
      return "moved_nothing";
    case ActionCause::kPushedOffBed:
      return "pushed_off_bed";
  }
  return "?";
}

std::string_view Describe(ActionCause c) {
  switch (c) {
    case ActionCause::kCollected:
      return "a stone or more went into the container";
    case ActionCause::kUnreachable:
      return "the arm could not get there (IK or a timeout)";
    case ActionCause::kNoContact:
      return "the descent touched nothing";
    case ActionCause::kMissedSegment:
      return "missed segment: no stone in the grasped box (gravel, or a box off its stone)";
    case ActionCause::kMergedSegment:
      return "merged segment: the box covered two or more stones";
    case ActionCause::kStoneTooLow:
      return "the stone stands less than 2.2 cm out of the gravel";
    case ActionCause::kClosedOnNeighbour:
      return "the fingers moved or lifted a stone beside the box, not the one in it";
    case ActionCause::kPushedAside:
      return "the fingers shoved the stone away (3 cm or more)";
    case ActionCause::kSlippedInLift:
      return "the stone rose with the hand, then slipped out";
    case ActionCause::kJudgedEmpty:
      return "held to the top of the lift, fingers on it: the sensors judged it not lifted";
    case ActionCause::kDroppedInCarry:
      return "lifted, then lost on the way to the container";
    case ActionCause::kCountedNotInBox:
      return "the sensors said delivered, the container holds nothing new";
    case ActionCause::kNotLifted:
      return "one graspable stone in the box, not lifted, no cause seen";
    case ActionCause::kMoved:
      return "a stone moved";
    case ActionCause::kStoppedOnBoulder:
      return "stopped on force at the boulder";
    case ActionCause::kStoppedAtWall:
      return "stopped on force at a wall of the bed";
    case ActionCause::kStoppedOnStones:
      return "stopped on force with stones at the rod";
    case ActionCause::kStoppedOther:
      return "stopped on force, nothing near the rod";
    case ActionCause::kMovedNothing:
      return "ran its stroke, no stone moved";
    case ActionCause::kPushedOffBed:
      return "a stone left the bed";
  }
  return "?";
}

bool IsFailure(ActionCause c) { return c != ActionCause::kCollected && c != ActionCause::kMoved; }

void FailureParams::Validate() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(name) + " must be > 0, got " + std::to_string(v));
    }
  };
  if (!(box_margin_m >= 0) || !std::isfinite(box_margin_m)) {
    throw std::invalid_argument("box_margin_m must be >= 0, got " + std::to_string(box_margin_m));
  }
  positive(lifted_m, "lifted_m");
  positive(moved_m, "moved_m");
  positive(low_top_m, "low_top_m");
  positive(finger_margin_rad, "finger_margin_rad");
  if (!(top_of_lift_m > lifted_m) || !std::isfinite(top_of_lift_m)) {
    throw std::invalid_argument("top_of_lift_m must be > lifted_m, got " +
                                std::to_string(top_of_lift_m));
  }
  positive(neighbour_m, "neighbour_m");
  positive(stroke_reach_m, "stroke_reach_m");
  positive(obstacle_m, "obstacle_m");
  if (!(shoved_m > moved_m) || !std::isfinite(shoved_m)) {
    throw std::invalid_argument("shoved_m must be > moved_m, got " + std::to_string(shoved_m));
  }
}

TrialAnalysis AnalyseLog(const std::string& log_jsonl, const std::string& source,
                         const FailureParams& params) {
  params.Validate();
  TrialAnalysis out;
  std::optional<TrialLog> trial;
  std::optional<Decision> decision;
  std::map<int, std::vector<int>> lost;  // action -> stones lost off the bed or out of the hand
  int in_container = 0;
  std::istringstream in(log_jsonl);
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = source + ":" + std::to_string(number);
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      throw std::invalid_argument(where + ": not valid JSON (" + e.what() + ")");
    }
    const Line l(j, where);
    const std::string type = l.String(j, "type");
    if (type == "trial") {
      TrialLog t;
      for (const json& s : l.Array(j, "stones")) {
        const std::array<double, 3> lo = l.Vector<3>(s, "min_S"), hi = l.Vector<3>(s, "max_S");
        t.centre_S.push_back({0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])});
      }
      const json& bed = l.Get(j, "bed");
      t.bed_centre = l.Vector<3>(bed, "centre_W");
      t.bed_half_x = 0.5 * l.Number(bed, "length_m");
      t.bed_half_y = 0.5 * l.Number(bed, "width_m");
      // "boulders" (a list of boxes) since the field scenario; "boulder" (one box or null) before.
      if (j.contains("boulders")) {
        for (const json& b : l.Array(j, "boulders")) {
          t.boulders.emplace_back(l.Vector<3>(b, "min_W"), l.Vector<3>(b, "max_W"));
        }
      } else if (j.contains("boulder")) {
        if (!j["boulder"].is_null()) {
          t.boulders.emplace_back(l.Vector<3>(j["boulder"], "min_W"),
                                  l.Vector<3>(j["boulder"], "max_W"));
        }
      } else {
        throw std::invalid_argument(where +
                                    ": missing field 'boulders' (a log from before the failure "
                                    "analysis: run the trial again)");
      }
      trial = std::move(t);
    } else if (type == "decision") {
      if (!trial) throw std::invalid_argument(where + ": a decision before the trial line");
      Decision d;
      d.where = where;
      d.action = l.Int(j, "action");
      d.type = l.String(j, "decision");
      d.stones = ReadBefore(l, l.Array(j, "truth_stones"), *trial);
      d.body = std::move(j);
      decision = std::move(d);
    } else if (type == "stone_lost") {
      if (l.String(j, "from") != "container") {
        lost[l.Int(j, "action")].push_back(l.Int(j, "stone"));
      }
    } else if (type == "outcome") {
      const int action = l.Int(j, "action");
      if (!decision || decision->action != action) {
        throw std::invalid_argument(where + ": an outcome of action " + std::to_string(action) +
                                    " without its decision line");
      }
      const json& truth = l.Get(j, "truth");
      const std::vector<StoneAfter> after = ReadAfter(l, truth);
      const int now = l.Int(truth, "stones_in_container");
      const std::string skill = l.String(j, "skill");
      const std::vector<int>& lost_here = lost[action];
      ActionAnalysis a;
      if (skill == "grasp") {
        a = ClassifyGrasp(l, j, *decision, after, lost_here, now - in_container, params);
      } else if (skill == "push") {
        a = ClassifyPush(l, j, *decision, after, lost_here, *trial, params);
      } else {
        throw l.Bad("skill", "is '" + skill + "', not grasp or push");
      }
      a.action = action;
      in_container = now;
      out.actions.push_back(std::move(a));
    }
  }
  if (!trial) throw std::invalid_argument(source + ": no trial line");
  return out;
}

std::string WriteFailuresCsv(const std::vector<AnalysedTrial>& trials) {
  std::string out =
      "id,experiment,variant,seed,seed_set,action,skill,outcome,cause,stones_into_container,"
      "targets,detail\n";
  for (const AnalysedTrial& t : trials) {
    for (const ActionAnalysis& a : t.analysis.actions) {
      if (!IsFailure(a.cause)) continue;
      out += CsvField(t.id) + "," + CsvField(t.experiment) + "," + CsvField(t.variant) + "," +
             std::to_string(t.seed) + "," + SeedSetOf(t.seed) + "," + std::to_string(a.action) +
             "," + a.skill + "," + CsvField(a.outcome) + "," + std::string(ToString(a.cause)) +
             "," + std::to_string(a.stones_into_container) + "," + TargetsText(a.targets) + "," +
             CsvField(a.detail) + "\n";
    }
  }
  return out;
}

std::string RenderFailureTables(const std::vector<AnalysedTrial>& trials) {
  if (trials.empty()) return "";
  std::vector<std::string> experiments;
  for (const AnalysedTrial& t : trials) {
    if (std::find(experiments.begin(), experiments.end(), t.experiment) == experiments.end()) {
      experiments.push_back(t.experiment);
    }
  }
  std::ostringstream out;
  out << "## Failure analysis\n\n"
      << "Every grasp and push of the analysed trials classified by its cause, from the trial's "
         "log.jsonl and the simulator's truth (scoring only): the stones' poses at the decision, "
         "where each stone went and how high it rose during the action. One row per cause of a "
         "failed action, most frequent first; counts per variant (also in failures.csv, one "
         "row per failed action with its evidence).\n\n";
  for (const std::string& e : experiments) {
    std::vector<std::string> variants;
    std::map<std::string, int> analysed;
    std::map<std::pair<std::string, std::string>, int> attempts;  // (variant, skill)
    std::map<ActionCause, std::map<std::string, int>> counts;
    std::map<ActionCause, int> totals;
    std::map<ActionCause, std::string> skill_of;
    for (const AnalysedTrial& t : trials) {
      if (t.experiment != e) continue;
      if (std::find(variants.begin(), variants.end(), t.variant) == variants.end()) {
        variants.push_back(t.variant);
      }
      ++analysed[t.variant];
      for (const ActionAnalysis& a : t.analysis.actions) {
        ++attempts[{t.variant, a.skill}];
        if (!IsFailure(a.cause)) continue;
        ++counts[a.cause][t.variant];
        ++totals[a.cause];
        skill_of[a.cause] = a.skill;
      }
    }
    std::vector<ActionCause> order;
    for (const ActionCause c : kAllCauses) {
      if (totals.count(c)) order.push_back(c);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](ActionCause a, ActionCause b) { return totals[a] > totals[b]; });
    out << "### " << e << "\n\n| cause | what it means |";
    for (const std::string& v : variants) out << " " << v << " |";
    out << "\n|---|---|";
    for (std::size_t i = 0; i < variants.size(); ++i) out << "---:|";
    out << "\n| trials analysed | |";
    for (const std::string& v : variants) out << " " << analysed[v] << " |";
    for (const char* skill : {"grasp", "push"}) {
      out << "\n| " << skill << (skill[0] == 'p' ? "es" : "s") << " (failed) | |";
      for (const std::string& v : variants) {
        int failed = 0;
        for (const auto& [c, by] : counts) {
          if (skill_of[c] == skill && by.count(v)) failed += by.at(v);
        }
        out << " " << attempts[{v, skill}] << " (" << failed << ") |";
      }
    }
    for (const ActionCause c : order) {
      out << "\n| " << skill_of[c] << ": " << ToString(c) << " | " << Describe(c) << " |";
      for (const std::string& v : variants) {
        const auto it = counts[c].find(v);
        out << " " << (it == counts[c].end() ? 0 : it->second) << " |";
      }
    }
    out << "\n\n";
  }
  return out.str();
}

}  // namespace pushgrasp::eval
