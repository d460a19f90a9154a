#include "pushgrasp/io/config.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"
#include "yaml_util.h"

namespace pushgrasp {
namespace {

using FieldRef = std::variant<bool*, int*, double*, std::uint64_t*>;  // order as in TypeName

struct Field {
  std::string_view key;  // the member path inside Config, which is also the YAML key path
  FieldRef (*get)(Config&);
};

#define PUSHGRASP_FIELD(member)                               \
  Field {                                                     \
#member, [](Config & c) -> FieldRef { return &c.member; } \
  }

// The one list of configurable fields, grouped by section (ConfigToYaml relies on the grouping).
constexpr Field kFields[] = {
    PUSHGRASP_FIELD(segmentation.outlier.enabled),
    PUSHGRASP_FIELD(segmentation.outlier.mean_k),
    PUSHGRASP_FIELD(segmentation.outlier.stddev_mul),
    PUSHGRASP_FIELD(segmentation.outlier.pixel_neighbours_k),
    PUSHGRASP_FIELD(segmentation.outlier.depth_normalized),
    PUSHGRASP_FIELD(segmentation.outlier.wide_window_below_pixels),
    PUSHGRASP_FIELD(segmentation.outlier.wide_window_k),
    PUSHGRASP_FIELD(segmentation.plane.distance_threshold_m),
    PUSHGRASP_FIELD(segmentation.plane.max_iterations),
    PUSHGRASP_FIELD(segmentation.plane.subsample_stride),
    PUSHGRASP_FIELD(segmentation.plane.ground_margin_m),
    PUSHGRASP_FIELD(segmentation.plane.seed),
    PUSHGRASP_FIELD(segmentation.cluster.tolerance_m),
    PUSHGRASP_FIELD(segmentation.cluster.min_points),
    PUSHGRASP_FIELD(segmentation.cluster.max_points),
    PUSHGRASP_FIELD(segmentation.cluster.min_area_m2),
    PUSHGRASP_FIELD(segmentation.cluster.min_core_share),
    PUSHGRASP_FIELD(segmentation.cluster.core_radius_m),
    PUSHGRASP_FIELD(segmentation.cluster.neighbour_radius_px),
    PUSHGRASP_FIELD(segmentation.convexity.enabled),
    PUSHGRASP_FIELD(segmentation.convexity.normal_radius_px),
    PUSHGRASP_FIELD(segmentation.convexity.pair_offset_px),
    PUSHGRASP_FIELD(segmentation.convexity.concavity_tolerance_deg),
    PUSHGRASP_FIELD(segmentation.convexity.sanity_check),
    PUSHGRASP_FIELD(segmentation.convexity.min_piece_area_m2),
    PUSHGRASP_FIELD(segmentation.convexity.merge_convex_boundaries),
    PUSHGRASP_FIELD(segmentation.convexity.min_boundary_samples),
    PUSHGRASP_FIELD(segmentation.convexity.merge_min_convex_share),
    PUSHGRASP_FIELD(grasp.trim_fraction),
    PUSHGRASP_FIELD(grasp.min_points),
    PUSHGRASP_FIELD(grasp.both_orientations),
    PUSHGRASP_FIELD(grasp.canonical_yaw_when_free),
    PUSHGRASP_FIELD(grasp.hand.max_opening_m),
    PUSHGRASP_FIELD(grasp.hand.min_width_m),
    PUSHGRASP_FIELD(grasp.hand.min_height_m),
    PUSHGRASP_FIELD(grasp.hand.max_height_m),
    PUSHGRASP_FIELD(grasp.hand.max_length_m),
    PUSHGRASP_FIELD(filter.kappa),
    PUSHGRASP_FIELD(filter.eps_T_m),
    PUSHGRASP_FIELD(filter.eps_A_rad),
    PUSHGRASP_FIELD(filter.l_min),
    PUSHGRASP_FIELD(filter.half_turn_symmetric),
    PUSHGRASP_FIELD(pipeline.fresh_frames),
    PUSHGRASP_FIELD(pipeline.max_actions),
    PUSHGRASP_FIELD(pipeline.target_samples),
    PUSHGRASP_FIELD(pipeline.allow_push),
    PUSHGRASP_FIELD(pipeline.border_push),
    PUSHGRASP_FIELD(pipeline.failure_memory),
    PUSHGRASP_FIELD(pipeline.avoid_large_segments),
    PUSHGRASP_FIELD(pipeline.heavy_match_m),
    PUSHGRASP_FIELD(pipeline.min_segment_frames),
    PUSHGRASP_FIELD(pipeline.selection.eps_discard_m),
    PUSHGRASP_FIELD(pipeline.selection.prefer_short_side),
    PUSHGRASP_FIELD(pipeline.selection.short_side_max_angle_rad),
    PUSHGRASP_FIELD(pipeline.selection.short_side_min_aspect),
    PUSHGRASP_FIELD(pipeline.selection.short_side_max_height_m),
    PUSHGRASP_FIELD(pipeline.selection.close_toward_centre),
    PUSHGRASP_FIELD(pipeline.selection.close_toward_centre_min_m),
    PUSHGRASP_FIELD(pipeline.selection.shove_obstacle_m),
    PUSHGRASP_FIELD(pipeline.push.push_length_m),
    PUSHGRASP_FIELD(pipeline.push.approach_m),
    PUSHGRASP_FIELD(pipeline.push.tip_height_m),
    PUSHGRASP_FIELD(pipeline.push.border_depth_m),
    PUSHGRASP_FIELD(pipeline.push.centre_tolerance_m),
    PUSHGRASP_FIELD(pipeline.push.max_turn_rad),
    PUSHGRASP_FIELD(pipeline.push.turn_steps),
    PUSHGRASP_FIELD(pipeline.push.obstacle_clearance_m),
    PUSHGRASP_FIELD(pipeline.action_reach_m),
    PUSHGRASP_FIELD(pipeline.site.match_m),
    PUSHGRASP_FIELD(pipeline.site.drift_per_m),
    PUSHGRASP_FIELD(pipeline.site.max_match_m),
    PUSHGRASP_FIELD(pipeline.look.enabled),
    PUSHGRASP_FIELD(pipeline.look.max_per_view),
    PUSHGRASP_FIELD(pipeline.look.min_frames),
    PUSHGRASP_FIELD(pipeline.look.min_width_m),
};

#undef PUSHGRASP_FIELD

struct Section {
  std::string_view name;
  void (*validate)(const Config&);
};

constexpr Section kSections[] = {
    {"segmentation", [](const Config& c) { c.segmentation.Validate(); }},
    {"grasp", [](const Config& c) { c.grasp.Validate(); }},
    {"filter", [](const Config& c) { c.filter.Validate(); }},
    {"pipeline", [](const Config& c) { c.pipeline.Validate(); }},
};

const Field* FindField(std::string_view key) {
  for (const Field& f : kFields) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

bool IsSection(std::string_view path) {
  return std::any_of(std::begin(kFields), std::end(kFields), [&](const Field& f) {
    return f.key.size() > path.size() && f.key.starts_with(path) && f.key[path.size()] == '.';
  });
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// The known names one level below `prefix` ("" or "segmentation.cluster.").
std::set<std::string_view> NamesBelow(std::string_view prefix) {
  std::set<std::string_view> names;
  for (const Field& f : kFields) {
    if (!f.key.starts_with(prefix)) continue;
    const std::string_view rest = f.key.substr(prefix.size());
    names.insert(rest.substr(0, rest.find('.')));
  }
  return names;
}

std::string UnknownKey(const std::string& source, const std::string& prefix,
                       const std::string& key) {
  std::string message = source + ": unknown key " + QuoteForMessage(prefix + key);
  if (key.size() > 64) return message;  // no name is that long
  std::string_view best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (std::string_view name : NamesBelow(prefix)) {
    const std::size_t d = EditDistance(key, name);
    if (d < best_distance) best = name, best_distance = d;
  }
  if (!best.empty()) return message + " (did you mean '" + prefix + std::string(best) + "'?)";
  for (const Field& f : kFields) {  // the right name at the wrong level
    if (f.key.starts_with(prefix) && f.key.ends_with("." + key)) {
      return message + " (did you mean '" + std::string(f.key) + "'?)";
    }
  }
  return message;
}

const char* TypeName(const FieldRef& ref) {
  constexpr const char* kNames[] = {"true or false", "an integer", "a number",
                                    "a non-negative integer"};
  return kNames[ref.index()];
}

void Apply(const YAML::Node& map, const std::string& prefix, const std::string& source,
           Config* config) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) {
      throw ConfigError(source + ": keys under '" + prefix + "' must be names");
    }
    const std::string& key = kv.first.Scalar();
    const std::string path = prefix + key;
    if (!seen.insert(key).second) throw ConfigError(source + ": duplicate key '" + path + "'");
    const YAML::Node& value = kv.second;
    if (const Field* field = FindField(path)) {
      const FieldRef ref = field->get(*config);
      const bool ok = std::visit([&](auto* p) { return io_detail::ScalarAs(value, p); }, ref);
      if (!ok) {
        throw ConfigError(
            source + ": '" + path + "' must be " + TypeName(ref) + ", got " +
            (value.IsScalar() ? QuoteForMessage(value.Scalar()) : io_detail::KindName(value)));
      }
    } else if (IsSection(path)) {
      if (value.IsNull()) continue;
      if (!value.IsMap()) {
        throw ConfigError(source + ": '" + path + "' must be a map, got " +
                          io_detail::KindName(value));
      }
      Apply(value, path + ".", source, config);
    } else {
      throw ConfigError(UnknownKey(source, prefix, key));
    }
  }
}

bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

struct NamedKey {
  std::string_view key;  // "" if none found
  std::size_t at = 0;    // where its tail occurs in the message
  std::size_t length = 0;
};

// The field a Validate() message names: of the dotted tails of the section's field paths that
// occur in the message as whole words, the longest, then the first.
NamedKey KeyNamedIn(std::string_view section, std::string_view message) {
  NamedKey best;
  for (const Field& f : kFields) {
    if (!f.key.starts_with(section) || f.key[section.size()] != '.') continue;
    for (std::size_t dot = section.size(); dot != std::string_view::npos;
         dot = f.key.find('.', dot + 1)) {
      const std::string_view tail = f.key.substr(dot + 1);
      if (tail.size() < best.length) break;
      for (std::size_t at = message.find(tail); at != std::string_view::npos;
           at = message.find(tail, at + 1)) {
        const std::size_t end = at + tail.size();
        const bool word = (at == 0 || !IsNameChar(message[at - 1])) &&
                          (end == message.size() || !IsNameChar(message[end]));
        if (!word) continue;
        if (tail.size() > best.length || at < best.at) best = {f.key, at, tail.size()};
        break;
      }
    }
  }
  return best;
}

}  // namespace

namespace {

// The pipeline section's values over PipelineParams' defaults.
PipelineParams FromSection(const PipelineConfig& c) {
  PipelineParams p;
  p.selection = c.selection;
  p.push = c.push;
  p.fresh_frames = c.fresh_frames;
  p.max_actions = c.max_actions;
  p.target_samples = c.target_samples;
  p.allow_push = c.allow_push;
  p.border_push = c.border_push;
  p.failure_memory = c.failure_memory;
  p.avoid_large_segments = c.avoid_large_segments;
  p.heavy_match_m = c.heavy_match_m;
  p.min_segment_frames = c.min_segment_frames;
  p.action_reach_m = c.action_reach_m;
  p.site = c.site;
  p.look = c.look;
  return p;
}

}  // namespace

void PipelineConfig::Validate() const { FromSection(*this).Validate(); }

PipelineParams ToPipelineParams(const Config& config) {
  PipelineParams p = FromSection(config.pipeline);
  p.filter = config.filter;
  return p;
}

Config ParseConfig(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = io_detail::LoadYaml(yaml_text, source_name);
  Config config;
  if (!root.IsNull()) {
    if (!root.IsMap()) throw ConfigError(source_name + ": the configuration must be a YAML map");
    Apply(root, "", source_name, &config);
  }
  for (const Section& section : kSections) {
    try {
      section.validate(config);
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      const NamedKey named = KeyNamedIn(section.name, message);
      if (named.key.empty()) {
        throw ConfigError(source_name + ": " + std::string(section.name) + ": " + message);
      }
      if (named.at == 0) {
        throw ConfigError(source_name + ": '" + std::string(named.key) + "'" +
                          message.substr(named.length));
      }
      throw ConfigError(source_name + ": '" + std::string(named.key) + "': " + message);
    }
  }
  return config;
}

Config LoadConfig(const std::filesystem::path& path) {
  return ParseConfig(ReadTextFile(path), path.string());
}

std::string ConfigToYaml(const Config& config) {
  Config copy = config;
  std::ostringstream out;
  std::vector<std::string_view> open;  // sections of the previous key
  for (const Field& f : kFields) {
    std::vector<std::string_view> parts;
    for (std::size_t begin = 0;;) {
      const std::size_t dot = f.key.find('.', begin);
      parts.push_back(f.key.substr(begin, dot - begin));
      if (dot == std::string_view::npos) break;
      begin = dot + 1;
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    open.resize(common);
    for (; open.size() + 1 < parts.size(); open.push_back(parts[open.size()])) {
      out << std::string(2 * open.size(), ' ') << parts[open.size()] << ":\n";
    }
    out << std::string(2 * open.size(), ' ') << parts.back() << ": ";
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, bool>) {
            out << (*p ? "true" : "false");
          } else if constexpr (std::is_same_v<T, double>) {
            out << io_detail::FormatDouble(*p);
          } else {
            out << *p;
          }
        },
        f.get(copy));
    out << "\n";
  }
  return out.str();
}

}  // namespace pushgrasp
