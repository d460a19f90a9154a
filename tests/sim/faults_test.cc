#include "pushgrasp/sim/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace pushgrasp::sim {
namespace {

const std::filesystem::path kFaultsDir =
    std::filesystem::path(PUSHGRASP_SOURCE_DIR) / "config" / "faults";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseFaults(yaml, "test.yaml");
  } catch (const FaultsError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultsTest, DefaultsAreNoFault) {
  EXPECT_FALSE(FaultParams{}.Any());
  EXPECT_EQ(ParseFaults("", "empty"), FaultParams{});
  EXPECT_EQ(FaultPreset("none"), FaultParams{});
  EXPECT_FALSE(ParseFaults("ft: {spike_N: 50}", "x").Any());  // a size without a chance
}

TEST(FaultsTest, ConfigFilesMatchThePresets) {
  int files = 0;
  for (const std::string& name : FaultPresetNames()) {
    const auto file = kFaultsDir / (name + ".yaml");
    if (name == "none") continue;  // the default, no file
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    EXPECT_EQ(LoadFaultsFile(file), FaultPreset(name)) << file;
    EXPECT_EQ(ResolveFaults(file.string()), FaultPreset(name));
    EXPECT_TRUE(FaultPreset(name).Any()) << name;
    ++files;
  }
  EXPECT_EQ(files, 7);
  // "all" is every class of the others at once.
  const FaultParams all = FaultPreset("all");
  EXPECT_EQ(all.depth_dropout, FaultPreset("depth_dropout").depth_dropout);
  EXPECT_EQ(all.ft, FaultPreset("ft").ft);
  EXPECT_EQ(all.odometry, FaultPreset("odometry").odometry);
  EXPECT_EQ(all.slip, FaultPreset("slip").slip);
  EXPECT_EQ(all.servo_timeout, FaultPreset("servo_timeout").servo_timeout);
  EXPECT_EQ(all.base_short, FaultPreset("base_short").base_short);
  EXPECT_EQ(ResolveFaults("slip"), FaultPreset("slip"));
}

TEST(FaultsTest, YamlRoundTripsEveryValue) {
  for (const std::string& name : FaultPresetNames()) {
    const FaultParams p = FaultPreset(name);
    EXPECT_EQ(ParseFaults(FaultsToYaml(p), name), p) << FaultsToYaml(p);
  }
  FaultParams odd = FaultPreset("all");
  odd.seed = 18446744073709551615ull;
  odd.ft.spike_N = 1.0 / 3;
  odd.slip.min_delay_s = 0.1;
  odd.depth_dropout.max_burst_frames = 1000;
  EXPECT_EQ(ParseFaults(FaultsToYaml(odd), "odd"), odd) << FaultsToYaml(odd);
}

TEST(FaultsTest, BadFilesGiveErrorsNamingTheKey) {
  const auto has = [](const std::string& yaml, const std::string& what) {
    const std::string e = ErrorOf(yaml);
    EXPECT_NE(e.find(what), std::string::npos) << yaml << " -> '" << e << "'";
  };
  has("slip: {probability: 0.5, chance: 1}", "test.yaml: slip.chance: unknown key");
  has("slips: {probability: 0.5}", "test.yaml: slips: unknown key");
  has("depth_dropout: {probability: 1.5}",
      "test.yaml: depth_dropout.probability: must be in [0, 1]");
  has("depth_dropout: {probability: .nan}", "depth_dropout.probability");
  has("depth_dropout: {max_burst_frames: 0}", "depth_dropout.max_burst_frames: must be >= 1");
  has("depth_dropout: {max_burst_frames: 2.5}",
      "depth_dropout.max_burst_frames: has the wrong type");
  has("ft: {spike_N: lots}", "ft.spike_N: has the wrong type");
  has("ft: {spike_N: .inf}", "ft.spike_N: must be finite");
  has("ft: {bias_walk_N_per_sqrt_s: -0.1}", "ft.bias_walk_N_per_sqrt_s");
  has("odometry: {drift_per_m: 2}", "odometry.drift_per_m");
  has("slip: {min_delay_s: 2, max_delay_s: 1}", "slip.max_delay_s: must be in [min_delay_s, 60]");
  has("slip: {open_s: 0}", "slip.open_s");
  has("servo_timeout: {min_fraction: 0.9, max_fraction: 0.5}", "servo_timeout.max_fraction");
  has("base_short: {max_fraction: 1}", "base_short.max_fraction: must be in [min_fraction, 1)");
  has("seed: -3", "seed: must be >= 0");
  has("slip: 0.5", "slip: must be a mapping");
  has("slip: {probability: [1, 2]}", "slip.probability: must be a single value");
  has("slip: {probability: 0.5", "test.yaml: YAML syntax error at line");
  EXPECT_THROW(LoadFaultsFile("/nonexistent/faults.yaml"), FaultsError);
  EXPECT_THROW(ResolveFaults("nonsense"), FaultsError);
  EXPECT_THROW(FaultPreset("nonsense"), FaultsError);
}

}  // namespace
}  // namespace pushgrasp::sim
