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

// Real frames: every backend asked for on each organized capture of a folder, with the first
// call beside the steady median; steady frames of the organized backends allocate nothing.
TEST(BenchTest, RealFramesOfAFolder) {
  const auto r = Bench(std::string("--data ") + PUSHGRASP_REAL_DATA_DIR +
                       "/pcl/grabber_sequences --backend organized-nosplit --backend "
                       "organized-split --frames 1 --repeat 2 --camera S_L --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["real"]["frames"].size(), 3u);
  for (const auto& f : j["real"]["frames"]) {
    EXPECT_EQ(f["width"], 640);
    for (const char* b : {"organized-nosplit", "organized-split"}) {
      ASSERT_TRUE(f["backends"].contains(b)) << f.dump();
      EXPECT_GT(f["backends"][b]["s1_cpu_ms"].get<double>(), 0.0);
      EXPECT_GT(f["backends"][b]["first_s1s2_cpu_ms"].get<double>(), 0.0);
      EXPECT_GE(f["backends"][b]["segments"].get<int>(), 1);
      if (j["allocation_counting"].get<bool>()) {
        EXPECT_EQ(f["backends"][b]["max_allocations_per_frame"].get<double>(), 0.0) << b;
      }
    }
    EXPECT_FALSE(f["backends"].contains("pcl"));
  }
  EXPECT_EQ(j["real"]["backends"]["organized-split"]["frames"], 3);
}

TEST(BenchTest, BadInputNamesWhatIsWrong) {
  // Bad options are a bad command line (2), a bad input file is bad input (3).
  EXPECT_EQ(BenchErr("--backend organized").code, 2);  // --backend needs --data
  EXPECT_EQ(BenchErr("--data /nonexistent/folder --frames 1 --camera S_L").code, 3);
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
