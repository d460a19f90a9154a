#include "pushgrasp/robot/collection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fakes.h"
#include "pushgrasp/core/perception/organized_segmenter.h"

namespace pushgrasp::robot {
namespace {

using ::testing::HasSubstr;

// A camera 1 m above an empty flat floor, looking straight down; its first `blind_frames` frames
// hold no valid depth.
class FloorCamera final : public DepthCamera {
 public:
  explicit FloorCamera(int blind_frames) : blind_frames_(blind_frames) {}
  CameraFrame Capture() override {
    CameraFrame f;
    f.intrinsics = {160, 120, 150.0, 150.0, 79.5, 59.5};
    f.depth.width = 160;
    f.depth.height = 120;
    const bool blind = captures++ < blind_frames_;
    f.depth.depth_m.assign(160 * 120, blind ? std::numeric_limits<float>::quiet_NaN() : 1.0f);
    f.X_WC.translation() = Eigen::Vector3d(0.75, 0.0, 1.75);
    f.X_WC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return f;
  }
  int captures = 0;

 private:
  int blind_frames_;
};

class FixedHead final : public Head {
 public:
  bool LookAt(const Eigen::Vector3d&) override { return true; }
};

class CountingObserver final : public CollectionObserver {
 public:
  void OnFrame(const CameraFrame&, const PointCloud&, const SegmentationResult&,
               const GraspResult&) override {
    ++frames;
  }
  void OnDecision(int, const Decision& d, const PipelineState&, double) override {
    decisions.push_back(d.type);
  }
  int frames = 0;
  std::vector<ActionType> decisions;
};

CollectionParams Params() {
  CollectionParams p;
  p.views = {{Pose2d{}, Eigen::Vector3d(0.75, 0.0, 0.75)}};
  p.pipeline.num_views = 1;
  p.safe_right.q_safe = Eigen::VectorXd::Zero(7);
  p.safe_left.q_safe = Eigen::VectorXd::Zero(7);
  return p;
}

struct Rig {
  explicit Rig(int blind_frames) : camera(blind_frames) {
    fake.robot.camera = &camera;
    fake.robot.head = &head;
  }
  testing::FakeRobot fake;
  FloorCamera camera;
  FixedHead head;
  OrganizedSegmenter segmenter;
  CountingObserver observer;
};

TEST(CollectionTest, AnEmptyFloorEndsTheRunAfterOneDecisionsWorthOfFrames) {
  Rig rig(0);
  const CollectionParams p = Params();
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, &rig.observer);
  EXPECT_EQ(r.stop, StopReason::kWorkspaceEmpty) << r.stop_detail;
  EXPECT_EQ(r.counts.actions, 0);
  EXPECT_EQ(r.frames, p.pipeline.fresh_frames);
  EXPECT_EQ(rig.observer.frames, r.frames);
  EXPECT_THAT(rig.observer.decisions, ::testing::ElementsAre(ActionType::kStop));
}

TEST(CollectionTest, FramesArePacedByTheRobotsClock) {
  Rig rig(0);
  const CollectionParams p = Params();
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, &rig.observer);
  // The fake's hand never waits on its own; the clock advanced one frame period per frame.
  EXPECT_NEAR(rig.fake.clock.now_s, r.frames * p.frame_period_s, 1e-9);
  rig.fake.robot.clock = nullptr;
  EXPECT_THROW(RunCollection(rig.fake.robot, rig.segmenter, p, nullptr), std::invalid_argument);
}

TEST(CollectionTest, ABlindCameraIsARobotFaultNotAnEmptyWorkspace) {
  Rig rig(1000);
  CollectionParams p = Params();
  p.max_frames_per_decision = 25;
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, &rig.observer);
  EXPECT_EQ(r.stop, StopReason::kRobotFault);
  EXPECT_THAT(r.stop_detail, HasSubstr("25 frames in a row without a support plane"));
  EXPECT_THAT(r.stop_detail, HasSubstr("no_valid_points"));
  EXPECT_EQ(r.frames, 25);
  EXPECT_EQ(r.counts.actions, 0);
  EXPECT_TRUE(rig.observer.decisions.empty());
}

TEST(CollectionTest, BlindFramesBeforeUsableOnesAreSkipped) {
  Rig rig(7);
  CollectionParams p = Params();
  p.max_frames_per_decision = 20;
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, &rig.observer);
  EXPECT_EQ(r.stop, StopReason::kWorkspaceEmpty) << r.stop_detail;
  EXPECT_EQ(r.frames, 7 + p.pipeline.fresh_frames);
}

TEST(CollectionTest, BadParamsNameWhatIsWrong) {
  Rig rig(0);
  const auto message = [&](const CollectionParams& p) {
    try {
      RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CollectionParams p = Params();
  p.views.clear();
  EXPECT_THAT(message(p), HasSubstr("views"));
  p = Params();
  p.pipeline.num_views = 2;
  EXPECT_THAT(message(p), HasSubstr("num_views"));
  p = Params();
  p.carry_path_B.clear();
  EXPECT_THAT(message(p), HasSubstr("carry_path_B"));
  p = Params();
  p.frame_period_s = 0.0;
  EXPECT_THAT(message(p), HasSubstr("frame_period_s"));
  p = Params();
  p.max_frames_per_decision = 0;
  EXPECT_THAT(message(p), HasSubstr("max_frames_per_decision"));
  p = Params();
  p.max_base_failures = 0;
  EXPECT_THAT(message(p), HasSubstr("max_base_failures"));
  EXPECT_EQ(rig.camera.captures, 0);  // nothing ran
}

}  // namespace
}  // namespace pushgrasp::robot
