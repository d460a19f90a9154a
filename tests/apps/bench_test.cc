// End-to-end test of `pushgrasp bench`: the report of a small run, and bad input.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "testing/cli.h"

namespace {

pushgrasp::testing::CliRun Bench(const std::string& args) {
  return pushgrasp::testing::RunCli(std::string(PUSHGRASP_CLI) + " bench " + args);
}

// With stderr on stdout.
pushgrasp::testing::CliRun BenchErr(const std::string& args) {
  return pushgrasp::testing::RunCli("(" + std::string(PUSHGRASP_CLI) + " bench " + args + " 2>&1)");
}

// A crowded scene (more than 10 stones) is the same crowded scene for the S3 part: it used to take
// the scenario's full-size stones there, which cannot all be placed ("cannot place 30 separated
// stones"), and with 50 the physics diverged on a full contact buffer.
TEST(BenchTest, CrowdedSceneGivesTheWholeJsonReport) {
  const auto r = Bench("--stones 30 --frames 1 --repeat 1 --camera S_M --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["cameras"].size(), 1u);
  EXPECT_EQ(j["cameras"][0]["camera"], "S_M");
  EXPECT_EQ(j["cameras"][0]["frames"], 1);
  EXPECT_GT(j["cameras"][0]["ratio_s1s2"].get<double>(), 0.0);
  EXPECT_EQ(j["s3"]["hypotheses"], 50);
  EXPECT_GT(j["s3"]["s3_cpu_ms"].get<double>(), 0.0);
  EXPECT_GT(j["peak_rss_mb"].get<double>(), 0.0);
}

TEST(BenchTest, BadInputNamesWhatIsWrong) {
  // Bad options are a bad command line (2), a bad input file is bad input (3).
  auto r = BenchErr("--frames 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--frames and --repeat must be >= 1"), std::string::npos) << r.out;
  r = BenchErr("--stones -3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("stones.count"), std::string::npos) << r.out;
  const std::string pcd = ::testing::TempDir() + "bench_garbage.pcd";
  std::ofstream(pcd) << "garbage\n";
  r = BenchErr(pcd);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("not a PCD file"), std::string::npos) << r.out;
  EXPECT_EQ(Bench("--camera X").code, 2);
}

}  // namespace
