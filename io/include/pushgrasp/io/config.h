#pragma once
// The one YAML configuration file, mapped onto the Params structs. Defaults live in the structs;
// a key left out keeps its default. Unknown keys, wrong types and out-of-range values are
// ConfigError naming the key path ("segmentation.cluster.tolerance_m").
//
//   segmentation: {outlier: {...}, plane: {...}, cluster: {...}}
//   grasp: {trim_fraction: 0.05, min_points: 10, both_orientations: true, hand: {...}}
//   filter: {kappa: 10, eps_T_m: 0.025, eps_A_rad: 0.1, l_min: 5, half_turn_symmetric: true}

#include <filesystem>
#include <string>

#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp {

struct Config {
  SegmentationParams segmentation;
  GraspParams grasp;
  TemporalFilterParams filter;
};

/// Parses YAML text; throws ConfigError (bad keys/values) or IoError (YAML syntax, with line).
Config ParseConfig(const std::string& yaml_text, const std::string& source_name = "<config>");
/// Reads and parses a file; throws IoError if it cannot be read.
Config LoadConfig(const std::filesystem::path& path);
/// Every value of the config, resolved, as YAML text that ParseConfig reads back to the same
/// Config.
std::string ConfigToYaml(const Config& config);

}  // namespace pushgrasp
