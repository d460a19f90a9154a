// The replay's data and page (viz/replay.h): the log's steps and running counts, the sampled and
// quantised point clouds, missing frames, and every malformed input named by its line.

#include "pushgrasp/viz/replay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "pushgrasp/viz/draw.h"

namespace pushgrasp::viz {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const char* kTrial =
    R"({"type":"trial","log_version":2,"scenario":"pile","seed":1,"camera":"S_M","stones_total":2,)"
    R"("bed":{"centre_W":[0.75,0,0.75],"length_m":0.6,"width_m":0.8,"wall_height_m":0.06,"wall_thickness_m":0.02},)"
    R"("workspace":{"min_W":[0.47,-0.38],"max_W":[1.03,0.38],"floor_z_W":0.75},"rod_radius_m":0.012})";

// A grasp that collects, a push, a failed grasp, then the stop.
std::string FourStepLog() {
  return std::string(kTrial) + "\n" +
         R"({"type":"perception","frame":1,"boxes":[]})"
         "\n"
         R"({"type":"decision","action":0,"decision":"grasp","reason":"theta_exec non-empty","theta_prime":2,"theta_exec":1,"chosen":0,)"
         R"("candidates":[{"position_W":[0.7,0,0.77],"closing_W":[1,0,0],"approach_W":[0,0,-1],"opening_m":0.04,"height_m":0.03,"status":"executable"}]})"
         "\n"
         R"({"type":"outcome","action":0,"skill":"grasp","grasp":"grasped","transport":"delivered","collected":true,"truth":{"stones_in_container":1}})"
         "\n"
         R"({"type":"decision","action":1,"decision":"push","reason":"case 2","push":{"kind":"split","start":[0.6,0,0.76],"end":[0.8,0,0.76]}})"
         "\n"
         R"({"type":"stone_lost","stone":1,"from":"bed"})"
         "\n"
         R"({"type":"outcome","action":1,"skill":"push","push":"too_heavy","too_heavy":true,"truth":{"stones_in_container":1}})"
         "\n\n"
         R"({"type":"decision","action":2,"decision":"grasp","reason":"again"})"
         "\n"
         R"({"type":"outcome","action":2,"skill":"grasp","grasp":"empty","transport":"none","collected":false,"truth":{"stones_in_container":1}})"
         "\n"
         R"({"type":"decision","action":3,"decision":"stop","stop":"nothing_to_do","reason":"done"})"
         "\n";
}

json Data(const Replay& r) { return json::parse(r.Json()); }

std::string ThrowMessage(const std::string& log) {
  try {
    Replay r(log, "run/log.jsonl");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(ReplayTest, OneStepPerDecisionWithRunningCounts) {
  const Replay r(FourStepLog(), "log.jsonl");
  ASSERT_EQ(r.num_steps(), 4);
  EXPECT_TRUE(r.has_scene());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.step_action(i), i);
  const json d = Data(r);
  EXPECT_EQ(d["format"], "pushgrasp-replay");
  EXPECT_EQ(d["run"]["scenario"], "pile");
  EXPECT_EQ(d["run"]["stones_total"], 2);
  const json& s = d["steps"];
  EXPECT_EQ(s[0]["file"], "steps/000");
  EXPECT_EQ(s[0]["counts"]["grasps"], 1);
  EXPECT_EQ(s[0]["counts"]["stones"], 1);
  EXPECT_EQ(s[0]["counts"]["stones_truth"], true);
  EXPECT_EQ(s[0]["counts"]["pushes"], 0);
  EXPECT_EQ(s[1]["counts"]["pushes"], 1);
  EXPECT_EQ(s[1]["counts"]["push_failures"], 1);
  EXPECT_EQ(s[1]["lost"].size(), 1u);
  EXPECT_EQ(s[2]["counts"]["grasps"], 2);
  EXPECT_EQ(s[2]["counts"]["grasp_failures"], 1);
  EXPECT_EQ(s[2]["counts"]["stones_sensed"], 1);
  EXPECT_EQ(s[3]["decision"], "stop");
  EXPECT_TRUE(s[3]["outcome"].is_null());
  EXPECT_EQ(s[3]["counts"]["grasps"], 2);
  EXPECT_EQ(s[3]["counts"]["pushes"], 1);
  EXPECT_EQ(s[0]["candidates"].size(), 1u);
  EXPECT_TRUE(s[0]["points"].is_null());  // no frame set
}

TEST(ReplayTest, WithoutTruthTheStonesAreTheRobotsCount) {
  const Replay r(R"({"type":"decision","action":0,"decision":"grasp"})"
                 "\n"
                 R"({"type":"outcome","action":0,"skill":"grasp","collected":true})",
                 "log.jsonl");
  const json d = Data(r);
  EXPECT_FALSE(r.has_scene());
  EXPECT_EQ(d["steps"][0]["counts"]["stones"], 1);
  EXPECT_EQ(d["steps"][0]["counts"]["stones_truth"], false);
}

TEST(ReplayTest, AnEmptyLogHasNoSteps) {
  EXPECT_EQ(Replay("", "log.jsonl").num_steps(), 0);
  EXPECT_EQ(Replay("\n\n", "log.jsonl").num_steps(), 0);
  EXPECT_NO_THROW(json::parse(Replay("", "log.jsonl").Json()));
}

TEST(ReplayTest, UnknownLineTypesAreSkipped) {
  const Replay r(R"({"type":"from_the_future","x":1})"
                 "\n"
                 R"({"type":"decision","action":0,"decision":"stop"})",
                 "log.jsonl");
  EXPECT_EQ(r.num_steps(), 1);
}

TEST(ReplayTest, AMalformedLineIsNamedByItsNumber) {
  EXPECT_THAT(ThrowMessage(std::string(kTrial) + "\n{\"type\": \"decision\", \"act"),
              HasSubstr("run/log.jsonl line 2: not a JSON object"));
  EXPECT_THAT(ThrowMessage("\n\nhello\n"), HasSubstr("line 3: not a JSON object"));
  EXPECT_THAT(ThrowMessage("[1, 2]\n"), HasSubstr("line 1: not a JSON object"));
  EXPECT_THAT(ThrowMessage("{\"frame\": 1}\n"),
              HasSubstr("line 1: \"type\" must be a string (missing)"));
  EXPECT_THAT(ThrowMessage("{\"type\": 7}\n"),
              HasSubstr("line 1: \"type\" must be a string, got 7"));
  EXPECT_THAT(ThrowMessage(R"({"type":"decision","decision":"grasp"})"),
              HasSubstr("line 1: \"action\" must be an integer (missing)"));
  EXPECT_THAT(ThrowMessage(R"({"type":"decision","action":"x","decision":"grasp"})"),
              HasSubstr("\"action\" must be an integer, got \"x\""));
  EXPECT_THAT(ThrowMessage(R"({"type":"decision","action":0})"),
              HasSubstr("\"decision\" must be a string"));
  EXPECT_THAT(ThrowMessage(R"({"type":"outcome","action":4,"skill":"grasp"})"),
              HasSubstr("line 1: the outcome of action 4, which no decision before it announced"));
  EXPECT_THAT(ThrowMessage(R"({"type":"decision","action":0,"decision":"grasp"})"
                           "\n"
                           R"({"type":"outcome","action":0})"),
              HasSubstr("line 2: \"skill\" must be a string"));
}

TEST(ReplayTest, AMalformedSummaryIsNamed) {
  Replay r(FourStepLog(), "log.jsonl");
  EXPECT_THROW(r.SetSummary("{\"stones\": ", "run/summary.json"), std::invalid_argument);
  try {
    r.SetSummary("[1]", "run/summary.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("run/summary.json: not a JSON object"));
  }
  r.SetSummary(R"({"stones_collected": 1, "grasps": 2, "pushes": 1})", "summary.json");
  EXPECT_EQ(Data(r)["summary"]["grasps"], 2);
}

ReplayFrame FlatFrame(int w, int h, double z) {
  ReplayFrame f;
  f.depth.width = w;
  f.depth.height = h;
  f.depth.depth_m.assign(static_cast<std::size_t>(w) * h, static_cast<float>(z));
  f.intrinsics = {w, h, 100.0, 100.0, 0.5 * (w - 1), 0.5 * (h - 1)};
  return f;
}

std::string Unbase64(const std::string& text) {
  static const std::string kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  int bits = 0, value = 0;
  for (const char c : text) {
    if (c == '=') break;
    value = (value << 6) | static_cast<int>(kAlphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((value >> bits) & 0xff));
    }
  }
  return out;
}

TEST(ReplayTest, AFramesPointsAreInWQuantisedToAMillimetre) {
  Replay r(R"({"type":"decision","action":0,"decision":"grasp"})", "log.jsonl");
  ReplayFrame f = FlatFrame(4, 3, 1.0);
  f.depth.depth_m[5] = 0.0f;  // a hole
  f.X_WC.translation() = Eigen::Vector3d(0.5, -0.25, 2.0);
  f.labels.assign(12, 0);
  f.labels[6] = 7;
  r.SetFrame(0, f);
  const json s = Data(r)["steps"][0];
  const json& p = s["points"];
  ASSERT_EQ(p["count"], 11);  // every pixel (no workspace in the log), the hole left out
  EXPECT_EQ(p["stride"], 1);
  const std::string xyz = Unbase64(p["xyz_int16"].get<std::string>());
  ASSERT_EQ(xyz.size(), 11u * 3 * 2);
  const auto at = [&](int k) {
    return static_cast<std::int16_t>(static_cast<std::uint8_t>(xyz[2 * k]) |
                                     (static_cast<std::uint8_t>(xyz[2 * k + 1]) << 8));
  };
  const std::vector<double> origin = p["origin"].get<std::vector<double>>();
  // Pixel (0, 0): x = (0 - 1.5) / 100 at 1 m, y = (0 - 1) / 100, z = 1, then X_WC.
  EXPECT_NEAR(origin[0] + 0.001 * at(0), 0.5 - 0.015, 0.0006);
  EXPECT_NEAR(origin[1] + 0.001 * at(1), -0.25 - 0.01, 0.0006);
  EXPECT_NEAR(origin[2] + 0.001 * at(2), 3.0, 0.0006);
  const std::string labels = Unbase64(p["label_uint16"].get<std::string>());
  ASSERT_EQ(labels.size(), 11u * 2);
  EXPECT_EQ(static_cast<std::uint8_t>(labels[2 * 5]), 7);  // pixel 6 is the 6th point kept
  ASSERT_EQ(s["segment_colours"].size(), 1u);
  EXPECT_EQ(s["segment_colours"][0]["id"], 7);
  const Rgb c = LabelColour(7);
  char hex[8];
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c[0], c[1], c[2]);
  EXPECT_EQ(s["segment_colours"][0]["colour"], hex);  // the overview's colour of segment 7
  EXPECT_EQ(s["frame_camera"]["position_W"][2], 2.0);
}

TEST(ReplayTest, LargeFramesAreSampledToTheLimitOverTheWorkspace) {
  ReplayParams params;
  params.max_points_inside = 1000;
  params.outside_factor = 2;
  Replay r(std::string(kTrial) + "\n" + R"({"type":"decision","action":0,"decision":"grasp"})",
           "log.jsonl", params);
  // 100 x 100 pixels at 1 m looking straight down from 1.75 m over the bed centre: the region
  // (0.47..1.03 x -0.38..0.38, grown by 5 cm) holds all of them.
  ReplayFrame f = FlatFrame(100, 100, 1.0);
  f.intrinsics.fx = f.intrinsics.fy = 300.0;  // 0.33 m across at 1 m
  f.X_WC.translation() = Eigen::Vector3d(0.75, 0.0, 1.75);
  f.X_WC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  r.SetFrame(0, f);
  const json p = Data(r)["steps"][0]["points"];
  EXPECT_EQ(p["stride"], 4);  // 10000 / 16 <= 1000 < 10000 / 9
  EXPECT_EQ(p["count"], 25 * 25);
  // Moved 5 m away, every point lies outside the region: twice the stride.
  f.X_WC.translation() = Eigen::Vector3d(5.75, 0.0, 1.75);
  r.SetFrame(0, f);
  const json q = Data(r)["steps"][0]["points"];
  EXPECT_EQ(q["stride"], 1);
  EXPECT_EQ(q["outside_stride"], 2);
  EXPECT_EQ(q["count"], 50 * 50);
}

TEST(ReplayTest, BadFramesAreRefused) {
  Replay r(R"({"type":"decision","action":0,"decision":"grasp"})", "log.jsonl");
  ReplayFrame f = FlatFrame(4, 3, 1.0);
  f.labels.assign(5, 0);
  EXPECT_THROW(r.SetFrame(0, f), std::invalid_argument);
  f.labels.clear();
  f.intrinsics.width = 8;
  EXPECT_THROW(r.SetFrame(0, f), std::invalid_argument);
  EXPECT_THROW(r.SetFrame(1, FlatFrame(4, 3, 1.0)), std::invalid_argument);
  EXPECT_THROW(r.SetFrame(-1, FlatFrame(4, 3, 1.0)), std::invalid_argument);
  ReplayParams bad;
  bad.max_points_inside = 0;
  EXPECT_THROW(Replay("", "log.jsonl", bad), std::invalid_argument);
}

TEST(ReplayTest, AMissingFrameIsSaid) {
  Replay r(FourStepLog(), "log.jsonl");
  r.SetFrame(1, FlatFrame(4, 3, 1.0));
  r.SetFrameMissing(1, "steps/001.depth.png is missing");
  const json s = Data(r)["steps"][1];
  EXPECT_EQ(s["missing"], "steps/001.depth.png is missing");
  EXPECT_TRUE(s["points"].is_null());
  EXPECT_FALSE(Data(r)["steps"][0].contains("missing"));
}

TEST(ReplayTest, ThePageEmbedsThreeTheViewerAndTheDataSafely) {
  Replay r(R"({"type":"decision","action":0,"decision":"grasp","reason":"</script><b>x</b>"})",
           "log.jsonl");
  r.SetTitle("a <title> & more");
  r.AddNote("note <!-- not a comment");
  const std::string html = r.Html();
  EXPECT_THAT(html, HasSubstr("<title>a &lt;title&gt; &amp; more</title>"));
  EXPECT_THAT(html, HasSubstr("<script type=\"application/json\" id=\"replay-data\">"));
  EXPECT_THAT(html, HasSubstr("import * as THREE from \"data:text/javascript;base64,"));
  EXPECT_THAT(html, HasSubstr("The MIT License"));  // three's licence is kept
  // The only "</script" are the ends of the two scripts; the data's '<' are \u003c.
  std::size_t n = 0;
  for (std::size_t k = 0; (k = html.find("</script", k)) != std::string::npos; ++k) ++n;
  EXPECT_EQ(n, 2u);
  const std::size_t begin = html.find("id=\"replay-data\">") + 17;
  const std::string data = html.substr(begin, html.find("</script>", begin) - begin);
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_EQ(json::parse(data)["steps"][0]["reason"], "</script><b>x</b>");
  EXPECT_FALSE(ThreeJsVersion().empty());
}

TEST(ReplayTest, Base64) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

}  // namespace
}  // namespace pushgrasp::viz
