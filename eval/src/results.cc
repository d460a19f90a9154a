#include "pushgrasp/eval/results.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "pushgrasp/eval/plan.h"

namespace pushgrasp::eval {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

namespace {

using nlohmann::json;

std::string FormatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// A column: its name, how to print it, how to parse it (false when the text is malformed), and
// whether a results.csv of an older version may lack it (it then reads as 0).
struct Column {
  const char* name;
  std::function<std::string(const TrialResult&)> get;
  std::function<bool(const std::string&, TrialResult*)> set;
  bool optional = false;
};

template <typename T>
bool ParseNumber(const std::string& s, T* out) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && end == s.data() + s.size();
}

#define PUSHGRASP_STRING(member)                                      \
  Column {                                                            \
#member, [](const TrialResult& r) { return r.member; },             \
        [](const std::string& s, TrialResult* r) {                      \
          r->member = s;                                                \
          return true;                                                  \
        } \
  }
#define PUSHGRASP_INT(member)                                                                         \
  Column {                                                                                            \
#member,                                                                                          \
        [](const TrialResult&                                                                         \
               r) { return std::to_string(r.member); },                                               \
                                                     [](const std::string& s,                         \
                                                        TrialResult*                                  \
                                                            r) { return ParseNumber(s,                \
                                                                                    &r->member); } \
  }
#define PUSHGRASP_DOUBLE(member)                                                                    \
  Column {                                                                                          \
#member,                                                                                        \
        [](const TrialResult&                                                                       \
               r) { return FormatDouble(r.member); },                                               \
                                                   [](const std::string& s,                         \
                                                      TrialResult*                                  \
                                                          r) { return ParseNumber(s, &r->member); } \
  }

const std::vector<Column>& Columns() {
  static const std::vector<Column> kColumns = {
      PUSHGRASP_STRING(id),
      PUSHGRASP_STRING(experiment),
      PUSHGRASP_STRING(variant),
      PUSHGRASP_STRING(scenario),
      PUSHGRASP_INT(seed),
      PUSHGRASP_STRING(camera),
      Column{"status", [](const TrialResult& r) { return std::string(r.ok ? "ok" : "failed"); },
             [](const std::string& s, TrialResult* r) {
               r->ok = s == "ok";
               return s == "ok" || s == "failed";
             }},
      PUSHGRASP_STRING(reason),
      PUSHGRASP_INT(stones_total),
      PUSHGRASP_INT(stones_collected),
      PUSHGRASP_INT(stones_sensed),
      PUSHGRASP_INT(stones_lost),
      PUSHGRASP_INT(grasps),
      PUSHGRASP_INT(grasp_failures),
      PUSHGRASP_INT(pushes),
      PUSHGRASP_INT(push_failures),
      PUSHGRASP_INT(border_pushes),
      PUSHGRASP_INT(too_heavy),
      PUSHGRASP_INT(actions),
      PUSHGRASP_INT(frames),
      PUSHGRASP_STRING(stop_reason),
      PUSHGRASP_DOUBLE(sim_time_s),
      PUSHGRASP_DOUBLE(wall_time_s),
      PUSHGRASP_DOUBLE(planning_ms_per_action),
      PUSHGRASP_DOUBLE(action_selection_ms),
      PUSHGRASP_DOUBLE(grasp_selection_ms),
      PUSHGRASP_DOUBLE(push_generation_ms),
  };
  static const std::vector<Column> kAll = [] {
    std::vector<Column> all = kColumns;
    for (Column c :
         {PUSHGRASP_INT(stones_lost_container), PUSHGRASP_INT(faults_injected),
          PUSHGRASP_INT(views), PUSHGRASP_INT(scans), PUSHGRASP_INT(looks),
          PUSHGRASP_INT(relocations), PUSHGRASP_DOUBLE(metres_driven), PUSHGRASP_DOUBLE(driving_s),
          PUSHGRASP_INT(stones_beside_boulder), PUSHGRASP_INT(beside_boulder_collected)}) {
      c.optional = true;
      all.push_back(std::move(c));
    }
    // The named seed set of the seed (plan.h): a function of the seed, so it is not read back.
    all.push_back(Column{"seed_set", [](const TrialResult& r) { return SeedSetOf(r.seed); },
                         [](const std::string& s, TrialResult*) {
                           return s == "tuning" || s == "validation" || s == "other";
                         },
                         true});
    return all;
  }();
  return kAll;
}

#undef PUSHGRASP_STRING
#undef PUSHGRASP_INT
#undef PUSHGRASP_DOUBLE

// RFC 4180 records; `line` of each record (1-based) for messages.
struct Record {
  int line = 0;
  std::vector<std::string> fields;
};

std::vector<Record> SplitCsv(const std::string& text, const std::string& source) {
  std::vector<Record> records;
  Record rec;
  std::string field;
  bool quoted = false, in_record = false;
  int line = 1;
  rec.line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && field.empty()) {
      quoted = in_record = true;
    } else if (c == ',') {
      rec.fields.push_back(std::move(field));
      field.clear();
      in_record = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (in_record || !field.empty()) {
        rec.fields.push_back(std::move(field));
        records.push_back(std::move(rec));
      }
      field.clear();
      rec = Record{};
      in_record = false;
      rec.line = ++line;
    } else {
      field += c;
      in_record = true;
    }
  }
  if (quoted) {
    throw std::invalid_argument(source + ":" + std::to_string(rec.line) +
                                ": unterminated quoted field");
  }
  if (in_record || !field.empty()) {
    rec.fields.push_back(std::move(field));
    records.push_back(std::move(rec));
  }
  return records;
}

template <typename T>
T Get(const json& j, const char* key, const std::string& source) {
  if (!j.contains(key)) throw std::invalid_argument(source + ": missing field '" + key + "'");
  const json& v = j[key];
  bool ok = false;
  if constexpr (std::is_same_v<T, std::string>) {
    ok = v.is_string();
  } else if constexpr (std::is_same_v<T, bool>) {
    ok = v.is_boolean();
  } else if constexpr (std::is_same_v<T, json::array_t>) {
    ok = v.is_array();
  } else if constexpr (std::is_integral_v<T>) {
    ok = v.is_number_integer() &&
         (std::is_signed_v<T> || v.is_number_unsigned() || v.get<std::int64_t>() >= 0);
  } else {
    ok = v.is_number();
  }
  if (!ok) {
    throw std::invalid_argument(source + ": field '" + key + "' has the wrong type (" + v.dump() +
                                ")");
  }
  return v.get<T>();
}

}  // namespace

TrialResult ResultFromSummary(const std::string& id, const std::string& summary_json,
                              const std::string& source) {
  json j;
  try {
    j = json::parse(summary_json);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(source + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::invalid_argument(source + ": not a JSON object");
  const ParsedTrialId parsed = ParseTrialId(id);
  TrialResult r;
  r.id = id;
  r.experiment = parsed.experiment;
  r.variant = parsed.variant;
  r.scenario = Get<std::string>(j, "scenario", source);
  r.seed = Get<std::uint64_t>(j, "seed", source);
  if (r.seed != parsed.seed) {
    throw std::invalid_argument(source + ": field 'seed' is " + std::to_string(r.seed) +
                                " but the trial id '" + id + "' says " +
                                std::to_string(parsed.seed));
  }
  r.camera = Get<std::string>(j, "camera", source);
  r.ok = true;
  r.stones_total = Get<int>(j, "stones_total", source);
  r.stones_collected = Get<int>(j, "stones_collected", source);
  r.stones_sensed = Get<int>(j, "stones_collected_sensed", source);
  const json::array_t lost = Get<json::array_t>(j, "stones_lost", source);
  r.stones_lost = static_cast<int>(lost.size());
  for (const json& l : lost) {
    r.stones_lost_container += l.is_object() && l.value("from", "") == "container";
  }
  if (j.contains("faults_injected")) {  // since the faults experiment
    const json& f = j["faults_injected"];
    if (!f.is_object()) {
      throw std::invalid_argument(source + ": field 'faults_injected' has the wrong type");
    }
    for (const auto& [name, n] : f.items()) r.faults_injected += Get<int>(f, name.c_str(), source);
  }
  r.grasps = Get<int>(j, "grasps", source);
  r.grasp_failures = Get<int>(j, "grasp_failures", source);
  r.pushes = Get<int>(j, "pushes", source);
  r.push_failures = Get<int>(j, "push_failures", source);
  r.border_pushes = Get<int>(j, "border_pushes", source);
  r.too_heavy = Get<int>(j, "too_heavy", source);
  r.actions = Get<int>(j, "actions", source);
  r.frames = Get<int>(j, "frames", source);
  r.stop_reason = Get<std::string>(j, "stop_reason", source);
  r.sim_time_s = Get<double>(j, "sim_time_s", source);
  r.wall_time_s = Get<double>(j, "wall_time_s", source);
  r.planning_ms_per_action = Get<double>(j, "planning_ms_per_action", source);
  if (!j.contains("decision_ms")) {
    throw std::invalid_argument(source + ": missing field 'decision_ms'");
  }
  const json& split = j["decision_ms"];
  r.action_selection_ms = Get<double>(split, "action_selection", source + ": decision_ms");
  r.grasp_selection_ms = Get<double>(split, "grasp_selection", source + ": decision_ms");
  r.push_generation_ms = Get<double>(split, "push_generation", source + ": decision_ms");
  if (j.contains("relocations")) {  // since the field scenario: all of these
    r.views = Get<int>(j, "views", source);
    r.scans = Get<int>(j, "scans", source);
    r.looks = Get<int>(j, "looks", source);
    r.relocations = Get<int>(j, "relocations", source);
    r.metres_driven = Get<double>(j, "metres_driven", source);
    r.driving_s = Get<double>(j, "driving_s", source);
    r.stones_beside_boulder = Get<int>(j, "stones_beside_boulder", source);
    r.beside_boulder_collected = Get<int>(j, "beside_boulder_collected", source);
  }
  return r;
}

TrialResult FailedResult(const std::string& id, const std::string& reason) {
  const ParsedTrialId parsed = ParseTrialId(id);
  TrialResult r;
  r.id = id;
  r.experiment = parsed.experiment;
  r.variant = parsed.variant;
  r.seed = parsed.seed;
  r.ok = false;
  r.reason = reason;
  return r;
}

std::string WriteResultsCsv(const std::vector<TrialResult>& results) {
  std::string out;
  for (const Column& c : Columns()) out += std::string(out.empty() ? "" : ",") + c.name;
  out += "\n";
  for (const TrialResult& r : results) {
    bool first = true;
    for (const Column& c : Columns()) {
      if (!first) out += ",";
      out += CsvField(c.get(r));
      first = false;
    }
    out += "\n";
  }
  return out;
}

std::vector<TrialResult> ReadResultsCsv(const std::string& text, const std::string& source) {
  const std::vector<Record> records = SplitCsv(text, source);
  if (records.empty()) throw std::invalid_argument(source + ": empty, no header line");
  const std::vector<std::string>& header = records[0].fields;
  std::vector<const Column*> order;  // the column of every header field
  for (const std::string& name : header) {
    const auto it = std::find_if(Columns().begin(), Columns().end(),
                                 [&](const Column& c) { return name == c.name; });
    if (it == Columns().end()) {
      throw std::invalid_argument(source + ":1: unknown column '" + name + "'");
    }
    order.push_back(&*it);
  }
  for (const Column& c : Columns()) {
    if (!c.optional && std::find(header.begin(), header.end(), c.name) == header.end()) {
      throw std::invalid_argument(source + ":1: missing column '" + std::string(c.name) + "'");
    }
  }
  std::vector<TrialResult> results;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const Record& rec = records[i];
    const std::string where = source + ":" + std::to_string(rec.line);
    if (rec.fields.size() != order.size()) {
      throw std::invalid_argument(where + ": " + std::to_string(rec.fields.size()) +
                                  " fields, the header has " + std::to_string(order.size()));
    }
    TrialResult r;
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (!order[k]->set(rec.fields[k], &r)) {
        throw std::invalid_argument(where + ": column '" + std::string(order[k]->name) +
                                    "': malformed value '" + rec.fields[k] + "'");
      }
    }
    results.push_back(std::move(r));
  }
  return results;
}

TrialResult WithoutMeasuredTimes(TrialResult r) {
  r.wall_time_s = r.planning_ms_per_action = 0.0;
  r.action_selection_ms = r.grasp_selection_ms = r.push_generation_ms = 0.0;
  return r;
}

void SortResults(std::vector<TrialResult>* results) {
  std::stable_sort(
      results->begin(), results->end(), [](const TrialResult& a, const TrialResult& b) {
        return std::make_tuple(VariantRank(a.experiment, a.variant), a.experiment, a.variant,
                               a.seed, a.id) < std::make_tuple(VariantRank(b.experiment, b.variant),
                                                               b.experiment, b.variant, b.seed,
                                                               b.id);
      });
}

}  // namespace pushgrasp::eval
