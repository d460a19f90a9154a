// End-to-end test of `pushgrasp config`: the resolved YAML reads back as itself, and every kind of
// bad --config file is a bad configuration (exit 2, README's table) naming what is wrong.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "testing/cli.h"

namespace {

namespace fs = std::filesystem;

pushgrasp::testing::CliRun Config(const std::string& args) {
  return pushgrasp::testing::RunCli("(" + std::string(PUSHGRASP_CLI) + " config " + args +
                                    " 2>&1)");
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(ConfigCliTest, TheResolvedConfigurationReadsBackAsItself) {
  const auto defaults = Config("");
  ASSERT_EQ(defaults.code, 0) << defaults.out;
  EXPECT_NE(defaults.out.find("segmentation:"), std::string::npos) << defaults.out;
  const auto again = Config("--config " + Write("resolved.yaml", defaults.out));
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(again.out, defaults.out);
  // A file that sets one key shows it in the resolved output.
  const auto changed =
      Config("--config " + Write("one_key.yaml", "segmentation: {cluster: {min_points: 40}}\n"));
  ASSERT_EQ(changed.code, 0) << changed.out;
  EXPECT_NE(changed.out, defaults.out);
  EXPECT_NE(changed.out.find("min_points: 40"), std::string::npos) << changed.out;
}

TEST(ConfigCliTest, EveryBadConfigFileIsABadConfigurationNamingTheProblem) {
  const struct {
    std::string args, says;
  } cases[] = {
      {"--config " + (fs::path(::testing::TempDir()) / "no_such.yaml").string(), "no such file"},
      {"--config /dev/zero", "larger than the limit"},
      {"--config " + Write("unknown.yaml", "segmentation: {nosuch: 1}\n"),
       "unknown key 'segmentation.nosuch'"},
      {"--config " + Write("syntax.yaml", "a: [\n"), "YAML syntax error"},
      {"--config " + Write("range.yaml", "segmentation: {cluster: {min_points: -4}}\n"),
       "segmentation.cluster.min_points"},
      {"--bogus", "--bogus"},
  };
  for (const auto& c : cases) {
    const auto r = Config(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << ": " << r.out;
  }
}

}  // namespace
