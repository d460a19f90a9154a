// The robot integration example (examples/custom_robot): its stand-in robot behaves as the
// interfaces promise, and the collection loop over it collects the stones of the recorded frames.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "my_robot.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/robot/collection.h"
#include "pushgrasp/robot/skills.h"

namespace my_robot {
namespace {

namespace robot = pushgrasp::robot;

const std::string kFrames = PUSHGRASP_SOURCE_DIR "/examples/custom_robot/frames";

// The stones' centres in W from the simulator's ground truth (frames/truth.yaml).
std::vector<Eigen::Vector3d> TrueStones() {
  std::vector<Eigen::Vector3d> stones;
  for (const YAML::Node& s : YAML::LoadFile(kFrames + "/truth.yaml")["stones"]) {
    const auto t = s["translation"].as<std::vector<double>>();
    stones.emplace_back(t[0], t[1], t[2]);
  }
  return stones;
}

class Recorder final : public robot::CollectionObserver {
 public:
  void OnFrame(const robot::CameraFrame&, const pushgrasp::PointCloud&,
               const pushgrasp::SegmentationResult& s, const pushgrasp::GraspResult&) override {
    segments.push_back(static_cast<int>(s.segments.size()));
  }
  void OnDecision(int, const pushgrasp::Decision& d, const pushgrasp::PipelineState&,
                  double) override {
    decisions.push_back(d);
  }
  void OnGrasp(int, const robot::GraspSkillResult& g, const robot::TransportResult* t,
               pushgrasp::GraspReport) override {
    grasps.push_back(g.outcome);
    transports.push_back(t ? t->outcome : robot::TransportOutcome::kUnreachable);
  }
  std::vector<int> segments;  ///< per frame
  std::vector<pushgrasp::Decision> decisions;
  std::vector<robot::GraspOutcome> grasps;
  std::vector<robot::TransportOutcome> transports;
};

struct Trial {
  explicit Trial(int max_actions) : my(kFrames, RecordedBed()) {
    robot::CollectionParams params = MyCollectionParams(my, RecordedBed());
    params.pipeline.max_actions = max_actions;
    pushgrasp::OrganizedSegmenter segmenter;
    result = robot::RunCollection(my.robot(), segmenter, params, &recorder);
  }
  MyRobot my;
  Recorder recorder;
  robot::CollectionResult result;
};

TEST(CustomRobotExampleTest, TheLoopCollectsEveryStoneOfTheRecordedBedAndStops) {
  const std::vector<Eigen::Vector3d> stones = TrueStones();
  ASSERT_EQ(stones.size(), 8u);
  const Trial run(12);
  const robot::CollectionResult& r = run.result;
  EXPECT_EQ(r.stop, pushgrasp::StopReason::kWorkspaceEmpty) << r.stop_detail;
  // S1 sees the eight stones in the first frames (and nothing once they are gone).
  ASSERT_FALSE(run.recorder.segments.empty());
  EXPECT_EQ(run.recorder.segments.front(), 8);
  EXPECT_EQ(run.recorder.segments.back(), 0);
  EXPECT_EQ(r.frames, static_cast<int>(run.recorder.segments.size()));
  // Eight grasps, each on a different stone, each lifted and delivered by the sensors' verdict.
  EXPECT_EQ(r.counts.actions, 8);
  EXPECT_EQ(r.counts.grasps, 8);
  EXPECT_EQ(r.counts.grasp_failures, 0);
  EXPECT_EQ(r.counts.samples, 8);
  EXPECT_EQ(run.my.scene().carried_away(), 8);
  EXPECT_THAT(run.recorder.grasps, ::testing::Each(robot::GraspOutcome::kGrasped));
  EXPECT_THAT(run.recorder.transports, ::testing::Each(robot::TransportOutcome::kDelivered));
  std::vector<int> grasped(stones.size(), 0);
  for (const pushgrasp::Decision& d : run.recorder.decisions) {
    if (d.type != pushgrasp::ActionType::kGrasp) continue;
    const Eigen::Vector3d p_W = d.grasp.X_FG.translation().cast<double>();
    for (std::size_t i = 0; i < stones.size(); ++i) {
      grasped[i] += (p_W - stones[i]).head<2>().norm() < 0.03;
    }
  }
  EXPECT_THAT(grasped, ::testing::Each(1));
  ASSERT_EQ(run.recorder.decisions.size(), 9u);
  EXPECT_EQ(run.recorder.decisions.back().type, pushgrasp::ActionType::kStop);
}

TEST(CustomRobotExampleTest, TheActionBudgetStopsTheLoop) {
  const Trial run(2);
  EXPECT_EQ(run.result.stop, pushgrasp::StopReason::kActionBudget) << run.result.stop_detail;
  EXPECT_EQ(run.result.counts.actions, 2);
  EXPECT_EQ(run.result.counts.samples, 2);
  EXPECT_EQ(run.my.scene().carried_away(), 2);
}

TEST(CustomRobotExampleTest, TheCameraPlaysTheFramesAndErasesWhatWasCarriedAway) {
  const std::vector<robot::CameraFrame> frames = ReadFrames(kFrames);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].depth.width, 320);
  EXPECT_EQ(frames[0].intrinsics.height, 240);
  EXPECT_NEAR(frames[0].X_WC.translation().z(), 1.6, 1e-9);
  Scene scene(frames, RecordedBed());
  EXPECT_NEAR(scene.gravel_z(), 0.75, 0.01);
  PlaybackCamera camera(frames, &scene);
  const Eigen::Vector3d stone = TrueStones()[2];  // 7.8 cm, the largest
  EXPECT_GT(scene.SurfaceZ(stone, 0.02), scene.gravel_z() + 0.02);
  // Points of the frame within 3 cm of the stone and above the gravel.
  const auto stone_points = [&](const robot::CameraFrame& f) {
    pushgrasp::PointCloud cloud_C;
    pushgrasp::DepthToCloud(f.depth, f.intrinsics, &cloud_C);
    int n = 0;
    for (const Eigen::Vector3f& p_C : cloud_C.points) {
      if (!p_C.allFinite()) continue;
      const Eigen::Vector3d p_W = f.X_WC * p_C.cast<double>();
      n += (p_W - stone).head<2>().norm() < 0.03 && p_W.z() > scene.gravel_z() + 0.01;
    }
    return n;
  };
  EXPECT_GT(stone_points(camera.Capture()), 50);
  scene.CarryAway(stone);
  EXPECT_NEAR(scene.SurfaceZ(stone, 0.02), scene.gravel_z(), 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(stone_points(camera.Capture()), 0) << "frame " << i;
}

TEST(CustomRobotExampleTest, ReadFramesNamesAFolderWithoutFrames) {
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / "no_frames_here";
  std::filesystem::create_directories(empty);
  try {
    ReadFrames(empty);
    FAIL() << "no error";
  } catch (const pushgrasp::IoError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no_frames_here"));
  }
}

TEST(CustomRobotExampleTest, IkIsExactWithinTheLimitsAndUnreachableOutside) {
  const CartesianKinematics k;
  Eigen::VectorXd q(6);
  q << 0.7, -0.1, 0.8, 0.3, -0.2, 2.5;
  const robot::IkResult ik = k.SolveIk(ArmSide::kRight, k.ToolPose(ArmSide::kRight, q), q);
  EXPECT_TRUE(ik.reachable);
  EXPECT_LT((ik.q - q).norm(), 1e-9);
  // Yaw is taken on the turn nearest the seed: no jump of 2 pi between ticks.
  Eigen::VectorXd seed = q;
  seed[5] = 2.5 - 2 * M_PI + 0.05;
  EXPECT_NEAR(k.SolveIk(ArmSide::kRight, k.ToolPose(ArmSide::kRight, q), seed).q[5], 2.5 - 2 * M_PI,
              1e-9);
  Eigen::Isometry3d far = k.ToolPose(ArmSide::kRight, q);
  far.translation().x() = 1.5;  // beyond the reach
  EXPECT_FALSE(k.SolveIk(ArmSide::kRight, far, q).reachable);
  Eigen::Isometry3d up = k.ToolPose(ArmSide::kRight, q);
  up.linear() = Eigen::Matrix3d::Identity();  // tool pointing up: roll pi is out of the limits
  EXPECT_FALSE(k.SolveIk(ArmSide::kRight, up, q).reachable);
}

// Puts the right tool at p_W pointing down (the base is at the origin of W).
void PlaceHand(const MyRobot& my, const Eigen::Vector3d& p_W) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q.head<3>() = p_W;
  my.robot().right_arm->Servo(q, 0.01);
}

TEST(CustomRobotExampleTest, TheHandHoldsAStoneOnlyWhereOneStandsOutOfTheGravel) {
  const MyRobot my(kFrames, RecordedBed());
  robot::Hand& hand = *my.robot().hand;
  const double empty = hand.EmptyClosedAngleSum();
  const Eigen::Vector3d stone = TrueStones()[4];
  // Bare gravel between the stones (no stone within 10 cm of these points).
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.6, -0.25, 0.75), Eigen::Vector3d(0.95, -0.1, 0.75),
        Eigen::Vector3d(0.85, 0.3, 0.75)}) {
    PlaceHand(my, p);
    hand.Close();
    EXPECT_NEAR(hand.FingerAngles().sum(), empty, 1e-9) << p.transpose();
    hand.Open();
  }
  PlaceHand(my, stone);
  hand.Close();
  EXPECT_LT(hand.FingerAngles().sum(), empty - 0.3);
  // Opened where it was picked, the stone stays on the bed; the wrist felt its weight meanwhile.
  hand.Open();
  EXPECT_NEAR(hand.FingerAngles().sum(), 0.0, 1e-9);
  EXPECT_EQ(my.scene().carried_away(), 0);
}

TEST(CustomRobotExampleTest, TheWristSensorsFeelWeightContactAndAStoneInTheRodsWay) {
  const MyRobot my(kFrames, RecordedBed());
  const robot::Robot& r = my.robot();
  const Eigen::Vector3d stone = TrueStones()[2];
  PlaceHand(my, stone + Eigen::Vector3d(0, 0, 0.1));
  const Eigen::Vector3d free_W = robot::ForceInWorld(r, ArmSide::kRight, r.right_ft->Read());
  EXPECT_LT(free_W.z(), -5.0);  // the hand's own weight: the skills tare it
  PlaceHand(my, Eigen::Vector3d(stone.x(), stone.y(), my.scene().SurfaceZ(stone, 0.015) - 0.001));
  const Eigen::Vector3d pressed_W = robot::ForceInWorld(r, ArmSide::kRight, r.right_ft->Read());
  EXPECT_NEAR((pressed_W - free_W).z(), WristFt::kStiffnessNpm * 0.001, 1e-6);
  // The rod sweeping through the stone along +x at 1 cm above the gravel meets it.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q.head<3>() = stone + Eigen::Vector3d(-0.06, 0, 0);
  q[2] = my.scene().gravel_z() + 0.01;
  r.left_arm->Servo(q, 0.01);
  const Eigen::Vector3d rest_W = robot::ForceInWorld(r, ArmSide::kLeft, r.left_ft->Read());
  double max_against = 0.0;
  for (int i = 0; i < 60; ++i) {
    q[0] += 0.002;
    r.left_arm->Servo(q, 0.01);
    const Eigen::Vector3d f_W = robot::ForceInWorld(r, ArmSide::kLeft, r.left_ft->Read()) - rest_W;
    EXPECT_LE(f_W.x(), 1e-9);
    max_against = std::max(max_against, -f_W.x());
  }
  EXPECT_NEAR(max_against, WristFt::kSlideN, 1e-9);
}

TEST(CustomRobotExampleTest, ThePushSkillRunsOnTheStandInAndStopsOnForce) {
  const MyRobot my(kFrames, RecordedBed());
  const robot::Robot& r = my.robot();
  const robot::CollectionParams params = MyCollectionParams(my, RecordedBed());
  robot::MoveToSafePose(r, ArmSide::kLeft, params.safe_left);
  // Through the largest stone along +x, the rod tip 1 cm above the gravel (as S5 plans it).
  const Eigen::Vector3d stone = TrueStones()[2];
  const Eigen::Vector3d start(stone.x() - 0.08, stone.y(), my.scene().gravel_z() + 0.01);
  const Eigen::Vector3d end = start + Eigen::Vector3d(0.16, 0, 0);
  const robot::PushResult done = robot::Push(r, start, end, params.push);
  EXPECT_EQ(done.outcome, robot::PushOutcome::kDone);
  EXPECT_NEAR(done.pushed_m, 0.16, 1e-3);
  EXPECT_NEAR(done.max_force_N, WristFt::kSlideN, 0.5);
  robot::PushParams weak = params.push;
  weak.force_limit_N = 0.5 * WristFt::kSlideN;  // the stone is now too heavy to push
  const robot::PushResult stopped = robot::Push(r, start, end, weak);
  EXPECT_EQ(stopped.outcome, robot::PushOutcome::kTooHeavy);
  EXPECT_LT(stopped.pushed_m, 0.08);
}

}  // namespace
}  // namespace my_robot
