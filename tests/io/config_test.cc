#include "pushgrasp/io/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Every configurable field with a value different from its default, listed independently of the
// io implementation: X(member path, value).
#define PUSHGRASP_NON_DEFAULT_FIELDS(X)                 \
  X(segmentation.outlier.enabled, false)                \
  X(segmentation.outlier.mean_k, 8)                     \
  X(segmentation.outlier.stddev_mul, 2.5)               \
  X(segmentation.outlier.pixel_neighbours_k, 6)         \
  X(segmentation.outlier.depth_normalized, false)       \
  X(segmentation.outlier.wide_window_below_pixels, 0)   \
  X(segmentation.outlier.wide_window_k, 12)             \
  X(segmentation.plane.distance_threshold_m, 0.004)     \
  X(segmentation.plane.max_iterations, 250)             \
  X(segmentation.plane.subsample_stride, 2)             \
  X(segmentation.plane.ground_margin_m, 0.0125)         \
  X(segmentation.plane.seed, 18446744073709551615u)     \
  X(segmentation.cluster.tolerance_m, 0.0075)           \
  X(segmentation.cluster.min_points, 30)                \
  X(segmentation.cluster.max_points, 50000)             \
  X(segmentation.cluster.neighbour_radius_px, 2)        \
  X(grasp.trim_fraction, 0.1)                           \
  X(grasp.min_points, 12)                               \
  X(grasp.both_orientations, false)                     \
  X(grasp.canonical_yaw_when_free, false)               \
  X(grasp.hand.max_opening_m, 0.09)                     \
  X(grasp.hand.min_width_m, 0.02)                       \
  X(grasp.hand.min_height_m, 0.01)                      \
  X(grasp.hand.max_height_m, 0.1)                       \
  X(grasp.hand.max_length_m, 0.15)                      \
  X(filter.kappa, 7)                                    \
  X(filter.eps_T_m, 0.03)                               \
  X(filter.eps_A_rad, 0.2)                              \
  X(filter.l_min, 3)                                    \
  X(filter.half_turn_symmetric, false)                  \
  X(pipeline.fresh_frames, 4)                           \
  X(pipeline.max_actions, 12)                           \
  X(pipeline.target_samples, 3)                         \
  X(pipeline.allow_push, false)                         \
  X(pipeline.border_push, false)                        \
  X(pipeline.failure_memory, false)                     \
  X(pipeline.heavy_match_m, 0.06)                       \
  X(pipeline.min_segment_frames, 2)                     \
  X(pipeline.selection.eps_discard_m, 0.07)             \
  X(pipeline.selection.prefer_short_side, true)         \
  X(pipeline.selection.short_side_max_angle_rad, 0.3)   \
  X(pipeline.selection.short_side_min_aspect, 1.3)      \
  X(pipeline.selection.short_side_max_height_m, 0.025)  \
  X(pipeline.selection.close_toward_centre, false)      \
  X(pipeline.selection.close_toward_centre_min_m, 0.03) \
  X(pipeline.selection.shove_obstacle_m, 0.15)          \
  X(pipeline.push.push_length_m, 0.12)                  \
  X(pipeline.push.approach_m, 0.05)                     \
  X(pipeline.push.tip_height_m, 0.015)                  \
  X(pipeline.push.border_depth_m, 0.025)                \
  X(pipeline.push.centre_tolerance_m, 0.035)            \
  X(pipeline.push.max_turn_rad, 1.0)                    \
  X(pipeline.push.turn_steps, 2)                        \
  X(pipeline.action_reach_m, 0.2)                       \
  X(pipeline.site.match_m, 0.05)                        \
  X(pipeline.site.drift_per_m, 0.02)                    \
  X(pipeline.site.max_match_m, 0.1)                     \
  X(pipeline.look.enabled, false)                       \
  X(pipeline.look.max_per_view, 1)                      \
  X(pipeline.look.min_frames, 3)                        \
  X(pipeline.look.min_width_m, 0.02)

constexpr const char* kFullYaml = R"(# every key, none at its default
segmentation:
  outlier: {enabled: false, mean_k: 8, stddev_mul: 2.5, pixel_neighbours_k: 6, depth_normalized: false,
            wide_window_below_pixels: 0, wide_window_k: 12}
  plane:
    distance_threshold_m: 0.004
    max_iterations: 250
    subsample_stride: 2
    ground_margin_m: 0.0125
    seed: 18446744073709551615
  cluster:
    tolerance_m: 0.0075
    min_points: 30
    max_points: 50000
    neighbour_radius_px: 2
grasp:
  trim_fraction: 0.1
  min_points: 12
  both_orientations: false
  canonical_yaw_when_free: false
  hand:
    max_opening_m: 0.09
    min_width_m: 0.02
    min_height_m: 0.01
    max_height_m: 0.1
    max_length_m: 0.15
filter:
  kappa: 7
  eps_T_m: 0.03
  eps_A_rad: 0.2
  l_min: 3
  half_turn_symmetric: false
pipeline:
  fresh_frames: 4
  max_actions: 12
  target_samples: 3
  allow_push: false
  border_push: false
  failure_memory: false
  heavy_match_m: 0.06
  min_segment_frames: 2
  selection:
    eps_discard_m: 0.07
    prefer_short_side: true
    short_side_max_angle_rad: 0.3
    short_side_min_aspect: 1.3
    short_side_max_height_m: 0.025
    close_toward_centre: false
    close_toward_centre_min_m: 0.03
    shove_obstacle_m: 0.15
  push:
    push_length_m: 0.12
    approach_m: 0.05
    tip_height_m: 0.015
    border_depth_m: 0.025
    centre_tolerance_m: 0.035
    max_turn_rad: 1.0
    turn_steps: 2
  action_reach_m: 0.2
  site: {match_m: 0.05, drift_per_m: 0.02, max_match_m: 0.1}
  look: {enabled: false, max_per_view: 1, min_frames: 3, min_width_m: 0.02}
)";

Config NonDefaultConfig() {
  Config c;
#define PUSHGRASP_SET(member, value) c.member = value;
  PUSHGRASP_NON_DEFAULT_FIELDS(PUSHGRASP_SET)
#undef PUSHGRASP_SET
  return c;
}

void ExpectNonDefault(const Config& c) {
  const Config defaults;
#define PUSHGRASP_CHECK(member, value)                       \
  EXPECT_EQ(c.member, decltype(c.member)(value)) << #member; \
  EXPECT_NE(defaults.member, decltype(c.member)(value)) << #member " is its default";
  PUSHGRASP_NON_DEFAULT_FIELDS(PUSHGRASP_CHECK)
#undef PUSHGRASP_CHECK
}

void ExpectEqual(const Config& a, const Config& b) {
#define PUSHGRASP_CHECK(member, value) EXPECT_EQ(a.member, b.member) << #member;
  PUSHGRASP_NON_DEFAULT_FIELDS(PUSHGRASP_CHECK)
#undef PUSHGRASP_CHECK
}

// Number of members of an aggregate, so a field added to a Params struct fails the coverage test.
struct AnyField {
  template <typename T>
  operator T() const;
};
template <typename T, typename... A>
constexpr std::size_t Arity() {
  if constexpr (requires { T{A{}..., AnyField{}}; }) {
    return Arity<T, A..., AnyField>();
  } else {
    return sizeof...(A);
  }
}

template <typename Error>
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseConfig(yaml, "test.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ConfigTest, EmptyInputKeepsEveryStructDefault) {
  for (const char* text : {"", "# nothing\n", "{}", "segmentation:\ngrasp: {}\n"}) {
    SCOPED_TRACE(text);
    ExpectEqual(ParseConfig(text), Config{});
  }
}

TEST(ConfigTest, FullFileSetsEveryField) { ExpectNonDefault(ParseConfig(kFullYaml)); }

TEST(ConfigTest, PartialFileKeepsOtherDefaults) {
  const Config c = ParseConfig("segmentation:\n  cluster:\n    tolerance_m: 0.02\n");
  EXPECT_EQ(c.segmentation.cluster.tolerance_m, 0.02);
  Config expected;
  expected.segmentation.cluster.tolerance_m = 0.02;
  ExpectEqual(c, expected);
}

TEST(ConfigTest, ToYamlRoundTripsFieldByField) {
  ExpectEqual(ParseConfig(ConfigToYaml(Config{})), Config{});
  ExpectNonDefault(ParseConfig(ConfigToYaml(NonDefaultConfig())));
  Config odd = NonDefaultConfig();
  odd.filter.eps_T_m = 0.1 + 0.2;  // not exactly representable in short decimal
  odd.grasp.hand.max_length_m = 1.0 / 3.0;
  odd.segmentation.plane.ground_margin_m = 0.0;
  ExpectEqual(ParseConfig(ConfigToYaml(odd)), odd);
}

TEST(ConfigTest, ToYamlEmitsEveryMemberOfEveryParamsStruct) {
  const YAML::Node root = YAML::Load(ConfigToYaml(Config{}));
  EXPECT_EQ(root.size(), Arity<Config>());
  EXPECT_EQ(root["segmentation"].size(), Arity<SegmentationParams>());
  EXPECT_EQ(root["segmentation"]["outlier"].size(), Arity<OutlierParams>());
  EXPECT_EQ(root["segmentation"]["plane"].size(), Arity<PlaneParams>());
  EXPECT_EQ(root["segmentation"]["cluster"].size(), Arity<ClusterParams>());
  EXPECT_EQ(root["grasp"].size(), Arity<GraspParams>());
  EXPECT_EQ(root["grasp"]["hand"].size(), Arity<HandParams>());
  EXPECT_EQ(root["filter"].size(), Arity<TemporalFilterParams>());
  EXPECT_EQ(root["pipeline"].size(), Arity<PipelineConfig>());
  EXPECT_EQ(root["pipeline"]["selection"].size(), Arity<SelectionParams>());
  EXPECT_EQ(root["pipeline"]["push"].size(), Arity<PushPlannerParams>());
  EXPECT_EQ(Arity<OutlierParams>(), 7u);  // the counter itself works
}

TEST(ConfigTest, UnknownKeysAreErrorsWithSuggestions) {
  EXPECT_THAT(
      ErrorOf<ConfigError>("segmentation:\n  cluster:\n    tolerence_m: 0.02\n"),
      AllOf(HasSubstr("test.yaml"), HasSubstr("unknown key 'segmentation.cluster.tolerence_m'"),
            HasSubstr("did you mean 'segmentation.cluster.tolerance_m'")));
  EXPECT_THAT(ErrorOf<ConfigError>("filtre:\n  kappa: 3\n"),
              AllOf(HasSubstr("unknown key 'filtre'"), HasSubstr("'filter'")));
  EXPECT_THAT(ErrorOf<ConfigError>("segmentation:\n  tolerance_m: 0.02\n"),
              HasSubstr("did you mean 'segmentation.cluster.tolerance_m'"));
  EXPECT_THAT(
      ErrorOf<ConfigError>("grasp:\n  hand:\n    colour: red\n"),
      AllOf(HasSubstr("unknown key 'grasp.hand.colour'"), ::testing::Not(HasSubstr("mean"))));
  EXPECT_THAT(ErrorOf<ConfigError>("segmentation:\n  cluster:\n    tolerance_m: 0.02\n"
                                   "  cluster:\n    min_points: 5\n"),
              HasSubstr("duplicate key 'segmentation.cluster'"));
}

TEST(ConfigTest, WrongTypesNameTheKey) {
  EXPECT_THAT(ErrorOf<ConfigError>("filter:\n  kappa: ten\n"),
              AllOf(HasSubstr("'filter.kappa'"), HasSubstr("integer"), HasSubstr("ten")));
  EXPECT_THAT(ErrorOf<ConfigError>("filter:\n  kappa: 2.5\n"), HasSubstr("'filter.kappa'"));
  EXPECT_THAT(ErrorOf<ConfigError>("filter:\n  eps_T_m: [1, 2]\n"),
              AllOf(HasSubstr("'filter.eps_T_m'"), HasSubstr("list")));
  EXPECT_THAT(ErrorOf<ConfigError>("filter:\n  eps_T_m:\n"), HasSubstr("'filter.eps_T_m'"));
  EXPECT_THAT(ErrorOf<ConfigError>("grasp:\n  both_orientations: 3\n"),
              HasSubstr("'grasp.both_orientations'"));
  EXPECT_THAT(ErrorOf<ConfigError>("segmentation:\n  plane:\n    seed: -1\n"),
              HasSubstr("'segmentation.plane.seed'"));
  EXPECT_THAT(ErrorOf<ConfigError>("segmentation: 5\n"),
              AllOf(HasSubstr("'segmentation'"), HasSubstr("map")));
  EXPECT_THAT(ErrorOf<ConfigError>("- 1\n- 2\n"), HasSubstr("test.yaml"));
}

TEST(ConfigTest, OutOfRangeValuesNameTheKey) {
  EXPECT_THAT(ErrorOf<ConfigError>("filter:\n  eps_T_m: -1\n"),
              AllOf(HasSubstr("test.yaml"), HasSubstr("'filter.eps_T_m'")));
  EXPECT_THAT(ErrorOf<ConfigError>("segmentation:\n  cluster:\n    max_points: 5\n"),
              HasSubstr("'segmentation.cluster.max_points'"));
  EXPECT_THAT(ErrorOf<ConfigError>("grasp:\n  hand:\n    max_height_m: 0.001\n"),
              HasSubstr("'grasp.hand.max_height_m'"));
  EXPECT_THAT(ErrorOf<ConfigError>("grasp:\n  min_points: 1\n"), HasSubstr("'grasp.min_points'"));
  EXPECT_THAT(ErrorOf<ConfigError>("segmentation:\n  outlier:\n    mean_k: 0\n"),
              HasSubstr("'segmentation.outlier.mean_k'"));
  EXPECT_THAT(ErrorOf<ConfigError>("filter:\n  eps_A_rad: .nan\n"),
              HasSubstr("'filter.eps_A_rad'"));
  EXPECT_THAT(ErrorOf<ConfigError>("pipeline:\n  max_actions: 0\n"),
              HasSubstr("'pipeline.max_actions'"));
  EXPECT_THAT(ErrorOf<ConfigError>("pipeline:\n  push:\n    push_length_m: -0.1\n"),
              HasSubstr("'pipeline.push.push_length_m'"));
  EXPECT_THAT(ErrorOf<ConfigError>("pipeline:\n  selection:\n    eps_discard_m: -1\n"),
              HasSubstr("'pipeline.selection.eps_discard_m'"));
}

TEST(ConfigTest, PipelineSectionMapsOntoPipelineParams) {
  const Config c = ParseConfig(kFullYaml);
  const PipelineParams p = ToPipelineParams(c);
  EXPECT_EQ(p.filter.kappa, 7);
  EXPECT_EQ(p.fresh_frames, 4);
  EXPECT_EQ(p.max_actions, 12);
  EXPECT_EQ(p.target_samples, 3);
  EXPECT_FALSE(p.allow_push);
  EXPECT_FALSE(p.border_push);
  EXPECT_FALSE(p.failure_memory);
  EXPECT_EQ(p.heavy_match_m, 0.06);
  EXPECT_EQ(p.selection.eps_discard_m, 0.07);
  EXPECT_EQ(p.push.push_length_m, 0.12);
  EXPECT_EQ(p.push.centre_tolerance_m, 0.035);
  EXPECT_EQ(p.min_segment_frames, 2);
  EXPECT_EQ(p.action_reach_m, 0.2);
  EXPECT_EQ(p.site.drift_per_m, 0.02);
  EXPECT_EQ(p.site.max_match_m, 0.1);
  EXPECT_FALSE(p.look.enabled);
  EXPECT_EQ(p.look.min_frames, 3);
  const PipelineParams d = ToPipelineParams(Config{});
  EXPECT_TRUE(d.border_push);
  EXPECT_TRUE(d.failure_memory);
  EXPECT_EQ(d.max_actions, PipelineParams{}.max_actions);
}

TEST(ConfigTest, YamlSyntaxErrorIsAnIoErrorWithTheLine) {
  EXPECT_THAT(ErrorOf<IoError>("filter:\n  kappa: 3\n  l_min: a: b\n"),
              AllOf(HasSubstr("test.yaml:3:"), HasSubstr("syntax")));
}

TEST(ConfigTest, MutatedTextGivesAConfigOrAnIoOrConfigError) {
  const std::string original = ConfigToYaml(NonDefaultConfig());
  const char replacements[] = {':', ' ', '\n', '-', '[', '{', '&', '*', '#', '"', 'x', '\t'};
  std::uint32_t state = 99;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int errors = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::string text = original;
    for (int k = 0; k < 1 + trial % 3; ++k) {
      text[next() % text.size()] = replacements[next() % sizeof(replacements)];
    }
    try {
      ParseConfig(text, "fuzz.yaml");
    } catch (const IoError& e) {
      EXPECT_THAT(e.what(), HasSubstr("fuzz.yaml"));
      ++errors;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("fuzz.yaml"));
      ++errors;
    }
  }
  EXPECT_GT(errors, 250);
}

TEST(ConfigTest, LoadConfigReadsFilesAndNamesThem) {
  const fs::path dir =
      fs::temp_directory_path() / ("pushgrasp_config_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "pushgrasp.yaml";
  std::ofstream(path) << kFullYaml;
  ExpectNonDefault(LoadConfig(path));
  std::ofstream(path) << "filter:\n  eps_T_m: -1\n";
  try {
    LoadConfig(path);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path.string()), HasSubstr("filter.eps_T_m")));
  }
  EXPECT_THROW(LoadConfig(dir / "missing.yaml"), IoError);
  EXPECT_THROW(LoadConfig(dir), IoError);
  fs::remove_all(dir);
}

TEST(ConfigTest, HugeFilesAreRefusedAndHugeValuesQuotedShort) {
  // --config on an endless or 50 MB file read until memory ran out, and echoed bad values whole.
  EXPECT_THROW(LoadConfig("/dev/zero"), IoError);
  const fs::path big = fs::temp_directory_path() / "pushgrasp_config_test_big.yaml";
  std::ofstream(big) << "grasp:\n  trim_fraction: " << std::string(2 << 20, '7') << "\n";
  try {
    LoadConfig(big);
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("larger than the limit"));
  }
  fs::remove(big);
  try {
    ParseConfig("grasp:\n  trim_fraction: " + std::string(100000, 'x') + "\n", "test.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);
    EXPECT_THAT(e.what(), HasSubstr("(100000 characters)"));
  }
}

}  // namespace
}  // namespace pushgrasp
