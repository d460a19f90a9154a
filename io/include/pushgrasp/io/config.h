#pragma once
// The one YAML configuration file, mapped onto the Params structs. Defaults live in the structs;
// a key left out keeps its default. Unknown keys, wrong types and out-of-range values are
// ConfigError naming the key path ("segmentation.cluster.tolerance_m").
//
//   segmentation: {outlier: {...}, plane: {...}, cluster: {...}}
//   grasp: {trim_fraction: 0.05, min_points: 10, both_orientations: true, hand: {...}}
//   filter: {kappa: 10, eps_T_m: 0.025, eps_A_rad: 0.1, l_min: 5, half_turn_symmetric: true}
//   pipeline: {fresh_frames: 10, max_actions: 40, allow_push: true, border_push: true,
//              failure_memory: true, selection: {...}, push: {...}, ...}

#include <filesystem>
#include <string>

#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/segmentation.h"
#include "pushgrasp/core/pipeline/pipeline.h"

namespace pushgrasp {

/// The decision logic's settings (S3-S5 and the state machine): PipelineParams without what a run
/// derives itself (the filter comes from the `filter` section; the workspace centre and the seed
/// from the scenario; the number of views from the scanning strategy). Defaults are
/// PipelineParams' defaults; see there for units and ranges.
struct PipelineConfig {
  int fresh_frames = PipelineParams{}.fresh_frames;       ///< frames a decision waits for, >= 1
  int max_actions = PipelineParams{}.max_actions;         ///< grasp + push budget, >= 1
  int target_samples = PipelineParams{}.target_samples;   ///< 0 = until the workspace is empty
  bool allow_push = PipelineParams{}.allow_push;          ///< false: ablation "no pushing"
  bool border_push = PipelineParams{}.border_push;        ///< false: ablation "no border push"
  bool failure_memory = PipelineParams{}.failure_memory;  ///< false: ablation "no failure memory"
  bool avoid_large_segments = PipelineParams{}.avoid_large_segments;  ///< case-1 pushes
  double heavy_match_m = PipelineParams{}.heavy_match_m;         ///< segment match, metres, > 0
  int min_segment_frames = PipelineParams{}.min_segment_frames;  ///< in [1, fresh_frames]
  SelectionParams selection;                                     ///< S3 (eps_discard)
  PushPlannerParams push;                                        ///< S5
  double action_reach_m = PipelineParams{}.action_reach_m;  ///< views an action reopens, m, >= 0
  SiteMemoryParams site;                                    ///< the memory of the site in W
  CloserLookParams look;                                    ///< a closer look before "empty"
  /// Throws std::invalid_argument naming the field (as PipelineParams::Validate).
  void Validate() const;
};

struct Config {
  SegmentationParams segmentation;
  GraspParams grasp;
  TemporalFilterParams filter;
  PipelineConfig pipeline;
};

/// The PipelineParams of a config: its `pipeline` section with `filter`; the rest (workspace
/// centre, seed, views) at PipelineParams' defaults for the caller to set.
PipelineParams ToPipelineParams(const Config& config);

/// Parses YAML text; throws ConfigError (bad keys/values) or IoError (YAML syntax, with line).
Config ParseConfig(const std::string& yaml_text, const std::string& source_name = "<config>");
/// Reads and parses a file; throws IoError if it cannot be read.
Config LoadConfig(const std::filesystem::path& path);
/// Every value of the config, resolved, as YAML text that ParseConfig reads back to the same
/// Config.
std::string ConfigToYaml(const Config& config);

}  // namespace pushgrasp
