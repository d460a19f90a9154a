#include "pushgrasp/robot/collection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fakes.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/core/scan/scan_views.h"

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
  // The loop waits one frame period per frame on the clock (the fake's hand never waits).
  EXPECT_NEAR(rig.fake.clock.waited_s, r.frames * p.frame_period_s, 1e-9);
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
  p = Params();
  p.drive_around_W = Eigen::AlignedBox2d(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1));
  EXPECT_THAT(message(p), HasSubstr("drive_around_W"));
  p = Params();
  p.drive_clearance_m = 0.0;
  EXPECT_THAT(message(p), HasSubstr("drive_clearance_m"));
  EXPECT_EQ(rig.camera.captures, 0);  // nothing ran
}

// ---------------------------------------------------------------------------------------------
// A fake site for the loop over several views: stones as boxes on a floor at z = 0, a base whose
// odometry drifts (the true pose runs ahead of it along +x by drift_per_m per metre driven), a head
// that looks where it is told, a camera straight down above the look-at point, and a segmenter
// that returns the stones the camera sees as segments, sampled on a grid whose spacing grows with
// the range (range / focal_px), through the same S2 as the real loop. The pipeline gets the
// camera pose from odometry, the segments from the true pose: drift shifts what it perceives.

struct FieldStone {
  Eigen::Vector2d p_W;  // true centre
  double size_m = 0.04;
  double height_m = 0.03;
  bool heavy = false;  // too heavy to push (and too large to grasp when wide)
  bool present = true;
};

struct Site {
  std::vector<FieldStone> stones;
  double view_half_m = 0.4;  // the camera sees this far from its look-at point, in x and y
  double focal_px = 300.0;
  Eigen::Vector3d camera_B = {0.1, 0.0, 0.85};
  int collected = 0;
  std::vector<Eigen::Vector2d> grasped_at_W;  // true tool positions where the hand closed
};

class DriftingBase final : public MobileBase {
 public:
  explicit DriftingBase(testing::FakeWorld* w) : w_(w) {}
  bool MoveTo(const Pose2d& target) override {
    // It stops shortfall_m short of a target ahead (and says it arrived), or at max_x_m (and says
    // it stopped short).
    Pose2d p = target;
    if (p.x_m > odom.x_m) p.x_m = std::max(odom.x_m, p.x_m - shortfall_m);
    const bool blocked = p.x_m > max_x_m;
    p.x_m = std::min(p.x_m, std::max(max_x_m, odom.x_m));
    const double d = std::hypot(p.x_m - odom.x_m, p.y_m - odom.y_m);
    odom = p;
    error_x_m += drift_per_m * d;
    w_->time_s += d / speed_mps;
    ++moves;
    if (on_move) on_move();
    return !blocked;
  }
  Pose2d Odometry() const override { return odom; }
  Pose2d True() const { return {odom.x_m + error_x_m, odom.y_m, odom.yaw_rad}; }
  Pose2d odom;
  double error_x_m = 0.0;
  double drift_per_m = 0.0;
  double speed_mps = 0.5;
  double shortfall_m = 0.0;
  double max_x_m = std::numeric_limits<double>::infinity();
  int moves = 0;
  std::function<void()> on_move;

 private:
  testing::FakeWorld* w_;
};

class LookingHead final : public Head {
 public:
  bool LookAt(const Eigen::Vector3d& p_W) override {
    look_at_W = p_W;
    return true;
  }
  Eigen::Vector3d look_at_W = Eigen::Vector3d::Zero();  // odometry frame
};

// The camera at its mount, pointing straight down (optical z along -z_W); where it looks only
// decides what it sees (SiteSegmenter), a footprint model.
Eigen::Isometry3d CameraPose(const Pose2d& base, const Site& site) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = base.ToIsometry() * site.camera_B;
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X;
}

class SiteCamera final : public DepthCamera {
 public:
  SiteCamera(const Site* site, const DriftingBase* base, const LookingHead* head,
             const testing::FakeWorld* w)
      : site_(site), base_(base), head_(head), w_(w) {}
  CameraFrame Capture() override {
    CameraFrame f;
    f.intrinsics = {8, 6, 8.0, 8.0, 3.5, 2.5};
    f.depth.width = 8;
    f.depth.height = 6;
    f.depth.depth_m.assign(48, 1.0f);
    f.X_WC = CameraPose(base_->Odometry(), *site_);
    f.time_s = w_->time_s;
    poses_W.push_back(base_->Odometry());
    return f;
  }
  std::vector<Pose2d> poses_W;  // base odometry at every capture

 private:
  const Site* site_;
  const DriftingBase* base_;
  const LookingHead* head_;
  const testing::FakeWorld* w_;
};

class SiteSegmenter final : public Segmenter {
 public:
  SiteSegmenter(const Site* site, const DriftingBase* base, const LookingHead* head)
      : site_(site), base_(base), head_(head) {}
  std::string_view name() const override { return "site"; }
  void Segment(const PointCloud&, const std::optional<Plane>&, SegmentationResult* r) override {
    r->Clear();
    const Pose2d truth = base_->True();
    const Eigen::Isometry3d X_WC = CameraPose(truth, *site_);
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    r->status = SegmentationStatus::kOk;
    r->X_CP = X_CW.cast<float>();  // P = W: the floor is z = 0
    r->plane_C.normal = (X_CW.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    r->plane_C.d = static_cast<float>(-r->plane_C.normal.cast<double>().dot(X_CW.translation()));
    // Where the head really looks: its target in the odometry frame, moved by the drift.
    const Eigen::Vector2d look(head_->look_at_W.x() + base_->error_x_m, head_->look_at_W.y());
    cloud_.points.clear();
    for (const FieldStone& s : site_->stones) {
      if (!s.present || ((s.p_W - look).cwiseAbs().array() > site_->view_half_m).any()) continue;
      const Eigen::Vector3d top(s.p_W.x(), s.p_W.y(), s.height_m);
      const double spacing = (top - X_WC.translation()).norm() / site_->focal_px;
      const int n = static_cast<int>(std::floor(s.size_m / spacing)) + 1;
      std::vector<std::int32_t> idx;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const double u = n > 1 ? s.size_m * (static_cast<double>(i) / (n - 1) - 0.5) : 0.0;
          const double v = n > 1 ? s.size_m * (static_cast<double>(j) / (n - 1) - 0.5) : 0.0;
          idx.push_back(static_cast<std::int32_t>(cloud_.points.size()));
          cloud_.points.push_back((X_CW * (top + Eigen::Vector3d(u, v, 0))).cast<float>());
        }
      }
      cloud_.width = static_cast<int>(cloud_.points.size());
      cloud_.height = 1;
      AppendSegment(cloud_, idx, r);
    }
    r->num_valid_points = 48;
  }

 private:
  const Site* site_;
  const DriftingBase* base_;
  const LookingHead* head_;
  PointCloud cloud_;
};

// The rod's F/T sensor: a high force while the rod tip is inside a heavy stone.
class BoulderFt final : public ForceTorqueSensor {
 public:
  BoulderFt(const Site* site, const DriftingBase* base, const Arm* arm, const Kinematics* k)
      : site_(site), base_(base), arm_(arm), k_(k) {}
  Wrench Read() const override {
    const Eigen::Vector3d tip = base_->True().ToIsometry() *
                                k_->ToolPose(ArmSide::kLeft, arm_->JointPositions()).translation();
    Wrench w;
    for (const FieldStone& s : site_->stones) {
      if (s.heavy && s.present && tip.z() < s.height_m &&
          ((tip.head<2>() - s.p_W).cwiseAbs().array() < 0.5 * s.size_m + 0.015).all()) {
        w.force_N = Eigen::Vector3d(100.0, 0.0, 0.0);
      }
    }
    return w;
  }

 private:
  const Site* site_;
  const DriftingBase* base_;
  const Arm* arm_;
  const Kinematics* k_;
};

struct FieldRig {
  static inline const Eigen::Vector3d kContainer_B = {0.3, -0.2, 0.2};
  FieldRig()
      : base(&fake.world),
        camera(&site, &base, &head, &fake.world),
        segmenter(&site, &base, &head),
        rod_ft(&site, &base, &fake.left, &fake.kin) {
    fake.world.surface_z_m = 0.0;
    fake.robot.camera = &camera;
    fake.robot.head = &head;
    fake.robot.base = &base;
    fake.robot.left_ft = &rod_ft;
    // The hand closing takes the stone under it (within 15 mm), opening drops it in the container.
    ON_CALL(fake.hand, CommandClosure(::testing::_)).WillByDefault([this](double c) {
      if (c >= 0.999 && !holding) {
        const Eigen::Vector3d tool =
            base.True().ToIsometry() *
            fake.kin.ToolPose(ArmSide::kRight, fake.arm.JointPositions()).translation();
        site.grasped_at_W.push_back(tool.head<2>());
        for (FieldStone& s : site.stones) {
          if (s.present && !s.heavy && (s.p_W - tool.head<2>()).norm() < 0.015) {
            s.present = false;
            holding = true;
            fake.world.load_N = 0.5;
            break;
          }
        }
      } else if (c <= 0.001 && holding) {
        // Released above the container (the end of the carry path), or dropped back on the floor.
        holding = false;
        fake.world.load_N = 0.0;
        const Eigen::Vector3d tool_B =
            fake.kin.ToolPose(ArmSide::kRight, fake.arm.JointPositions()).translation();
        if ((tool_B - kContainer_B).norm() < 0.01) {
          ++site.collected;
        } else {
          const Eigen::Vector3d tool_W = base.True().ToIsometry() * tool_B;
          site.stones.push_back({tool_W.head<2>()});
        }
      }
    });
  }
  CollectionParams Params(const WorkspaceRegion& region) {
    CollectionParams p;
    ScanViewParams scan;
    scan.camera_B = site.camera_B;
    scan.reach_depth_m = 0.6;
    scan.standoff_m = 0.45;
    SetScanViews(PlanScanViews(region, scan), &p);
    p.workspace.reset();  // the fake camera's cloud means nothing
    p.pipeline.workspace_centre_W = {0.75, 0.0, 0.0};
    p.safe_right.q_safe = Eigen::VectorXd::Zero(7);
    p.safe_left.q_safe = Eigen::VectorXd::Zero(7);
    p.carry_path_B = {RodPose(kContainer_B, Eigen::Vector3d::UnitX())};
    p.placement = {-0.4, 0.6, -0.5, 1.5, 0.05, 0.02};
    p.look.camera_B = site.camera_B;
    return p;
  }
  testing::FakeRobot fake;
  Site site;
  DriftingBase base;
  LookingHead head;
  SiteCamera camera;
  SiteSegmenter segmenter;
  BoulderFt rod_ft;
  bool holding = false;
};

WorkspaceRegion Strip(double y_max) {
  WorkspaceRegion r;
  r.min_W = {0.45, -0.4};
  r.max_W = {1.05, y_max};
  r.floor_z_W = 0.0;
  return r;
}

class EventLog final : public CollectionObserver {
 public:
  void OnFrame(const CameraFrame& f, const PointCloud&, const SegmentationResult&,
               const GraspResult&) override {
    events.push_back({'f', f.X_WC.translation().x(), ActionType::kObserve, false});
  }
  void OnDecision(int, const Decision& d, const PipelineState&, double) override {
    const bool reloc =
        d.type == ActionType::kGrasp &&
        !d.selection.candidates[static_cast<std::size_t>(d.selection.chosen)].reach.reachable;
    events.push_back({'d', 0.0, d.type, reloc});
  }
  void OnGrasp(int, const GraspSkillResult&, const TransportResult*, GraspReport r) override {
    events.push_back({'g', 0.0, ActionType::kGrasp, r == GraspReport::kCollected});
  }
  struct Event {
    char kind;
    double camera_x;
    ActionType type;
    bool flag;  // decision: needs a relocation; grasp: collected
  };
  std::vector<Event> events;
};

TEST(CollectionFieldTest, AFieldIsScannedViewByViewAndTheRunEndsOnlyWhenEveryViewIsEmpty) {
  FieldRig rig;
  rig.site.stones = {{{0.8, 1.5}}, {{0.7, 1.3}}};  // in the last view only
  CollectionParams p = rig.Params(Strip(1.6));
  ASSERT_EQ(p.views.size(), 3u);
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
  EXPECT_EQ(r.stop, StopReason::kWorkspaceEmpty) << r.stop_detail;
  EXPECT_EQ(r.counts.samples, 2);
  EXPECT_EQ(rig.site.collected, 2);
  EXPECT_EQ(r.scans, 2);
  for (const ViewStatus v : r.view_status) EXPECT_EQ(v, ViewStatus::kEmpty);
  // Driven: view 0 to view 2 and no farther (the grasps are reachable from view 2).
  const double path = (p.views[2].base.y_m - p.views[0].base.y_m);
  EXPECT_NEAR(r.driven_m, path, 1e-6);
  EXPECT_NEAR(r.driving_s, path / rig.base.speed_mps, 1e-6);
  EXPECT_EQ(r.relocations, 0);
  // Every view was looked at from its base pose with fresh frames.
  for (const ScanView& v : p.views) {
    EXPECT_GE(std::count_if(rig.camera.poses_W.begin(), rig.camera.poses_W.end(),
                            [&](const Pose2d& q) { return std::abs(q.y_m - v.base.y_m) < 1e-9; }),
              p.pipeline.fresh_frames);
  }
}

TEST(CollectionFieldTest, ATooHeavyBoulderInTheFirstViewDoesNotEndTheRunBeforeTheStonesOfTheNext) {
  FieldRig rig;
  rig.site.stones = {{{0.75, -0.2}, 0.25, 0.12, true}, {{0.75, 0.7}}, {{0.8, 0.6}}};
  CollectionParams p = rig.Params(Strip(0.8));
  ASSERT_EQ(p.views.size(), 2u);
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
  EXPECT_EQ(r.too_heavy, 1);
  EXPECT_EQ(r.counts.push_failures, 2);
  EXPECT_EQ(r.counts.samples, 2);
  EXPECT_EQ(rig.site.collected, 2);
  // The boulder is left, so not every view is empty.
  EXPECT_EQ(r.stop, StopReason::kNothingToDo) << r.stop_detail;
  EXPECT_EQ(r.view_status[0], ViewStatus::kBlocked);
  EXPECT_EQ(r.view_status[1], ViewStatus::kEmpty);
}

TEST(CollectionFieldTest, AStoneOutOfReachIsGraspedAfterARelocationAndFreshFrames) {
  FieldRig rig;
  rig.site.stones = {{{1.25, 0.0}}};  // beyond the arm's 1 m from the view's base
  rig.site.view_half_m = 0.6;
  rig.base.drift_per_m = 0.1;  // the relocation moves what the robot sees by ~3 cm
  CollectionParams p = rig.Params(Strip(0.4));
  ASSERT_EQ(p.views.size(), 1u);
  EventLog log;
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, &log);
  EXPECT_EQ(r.stop, StopReason::kWorkspaceEmpty) << r.stop_detail;
  EXPECT_EQ(r.relocations, 1);
  EXPECT_EQ(r.counts.samples, 1);
  EXPECT_EQ(rig.site.collected, 1);
  EXPECT_EQ(r.counts.grasps, 1);  // the relocation decision was not executed as a grasp
  EXPECT_GT(rig.base.error_x_m, 0.02);
  // There and back again.
  EXPECT_GT(r.driven_m, 0.4);
  EXPECT_NEAR(r.driving_s, r.driven_m / rig.base.speed_mps, 1e-6);
  // The decision to relocate, then fresh frames from the new pose, then the grasp decision.
  const auto reloc = std::find_if(log.events.begin(), log.events.end(),
                                  [](const auto& e) { return e.kind == 'd' && e.flag; });
  ASSERT_NE(reloc, log.events.end());
  const auto grasp = std::find_if(reloc + 1, log.events.end(), [](const auto& e) {
    return e.kind == 'd' && e.type == ActionType::kGrasp;
  });
  ASSERT_NE(grasp, log.events.end());
  EXPECT_FALSE(grasp->flag);  // reachable from where it stands now
  const long fresh = std::count_if(reloc + 1, grasp, [&](const auto& e) {
    return e.kind == 'f' && e.camera_x > 0.3;  // the camera moved forward with the base
  });
  EXPECT_GE(fresh, p.pipeline.fresh_frames);
  // Grasped where the stone truly is (a grasp on the stale perception misses it by the drift).
  ASSERT_FALSE(rig.site.grasped_at_W.empty());
  EXPECT_LT((rig.site.grasped_at_W[0] - Eigen::Vector2d(1.25, 0.0)).norm(), 0.01);
}

// A relocation that leaves the same spot out of reach (the base stopped short but said it
// arrived), or a base that cannot get there: the spot is marked unreachable and the base does not
// drive there again (it used to go back and forth until the run's fault limit).
TEST(CollectionFieldTest, ASpotARelocationCannotReachIsMarkedAndNotDrivenToAgain) {
  for (const bool blocked : {false, true}) {
    SCOPED_TRACE(blocked ? "the base stops short and says so" : "the base stops short silently");
    FieldRig rig;
    rig.site.stones = {{{1.25, 0.0}}};
    rig.site.view_half_m = 0.6;
    if (blocked) {
      rig.base.max_x_m = 0.1;
    } else {
      rig.base.shortfall_m = 0.15;
    }
    CollectionParams p = rig.Params(Strip(0.4));
    p.pipeline.allow_push = false;  // then nothing is left to do: the run ends
    const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
    EXPECT_EQ(r.stop, StopReason::kNothingToDo) << r.stop_detail;
    EXPECT_EQ(r.relocations, 1);
    EXPECT_EQ(r.counts.grasps, 0);
    const auto unreachable = std::count_if(r.site.marks.begin(), r.site.marks.end(), [](auto& m) {
      return m.kind == SiteMarkKind::kUnreachable &&
             (m.p_W.head(2) - Eigen::Vector2d(1.25, 0.0)).norm() < 0.05;
    });
    EXPECT_EQ(unreachable, 1);
    EXPECT_NEAR(rig.base.odom.x_m, p.views[0].base.x_m, 1e-9);  // back at the view
  }
}

// A push whose stroke the rod cannot reach from the view (a stone too large to grasp at the far
// edge of the band): the base moves to where it can, pushes, and goes back to the view.
TEST(CollectionFieldTest, APushOutOfTheRodsReachIsDoneAfterABaseMove) {
  FieldRig rig;
  rig.site.stones = {{{1.25, 0.0}, 0.12, 0.03}};  // too wide to grasp
  rig.site.view_half_m = 0.6;
  CollectionParams p = rig.Params(Strip(0.4));
  p.pipeline.max_actions = 1;
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
  EXPECT_EQ(r.stop, StopReason::kActionBudget) << r.stop_detail;
  ASSERT_EQ(r.counts.pushes, 1);
  EXPECT_EQ(r.counts.push_failures, 0);  // done, not out of reach
  EXPECT_EQ(r.relocations, 1);
  EXPECT_GT(r.driven_m, 0.2);
  EXPECT_NEAR(rig.base.odom.x_m, p.views[0].base.x_m, 1e-9);  // back at the view
}

// The stone is gone when the base gets there (taken, rolled off): the view is not called empty
// from the relocated pose, the robot goes back and looks from the view's own.
TEST(CollectionFieldTest, NothingToDoAfterARelocationSendsTheRobotBackToTheViewBeforeItEnds) {
  FieldRig rig;
  rig.site.stones = {{{1.25, 0.0}}};
  rig.site.view_half_m = 0.6;
  rig.base.on_move = [&] {
    if (rig.base.odom.x_m > 0.1) rig.site.stones[0].present = false;
  };
  CollectionParams p = rig.Params(Strip(0.4));
  ASSERT_EQ(p.views.size(), 1u);
  const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
  EXPECT_EQ(r.stop, StopReason::kWorkspaceEmpty) << r.stop_detail;
  EXPECT_EQ(r.relocations, 1);
  EXPECT_EQ(r.scans, 1);  // back to view 0
  EXPECT_EQ(r.counts.actions, 0);
  EXPECT_NEAR(rig.base.odom.x_m, p.views[0].base.x_m, 1e-9);
  EXPECT_NEAR(rig.camera.poses_W.back().x_m, p.views[0].base.x_m, 1e-9);  // the last look
}

TEST(CollectionFieldTest, ABoulderMarkedInOneViewIsRecognisedFromTheNextUnderOdometryDrift) {
  for (const bool drift_aware : {true, false}) {
    SCOPED_TRACE(drift_aware ? "drift-aware tolerance" : "fixed tolerance");
    FieldRig rig;
    rig.site.stones = {{{0.8, 0.2}, 0.25, 0.12, true}};  // seen from both views
    rig.base.drift_per_m = 0.125;                        // 5 cm over the 0.4 m between the views
    CollectionParams p = rig.Params(Strip(0.8));
    ASSERT_EQ(p.views.size(), 2u);
    if (!drift_aware) p.pipeline.site.drift_per_m = 0.0;
    const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
    EXPECT_EQ(r.stop, StopReason::kNothingToDo) << r.stop_detail;
    EXPECT_NEAR(rig.base.error_x_m, 0.05, 1e-9);
    // The boulder is marked once and pushed twice (a push and a border push): its box centre
    // lies in the mark's footprint, so even a fixed 4 cm tolerance recognises it (a stone needs
    // the drift-aware tolerance: PipelineTest's site-mark cases).
    EXPECT_EQ(r.too_heavy, 1);
    EXPECT_EQ(r.counts.pushes, 2);
  }
}

TEST(CollectionFieldTest, ACloserLookComesOnceAndThenTheViewCanBeEmpty) {
  for (const double size : {0.03, 0.02}) {
    SCOPED_TRACE("stone " + std::to_string(size));
    FieldRig rig;
    // 3 x 3 points from the view (too few for a box), 4 x 4 from a closer look for the 3 cm
    // stone; 3 x 3 from either for the 2 cm one.
    rig.site.focal_px = 100.0;
    rig.site.stones = {{{0.8, 0.1}, size, 0.02}};
    CollectionParams p = rig.Params(Strip(0.4));
    ASSERT_EQ(p.views.size(), 1u);
    const CollectionResult r = RunCollection(rig.fake.robot, rig.segmenter, p, nullptr);
    EXPECT_EQ(r.stop, StopReason::kWorkspaceEmpty) << r.stop_detail;
    EXPECT_EQ(r.looks, 1);
    EXPECT_EQ(r.counts.samples, size > 0.025 ? 1 : 0);
    EXPECT_EQ(rig.site.collected, size > 0.025 ? 1 : 0);
    EXPECT_GT(r.driven_m, 0.1);  // it drove closer (and back)
    ASSERT_EQ(std::count_if(r.site.marks.begin(), r.site.marks.end(),
                            [](const SiteMark& m) { return m.kind == SiteMarkKind::kLooked; }),
              1);
    // Without the look, the stone is left and the view called empty at once.
    FieldRig again;
    again.site.focal_px = 100.0;
    again.site.stones = rig.site.stones;
    again.site.stones[0].present = true;
    CollectionParams off = again.Params(Strip(0.4));
    off.pipeline.look.enabled = false;
    const CollectionResult o = RunCollection(again.fake.robot, again.segmenter, off, nullptr);
    EXPECT_EQ(o.stop, StopReason::kWorkspaceEmpty);
    EXPECT_EQ(o.counts.samples, 0);
    EXPECT_EQ(o.looks, 0);
  }
}

TEST(CollectionFieldTest, PlannedViewsBecomeScanViewsWithTheirCoverage) {
  const std::vector<PlannedView> planned = PlanScanViews(Strip(1.6), ScanViewParams{});
  CollectionParams p;
  SetScanViews(planned, &p);
  ASSERT_EQ(p.views.size(), planned.size());
  EXPECT_EQ(p.pipeline.num_views, static_cast<int>(planned.size()));
  ASSERT_EQ(p.pipeline.view_coverage_W.size(), planned.size());
  for (std::size_t i = 0; i < planned.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.views[i].base.y_m, planned[i].base_W.y());
    ASSERT_TRUE(p.views[i].coverage_W.has_value());
    EXPECT_TRUE(p.views[i].coverage_W->isApprox(planned[i].coverage_W));
    EXPECT_TRUE(p.views[i].look_at_W.isApprox(planned[i].look_at_W));
  }
}

// The bed of E1 and E2 (outer 0.43..1.07 x -0.42..0.42): from the front view to the one behind
// the base goes out sideways, along a lane clearance_m beside the bed (turning there) and in;
// moves that do not cross the bed stay straight.
TEST(CollectionFieldTest, AMoveAcrossTheBedGoesRoundItOnTheShorterLane) {
  const Eigen::AlignedBox2d bed(Eigen::Vector2d(0.43, -0.42), Eigen::Vector2d(1.07, 0.42));
  const Pose2d front{0.0, 0.0, 0.0}, back{1.5, 0.0, M_PI};
  const std::vector<Pose2d> route = RouteAround(front, back, bed, 0.5);
  ASSERT_EQ(route.size(), 3u);
  EXPECT_NEAR(route[0].x_m, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(route[0].y_m), 0.92, 1e-12);
  EXPECT_NEAR(route[0].yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(route[1].x_m, 1.5, 1e-12);
  EXPECT_NEAR(route[1].y_m, route[0].y_m, 1e-12);
  EXPECT_NEAR(route[1].yaw_rad, M_PI, 1e-12);
  EXPECT_NEAR(route[2].x_m, 1.5, 1e-12);
  EXPECT_NEAR(route[2].y_m, 0.0, 1e-12);
  // Starting beside the bed's +y half, the +y lane is the shorter one.
  const std::vector<Pose2d> left = RouteAround({0.0, 0.3, 0.0}, {1.5, 0.3, M_PI}, bed, 0.5);
  ASSERT_EQ(left.size(), 3u);
  EXPECT_NEAR(left[0].y_m, 0.92, 1e-12);
  // Along the front strip, or to the bed's side: straight.
  EXPECT_EQ(RouteAround(front, {0.0, 0.4, 0.0}, bed, 0.5).size(), 1u);
  EXPECT_EQ(RouteAround(front, {0.8, -0.92, 0.0}, bed, 0.5).size(), 1u);
  // From inside the box there is no lane: the straight line, as without a box.
  const std::vector<Pose2d> inside = RouteAround({0.7, 0.0, 0.0}, back, bed, 0.5);
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_NEAR(inside[0].x_m, 1.5, 1e-12);
}

TEST(CollectionFieldTest, ACloserLookDrivesTowardTheSpotWithinTheRegionAndItsLimit) {
  CloserLookMoveParams look;
  BasePlacementParams region;  // x up to 0.05
  const Pose2d from{0.0, 0.0, 0.0};
  // The camera at x = 0.1 is 0.7 m from the spot: 0.25 m to go, clamped to the region.
  Pose2d q = CloserLookPose(from, {0.8, 0.0, 0.75}, look, region);
  EXPECT_NEAR(q.x_m, 0.05, 1e-9);
  region.max_x_m = 1.0;
  q = CloserLookPose(from, {0.8, 0.0, 0.75}, look, region);
  EXPECT_NEAR(q.x_m, 0.25, 1e-9);
  q = CloserLookPose(from, {2.0, 0.0, 0.75}, look, region);
  EXPECT_NEAR(q.x_m, look.max_advance_m, 1e-9);
  q = CloserLookPose(from, {0.3, 0.0, 0.75}, look, region);  // close enough already
  EXPECT_NEAR(q.x_m, 0.0, 1e-9);
  look.camera_distance_m = 0.0;
  EXPECT_THROW(CloserLookPose(from, {0.8, 0.0, 0.75}, look, region), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::robot
