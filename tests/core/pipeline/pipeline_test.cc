#include "pushgrasp/core/pipeline/pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace pushgrasp {
namespace {

using ::testing::_;
using ::testing::HasSubstr;
using ::testing::Return;

class MockReachability : public ReachabilityModel {
 public:
  MOCK_METHOD(Reachability, Check, (const Eigen::Isometry3d& X_WG), (const, override));
};

Reachability Reach() {
  Reachability r;
  r.reachable = true;
  r.limit_distance = 0.2;
  return r;
}

struct BoxSpec {
  double x, y;  // centre on the plane z = 0 of W (= C = P here)
  double l, w, h;
};

// A frame holding the given boxes, run through the real S2; X_WC = identity.
struct Frame {
  PointCloud cloud;
  SegmentationResult seg;
  GraspResult grasps;
  Observation obs(int view = 0) const {
    Observation o;
    o.view = view;
    o.segmentation = &seg;
    o.grasps = &grasps;
    return o;
  }
};

Frame MakeFrame(const std::vector<BoxSpec>& boxes) {
  Frame f;
  f.seg.status = SegmentationStatus::kOk;
  f.seg.plane_C.normal = Eigen::Vector3f::UnitZ();
  f.seg.plane_C.d = 0;
  f.seg.X_CP = Eigen::Isometry3f::Identity();
  std::vector<std::vector<std::int32_t>> idx;
  for (const BoxSpec& b : boxes) {
    idx.emplace_back();
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; j <= 20; ++j) {
        idx.back().push_back(static_cast<std::int32_t>(f.cloud.points.size()));
        f.cloud.points.emplace_back(b.x + b.l * (i / 20.0 - 0.5), b.y + b.w * (j / 20.0 - 0.5),
                                    b.h);
      }
    }
  }
  f.cloud.width = static_cast<int>(f.cloud.points.size());
  f.cloud.height = 1;
  for (const auto& ix : idx) AppendSegment(f.cloud, ix, &f.seg);
  GraspWorkspace ws;
  GenerateHypotheses(f.seg, GraspParams{}, &ws, &f.grasps);
  return f;
}

PipelineParams Params() {
  PipelineParams p;
  p.workspace_centre_W = {0.0, 0.0, 0.0};
  return p;
}

void ObserveN(const Frame& f, int n, const PipelineParams& p, PipelineState* s) {
  for (int i = 0; i < n; ++i) Observe(f.obs(), p, s);
}

TEST(PipelineTest, WaitsForFreshFramesThenGraspsAStone) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame stone = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}});
  ObserveN(stone, p.fresh_frames - 1, p, &s);
  EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kObserve);
  Observe(stone.obs(), p, &s);
  const Decision d = Decide(p, reach, &s);
  ASSERT_EQ(d.type, ActionType::kGrasp) << d.reason;
  EXPECT_NEAR(d.grasp.X_FG.translation().x(), 0.2, 1e-3);
  ReportGrasp(d.grasp, GraspReport::kCollected, p, &s);
  EXPECT_EQ(s.counts.samples, 1);
  EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kObserve);  // the buffer was cleared
}

TEST(PipelineTest, AFailedGraspIsNotRepeatedAndTheStoneIsPushedInstead) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame stone = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}});
  ObserveN(stone, p.fresh_frames, p, &s);
  const Decision first = Decide(p, reach, &s);
  ASSERT_EQ(first.type, ActionType::kGrasp);
  ReportGrasp(first.grasp, GraspReport::kFailed, p, &s);
  ObserveN(stone, p.fresh_frames, p, &s);  // the stone did not move
  const Decision second = Decide(p, reach, &s);
  ASSERT_EQ(second.type, ActionType::kPush) << second.reason;  // case 1
  EXPECT_EQ(second.push.kind, PushKind::kMoveObject);
  for (const Candidate& c : second.selection.candidates) {
    EXPECT_EQ(c.status, CandidateStatus::kNearFailed);
  }
  // Without failure memory the same grasp would be tried again.
  PipelineParams forgetful = p;
  forgetful.failure_memory = false;
  PipelineState s2 = MakePipelineState(forgetful);
  ObserveN(stone, p.fresh_frames, forgetful, &s2);
  ReportGrasp(Decide(forgetful, reach, &s2).grasp, GraspReport::kFailed, forgetful, &s2);
  ObserveN(stone, p.fresh_frames, forgetful, &s2);
  EXPECT_EQ(Decide(forgetful, reach, &s2).type, ActionType::kGrasp);
}

// A spot a relocation could not reach: its hypotheses are not chosen again (also without failure
// memory), no grasp is counted, and a done push through it clears the mark.
TEST(PipelineTest, AnUnreachableSpotIsNotChosenAgainUntilAPushMovesIt) {
  for (const bool memory : {true, false}) {
    PipelineParams p = Params();
    p.failure_memory = memory;
    PipelineState s = MakePipelineState(p);
    MockReachability reach;
    EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
    const Frame stone = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}});
    ObserveN(stone, p.fresh_frames, p, &s);
    const Decision first = Decide(p, reach, &s);
    ASSERT_EQ(first.type, ActionType::kGrasp);
    ReportUnreachable(first.grasp, p, &s);
    EXPECT_EQ(s.counts.grasps, 0);
    ASSERT_EQ(s.site.marks.size(), 2u);  // the segment, and the spot
    EXPECT_EQ(ToString(s.site.marks.back().kind), "unreachable");
    ObserveN(stone, p.fresh_frames, p, &s);
    const Decision second = Decide(p, reach, &s);
    ASSERT_EQ(second.type, ActionType::kPush) << second.reason;
    for (const Candidate& c : second.selection.candidates) {
      EXPECT_EQ(c.status, CandidateStatus::kNearFailed);
    }
    ReportPush(second.push, PushReport::kDone, p, &s);
    EXPECT_TRUE(std::none_of(s.site.marks.begin(), s.site.marks.end(), [](const SiteMark& m) {
      return m.kind == SiteMarkKind::kUnreachable;
    }));
    ObserveN(stone, p.fresh_frames, p, &s);
    EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kGrasp);
  }
}

TEST(PipelineTest, ADonePushForgetsTheFailuresAlongItsStrokeOnly) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame two = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}, {-0.2, -0.1, 0.05, 0.04, 0.03}});
  for (int k = 0; k < 2; ++k) {  // both grasps fail
    ObserveN(two, p.fresh_frames, p, &s);
    const Decision g = Decide(p, reach, &s);
    ASSERT_EQ(g.type, ActionType::kGrasp) << g.reason;
    ReportGrasp(g.grasp, GraspReport::kFailed, p, &s);
  }
  ASSERT_EQ(s.failed_W.size(), 2u);
  ObserveN(two, p.fresh_frames, p, &s);
  const Decision push = Decide(p, reach, &s);
  ASSERT_EQ(push.type, ActionType::kPush) << push.reason;
  const bool first = push.push.through_W.x() > 0;
  ReportPush(push.push, PushReport::kTooHeavy, p, &s);  // a failed push forgets nothing
  EXPECT_EQ(s.failed_W.size(), 2u);
  s.border_pending.reset();
  ReportPush(push.push, PushReport::kDone, p, &s);
  ASSERT_EQ(s.failed_W.size(), 1u);  // the other stone's failure is kept
  EXPECT_EQ(s.failed_W[0].x() > 0, !first);
}

// Both ways a push fails (stopped on force, out of the rod's reach) escalate the same way, and the
// border push's reason names the cause.
TEST(PipelineTest, TooLargeSegmentsArePushedThenBorderPushedThenAvoided) {
  for (const PushReport failure : {PushReport::kTooHeavy, PushReport::kUnreachable}) {
    SCOPED_TRACE(failure == PushReport::kTooHeavy ? "too heavy" : "unreachable");
    const PipelineParams p = Params();
    PipelineState s = MakePipelineState(p);
    MockReachability reach;
    EXPECT_CALL(reach, Check(_)).Times(0);
    const Frame boulder = MakeFrame({{0.3, 0.0, 0.25, 0.2, 0.15}});
    ObserveN(boulder, p.fresh_frames, p, &s);
    const Decision split = Decide(p, reach, &s);
    ASSERT_EQ(split.type, ActionType::kPush) << split.reason;
    EXPECT_EQ(split.push.kind, PushKind::kSplit);
    ReportPush(split.push, failure, p, &s);
    ObserveN(boulder, p.fresh_frames, p, &s);
    const Decision border = Decide(p, reach, &s);
    ASSERT_EQ(border.type, ActionType::kPush);
    EXPECT_EQ(border.push.kind, PushKind::kBorder);
    EXPECT_EQ(border.push.segment_id, split.push.segment_id);
    EXPECT_THAT(border.reason,
                HasSubstr(failure == PushReport::kTooHeavy ? "high force" : "out of reach"));
    ReportPush(border.push, failure, p, &s);
    ASSERT_EQ(s.too_heavy_W.size(), 1u);
    ObserveN(boulder, p.fresh_frames, p, &s);
    const Decision after = Decide(p, reach, &s);
    EXPECT_EQ(after.type, ActionType::kStop);
    EXPECT_EQ(after.stop, StopReason::kNothingToDo);
    EXPECT_EQ(s.counts.pushes, 2);
    EXPECT_EQ(s.counts.push_failures, 2);
    EXPECT_EQ(s.counts.border_pushes, 1);
  }
}

// A stone out of reach beyond a boulder marked too heavy: the push toward the centre would drive
// it into the boulder, so it goes round; boxed in by boulders, the run stops saying why.
TEST(PipelineTest, NoPushDrivesAStoneIntoASegmentMarkedTooHeavy) {
  const PipelineParams p = Params();
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reachability{}));  // nothing reachable
  const BoxSpec boulder = {0.3, 0.0, 0.25, 0.2, 0.15};
  const BoxSpec stone = {0.5, 0.0, 0.05, 0.04, 0.03};
  {
    PipelineState s = MakePipelineState(p);
    s.too_heavy_W.push_back({boulder.x, boulder.y, boulder.h / 2});
    ObserveN(MakeFrame({boulder, stone}), p.fresh_frames, p, &s);
    const Decision d = Decide(p, reach, &s);
    ASSERT_EQ(d.type, ActionType::kPush) << d.reason;
    EXPECT_FALSE(d.push.blocked);
    const auto of = [&](double x) {
      return std::find_if(s.targets.begin(), s.targets.end(), [&](const PushTarget& t) {
        return std::abs(t.box.footprint.center.x() - x) < 0.01;
      });
    };
    ASSERT_NE(of(stone.x), s.targets.end());
    ASSERT_NE(of(boulder.x), s.targets.end());
    EXPECT_EQ(d.push.segment_id, of(stone.x)->segment_id);
    EXPECT_TRUE(CorridorClear(*of(stone.x), d.push, *of(boulder.x), 0.0));
    // Straight toward the centre (-x) it would have hit the boulder.
    PushPlan straight = d.push;
    straight.start_W.x() = stone.x + 0.1;
    straight.start_W.y() = 0;
    straight.end_W = straight.start_W - Eigen::Vector3d(0.3, 0, 0);
    straight.through_W = {stone.x, 0, straight.start_W.z()};
    EXPECT_FALSE(CorridorClear(*of(stone.x), straight, *of(boulder.x), 0.0));
  }
  {
    PipelineState s = MakePipelineState(p);
    std::vector<BoxSpec> boxes = {stone};
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(0.37, 0), Eigen::Vector2d(0.63, 0),
                                     Eigen::Vector2d(0.5, 0.13), Eigen::Vector2d(0.5, -0.13)}) {
      boxes.push_back({c.x(), c.y(), 0.2, 0.2, 0.15});
      s.too_heavy_W.push_back({c.x(), c.y(), 0.075});
    }
    ObserveN(MakeFrame(boxes), p.fresh_frames, p, &s);
    const Decision d = Decide(p, reach, &s);
    EXPECT_EQ(d.type, ActionType::kStop);
    EXPECT_EQ(d.stop, StopReason::kNothingToDo);
    EXPECT_THAT(d.reason, HasSubstr("marked too heavy"));
  }
}

// The same stone beyond a boulder not yet marked (too large to grasp): a push toward the centre
// keeps clear of it too, unless avoid_large_segments is off.
TEST(PipelineTest, APushedStoneKeepsClearOfSegmentsTooLargeToGrasp) {
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reachability{}));  // nothing reachable
  const Frame frame = MakeFrame({{0.3, 0.0, 0.25, 0.2, 0.15}, {0.5, 0.0, 0.05, 0.04, 0.03}});
  for (const bool avoid : {true, false}) {
    SCOPED_TRACE(avoid ? "avoiding" : "not avoiding");
    PipelineParams p = Params();
    p.avoid_large_segments = avoid;
    PipelineState s = MakePipelineState(p);
    ObserveN(frame, p.fresh_frames, p, &s);
    const Decision d = Decide(p, reach, &s);
    ASSERT_EQ(d.type, ActionType::kPush) << d.reason;
    ASSERT_EQ(d.push.kind, PushKind::kMoveObject) << d.reason;
    const auto stone = std::find_if(s.targets.begin(), s.targets.end(), [](const PushTarget& t) {
      return t.box.footprint.center.x() > 0.45f;
    });
    const auto boulder = std::find_if(s.targets.begin(), s.targets.end(), [](const PushTarget& t) {
      return t.box.footprint.center.x() < 0.35f;
    });
    ASSERT_NE(stone, s.targets.end());
    ASSERT_NE(boulder, s.targets.end());
    EXPECT_EQ(CorridorClear(*stone, d.push, *boulder, 0.0), avoid);
  }
}

TEST(PipelineTest, WithoutBorderPushAForceAbortMarksTheSegmentAtOnce) {
  PipelineParams p = Params();
  p.border_push = false;
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  const Frame boulder = MakeFrame({{0.3, 0.0, 0.25, 0.2, 0.15}});
  ObserveN(boulder, p.fresh_frames, p, &s);
  const Decision split = Decide(p, reach, &s);
  ReportPush(split.push, PushReport::kTooHeavy, p, &s);
  EXPECT_EQ(s.too_heavy_W.size(), 1u);
  EXPECT_FALSE(s.border_pending);
}

TEST(PipelineTest, EmptyViewsAreScannedThenTheRunStops) {
  PipelineParams p = Params();
  p.num_views = 3;
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  const Frame empty = MakeFrame({});
  for (int view = 1; view < 3; ++view) {
    for (int i = 0; i < p.fresh_frames; ++i) Observe(empty.obs(view - 1), p, &s);
    const Decision d = Decide(p, reach, &s);
    ASSERT_EQ(d.type, ActionType::kScan);
    EXPECT_EQ(d.next_view, view);
    ReportScan(d.next_view, &s);
  }
  for (int i = 0; i < p.fresh_frames; ++i) Observe(empty.obs(2), p, &s);
  const Decision d = Decide(p, reach, &s);
  EXPECT_EQ(d.type, ActionType::kStop);
  EXPECT_EQ(d.stop, StopReason::kWorkspaceEmpty);
}

TEST(PipelineTest, FramesWithoutAPlaneAreNotFreshFramesAndNeverMakeAViewEmpty) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  for (const SegmentationStatus status :
       {SegmentationStatus::kNoValidPoints, SegmentationStatus::kNoPlane}) {
    Frame blind = MakeFrame({});
    blind.seg.status = status;
    ObserveN(blind, 3 * p.fresh_frames, p, &s);
    EXPECT_EQ(s.fresh_frames, 0);
    EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kObserve);
  }
  // Usable frames still count, and a stone among blind frames is grasped.
  const Frame stone = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}});
  ObserveN(stone, p.fresh_frames, p, &s);
  EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kGrasp);
}

TEST(PipelineTest, StopsAtTheTargetAndAtTheActionBudget) {
  PipelineParams p = Params();
  p.target_samples = 1;
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame stone = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}});
  ObserveN(stone, p.fresh_frames, p, &s);
  ReportGrasp(Decide(p, reach, &s).grasp, GraspReport::kCollected, p, &s);
  EXPECT_EQ(Decide(p, reach, &s).stop, StopReason::kTargetReached);

  PipelineParams q = Params();
  q.max_actions = 2;
  PipelineState t = MakePipelineState(q);
  for (int i = 0; i < 2; ++i) {
    ObserveN(stone, q.fresh_frames, q, &t);
    const Decision d = Decide(q, reach, &t);
    ASSERT_EQ(d.type, ActionType::kGrasp);
    ReportGrasp(d.grasp, GraspReport::kCollected, q, &t);
  }
  ObserveN(stone, q.fresh_frames, q, &t);
  EXPECT_EQ(Decide(q, reach, &t).stop, StopReason::kActionBudget);
}

TEST(PipelineTest, AStoneTheFilterNeverConfirmedIsPushedNotLeftBehind) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).Times(0);  // theta' is empty: nothing to check
  // Seen in the newest frames only, fewer than l_min of the last kappa.
  ASSERT_LT(p.min_segment_frames, p.filter.l_min);
  ObserveN(MakeFrame({}), p.fresh_frames - p.min_segment_frames, p, &s);
  ObserveN(MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}}), p.min_segment_frames, p, &s);
  const Decision d = Decide(p, reach, &s);
  ASSERT_EQ(d.type, ActionType::kPush) << d.reason;
  EXPECT_EQ(d.push.kind, PushKind::kMoveObject);
  EXPECT_NEAR(d.push.through_W.x(), 0.2, 1e-3);
  EXPECT_NEAR(d.push.through_W.y(), 0.1, 1e-3);
  // Without pushing, the run ends beside it.
  PipelineParams no_push = p;
  no_push.allow_push = false;
  PipelineState s2 = MakePipelineState(no_push);
  ObserveN(MakeFrame({}), p.fresh_frames - p.min_segment_frames, no_push, &s2);
  ObserveN(MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}}), p.min_segment_frames, no_push, &s2);
  EXPECT_EQ(Decide(no_push, reach, &s2).stop, StopReason::kNothingToDo);
}

TEST(PipelineTest, ASegmentCountsWhenSeenInEnoughFramesNotOnlyInTheNewest) {
  const PipelineParams p = Params();
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).Times(0);
  const Frame stone = MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}});
  const Frame ghost = MakeFrame({{-0.1, 0.0, 0.03, 0.03, 0.02}});     // noise of one frame
  const Frame fragment = MakeFrame({{0.3, 0.0, 0.02, 0.005, 0.02}});  // too small: noise
  const Frame empty = MakeFrame({});
  // A low stone's segment drops out of most frames, the newest among them.
  PipelineState s = MakePipelineState(p);
  ObserveN(stone, p.min_segment_frames, p, &s);
  ObserveN(empty, p.fresh_frames - p.min_segment_frames, p, &s);
  const Decision d = Decide(p, reach, &s);
  ASSERT_EQ(d.type, ActionType::kPush) << d.reason;
  EXPECT_NEAR(d.push.through_W.x(), 0.2, 1e-3);
  // After the action only the new frames count: a graspable-sized segment of one frame and a
  // too-small one of every frame leave the view empty.
  ReportPush(d.push, PushReport::kDone, p, &s);
  Observe(ghost.obs(), p, &s);
  ObserveN(fragment, p.fresh_frames - 1, p, &s);
  const Decision stop = Decide(p, reach, &s);
  EXPECT_EQ(stop.stop, StopReason::kWorkspaceEmpty) << stop.reason;
  EXPECT_TRUE(s.targets.empty());
  // Seen in one frame fewer than min_segment_frames, the stone is noise too.
  PipelineState t = MakePipelineState(p);
  ObserveN(stone, p.min_segment_frames - 1, p, &t);
  ObserveN(empty, p.fresh_frames - p.min_segment_frames + 1, p, &t);
  EXPECT_EQ(Decide(p, reach, &t).stop, StopReason::kWorkspaceEmpty);
  // The frames counted are those since the last action, whatever the filter's own window.
  PipelineParams one_frame_filter = p;
  one_frame_filter.filter.kappa = 1;
  one_frame_filter.filter.l_min = 1;
  PipelineState u = MakePipelineState(one_frame_filter);
  ObserveN(stone, p.min_segment_frames, one_frame_filter, &u);
  ObserveN(empty, p.fresh_frames - p.min_segment_frames, one_frame_filter, &u);
  EXPECT_EQ(Decide(one_frame_filter, reach, &u).type, ActionType::kPush);
}

TEST(PipelineTest, ATooSmallFragmentDoesNotHideTheStoneTheHypothesesBelongTo) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reachability{}));  // unreachable: case 1
  ObserveN(MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}}), p.fresh_frames - 1, p, &s);
  // The newest frame sees the stone 3 cm on, and a noise fragment where it was.
  const Frame moved = MakeFrame({{0.23, 0.1, 0.05, 0.04, 0.03}, {0.2, 0.1, 0.01, 0.01, 0.005}});
  ASSERT_EQ(moved.grasps.boxes.size(), 2u);
  ASSERT_EQ(moved.grasps.boxes[1].verdict, BoxVerdict::kTooSmall);
  Observe(moved.obs(), p, &s);
  const Decision d = Decide(p, reach, &s);
  ASSERT_EQ(d.type, ActionType::kPush) << d.reason;
  EXPECT_EQ(d.push.kind, PushKind::kMoveObject);
  EXPECT_NEAR(d.push.through_W.x(), 0.23, 1e-3);
  EXPECT_FALSE(d.selection.candidates.empty());
}

TEST(PipelineTest, AStopKeepsTheSelectionItCameFrom) {
  PipelineParams p = Params();
  p.allow_push = false;
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reachability{}));
  ObserveN(MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}}), p.fresh_frames, p, &s);
  const Decision d = Decide(p, reach, &s);
  ASSERT_EQ(d.stop, StopReason::kNothingToDo) << d.reason;
  ASSERT_FALSE(d.selection.candidates.empty());  // logged as theta'
  for (const Candidate& c : d.selection.candidates) {
    EXPECT_EQ(c.status, CandidateStatus::kUnreachable);
  }
}

TEST(PipelineTest, NoPushingLeavesAPileAlone) {
  PipelineParams p = Params();
  p.allow_push = false;
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  ObserveN(MakeFrame({{0.3, 0.0, 0.25, 0.2, 0.05}}), p.fresh_frames, p, &s);
  const Decision d = Decide(p, reach, &s);
  EXPECT_EQ(d.type, ActionType::kStop);
  EXPECT_EQ(d.stop, StopReason::kNothingToDo);
}

TEST(PipelineTest, SameSeedSameDecisions) {
  const PipelineParams p = Params();
  MockReachability reach;
  const Frame pile = MakeFrame({{0.3, 0.0, 0.25, 0.2, 0.05}, {-0.2, 0.1, 0.2, 0.18, 0.06}});
  std::vector<Eigen::Vector3d> starts;
  for (int run = 0; run < 2; ++run) {
    PipelineState s = MakePipelineState(p);
    ObserveN(pile, p.fresh_frames, p, &s);
    starts.push_back(Decide(p, reach, &s).push.start_W);
  }
  EXPECT_EQ(starts[0], starts[1]);
}

TEST(PipelineTest, ObserveRejectsMissingResults) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  EXPECT_THROW(Observe(Observation{}, p, &s), std::invalid_argument);
  PipelineParams bad = p;
  bad.fresh_frames = 0;
  EXPECT_THROW(MakePipelineState(bad), std::invalid_argument);
  // The field is named.
  const auto message = [&](const PipelineParams& q) {
    try {
      q.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  bad = p;
  bad.min_segment_frames = p.fresh_frames + 1;
  EXPECT_THAT(message(bad), HasSubstr("min_segment_frames"));
  bad = p;
  bad.push_area_W = Eigen::AlignedBox2d(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1));
  EXPECT_THAT(message(bad), HasSubstr("push_area_W"));
  bad = p;
  bad.num_views = 2;
  bad.view_coverage_W = {Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1))};
  EXPECT_THAT(message(bad), HasSubstr("view_coverage_W"));
  bad = p;
  bad.site.max_match_m = 0.01;
  EXPECT_THAT(message(bad), HasSubstr("site.max_match_m"));
  bad = p;
  bad.look.min_frames = 0;
  EXPECT_THAT(message(bad), HasSubstr("look.min_frames"));
  bad = p;
  bad.action_reach_m = -1;
  EXPECT_THAT(message(bad), HasSubstr("action_reach_m"));
}

// Views along x, 1 m each, sharing 0.2 m with the next.
PipelineParams ViewParams(int views) {
  PipelineParams p = Params();
  p.num_views = views;
  for (int v = 0; v < views; ++v) {
    p.view_coverage_W.emplace_back(Eigen::Vector2d(0.8 * v, -0.5),
                                   Eigen::Vector2d(0.8 * v + 1.0, 0.5));
  }
  return p;
}

void ObserveInView(const Frame& f, int view, const PipelineParams& p, PipelineState* s,
                   const Eigen::Vector3d& shift_W = Eigen::Vector3d::Zero()) {
  Observation o = f.obs(view);
  o.X_WC.translation() = shift_W;  // where odometry puts the camera
  for (int i = 0; i < p.fresh_frames; ++i) Observe(o, p, s);
}

// Marks the segment of `boulder` too heavy the way the loop does: a split push and a border push
// stopped on force.
void MarkTooHeavyByPushing(const Frame& boulder, int view, const PipelineParams& p,
                           const ReachabilityModel& reach, PipelineState* s) {
  for (int k = 0; k < 2; ++k) {
    ObserveInView(boulder, view, p, s);
    const Decision d = Decide(p, reach, s);
    ASSERT_EQ(d.type, ActionType::kPush) << d.reason;
    ReportPush(d.push, PushReport::kTooHeavy, p, s);
  }
  ASSERT_EQ(s->too_heavy_W.size(), 1u);
}

TEST(PipelineTest, ATooHeavySegmentInOneViewDoesNotEndTheRunWhileOtherViewsRemain) {
  const PipelineParams p = ViewParams(2);
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame boulder = MakeFrame({{0.3, 0.0, 0.25, 0.2, 0.15}});
  MarkTooHeavyByPushing(boulder, 0, p, reach, &s);
  ObserveInView(boulder, 0, p, &s);
  const Decision scan = Decide(p, reach, &s);
  ASSERT_EQ(scan.type, ActionType::kScan) << scan.reason;  // not kNothingToDo
  EXPECT_EQ(scan.next_view, 1);
  EXPECT_EQ(s.view_status[0], ViewStatus::kBlocked);
  ReportScan(1, &s);
  ObserveInView(MakeFrame({{1.5, 0.1, 0.05, 0.04, 0.03}}), 1, p, &s);
  const Decision grasp = Decide(p, reach, &s);
  ASSERT_EQ(grasp.type, ActionType::kGrasp) << grasp.reason;
  EXPECT_NEAR(grasp.grasp.X_FG.translation().x(), 1.5, 1e-3);
  ReportGrasp(grasp.grasp, GraspReport::kCollected, p, &s);
  // The grasp 1.2 m from view 0 did not change it: the run ends once view 1 is empty, saying
  // that a segment is left.
  EXPECT_EQ(s.view_status[0], ViewStatus::kBlocked);
  ObserveInView(MakeFrame({}), 1, p, &s);
  const Decision stop = Decide(p, reach, &s);
  EXPECT_EQ(stop.type, ActionType::kStop);
  EXPECT_EQ(stop.stop, StopReason::kNothingToDo) << stop.reason;
  EXPECT_EQ(s.counts.samples, 1);
}

TEST(PipelineTest, TheRunEndsOnlyWhenEveryViewIsEmptyAndAnActionReopensTheViewsItTouched) {
  for (const bool with_coverage : {true, false}) {
    SCOPED_TRACE(with_coverage ? "with coverage" : "without coverage");
    PipelineParams p = ViewParams(3);
    if (!with_coverage) p.view_coverage_W.clear();
    PipelineState s = MakePipelineState(p);
    MockReachability reach;
    EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
    const Frame empty = MakeFrame({});
    for (int view = 0; view < 2; ++view) {
      ObserveInView(empty, view, p, &s);
      const Decision d = Decide(p, reach, &s);
      ASSERT_EQ(d.type, ActionType::kScan) << d.reason;
      ASSERT_EQ(d.next_view, view + 1);
      ReportScan(d.next_view, &s);
    }
    // A stone where views 1 and 2 overlap.
    ObserveInView(MakeFrame({{1.7, 0.0, 0.05, 0.04, 0.03}}), 2, p, &s);
    const Decision grasp = Decide(p, reach, &s);
    ASSERT_EQ(grasp.type, ActionType::kGrasp) << grasp.reason;
    ReportGrasp(grasp.grasp, GraspReport::kCollected, p, &s);
    EXPECT_EQ(s.view_status[1], ViewStatus::kUnseen);
    EXPECT_EQ(s.view_status[0], with_coverage ? ViewStatus::kEmpty : ViewStatus::kUnseen);
    ObserveInView(empty, 2, p, &s);
    const Decision back = Decide(p, reach, &s);
    ASSERT_EQ(back.type, ActionType::kScan) << back.reason;
    // With coverage, view 0 has nothing new: the scan goes back to view 1 only.
    EXPECT_EQ(back.next_view, with_coverage ? 1 : 0);
    int decisions = 0;
    Decision d = back;
    while (d.type == ActionType::kScan) {
      ReportScan(d.next_view, &s);
      ObserveInView(empty, d.next_view, p, &s);
      d = Decide(p, reach, &s);
      ++decisions;
      ASSERT_LE(decisions, 3);
    }
    EXPECT_EQ(decisions, with_coverage ? 1 : 2);
    EXPECT_EQ(d.stop, StopReason::kWorkspaceEmpty) << d.reason;
    for (const ViewStatus v : s.view_status) EXPECT_EQ(v, ViewStatus::kEmpty);
  }
}

// One part of the workspace, seen from the front (view 0) and on demand from behind (view 1).
PipelineParams FrontAndBack() {
  PipelineParams p = Params();
  p.num_views = 2;
  const Eigen::AlignedBox2d bed(Eigen::Vector2d(0.0, -0.5), Eigen::Vector2d(1.0, 0.5));
  p.view_coverage_W = {bed, bed};
  p.other_side_view = {1, -1};
  return p;
}

// The far case of E2: from the front only the boulder shows. Nothing can be done there, so the
// scan goes behind it, where the stone is grasped; back at the front the boulder alone is left,
// and the run stops there without driving behind again. An empty front never goes behind.
TEST(PipelineTest, ABoulderWithNothingElseToDoSendsTheScanToTheOtherSideOnce) {
  const PipelineParams p = FrontAndBack();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame boulder = MakeFrame({{0.5, 0.0, 0.25, 0.2, 0.15}});
  MarkTooHeavyByPushing(boulder, 0, p, reach, &s);
  ObserveInView(boulder, 0, p, &s);
  const Decision behind = Decide(p, reach, &s);
  ASSERT_EQ(behind.type, ActionType::kScan) << behind.reason;
  EXPECT_EQ(behind.next_view, 1);
  EXPECT_THAT(behind.reason, HasSubstr("other side"));
  ReportScan(1, &s);
  const Frame both = MakeFrame({{0.5, 0.0, 0.25, 0.2, 0.15}, {0.7, 0.0, 0.05, 0.04, 0.03}});
  ObserveInView(both, 1, p, &s);
  const Decision grasp = Decide(p, reach, &s);
  ASSERT_EQ(grasp.type, ActionType::kGrasp) << grasp.reason;
  EXPECT_NEAR(grasp.grasp.X_FG.translation().x(), 0.7, 1e-3);
  ReportGrasp(grasp.grasp, GraspReport::kCollected, p, &s);
  ObserveInView(boulder, 1, p, &s);
  const Decision front = Decide(p, reach, &s);
  ASSERT_EQ(front.type, ActionType::kScan) << front.reason;
  EXPECT_EQ(front.next_view, 0);
  ReportScan(0, &s);
  ObserveInView(boulder, 0, p, &s);
  const Decision stop = Decide(p, reach, &s);
  EXPECT_EQ(stop.type, ActionType::kStop) << stop.reason;
  EXPECT_EQ(stop.stop, StopReason::kNothingToDo);

  // Without a boulder an empty front is the whole workspace empty: the view behind is on demand.
  PipelineState e = MakePipelineState(p);
  ObserveInView(MakeFrame({}), 0, p, &e);
  const Decision empty = Decide(p, reach, &e);
  EXPECT_EQ(empty.type, ActionType::kStop) << empty.reason;
  EXPECT_EQ(empty.stop, StopReason::kWorkspaceEmpty);

  PipelineParams bad = p;
  bad.other_side_view = {1};
  EXPECT_THROW(MakePipelineState(bad), std::invalid_argument);
  bad.other_side_view = {0, -1};
  EXPECT_THROW(MakePipelineState(bad), std::invalid_argument);
  bad.other_side_view = {2, -1};
  EXPECT_THROW(MakePipelineState(bad), std::invalid_argument);
}

TEST(PipelineTest, SiteMarksMatchWithinAToleranceThatGrowsWithTheDistanceDriven) {
  SiteMemoryParams p;
  SiteMemory m;
  NoteMark(&m, SiteMarkKind::kTooHeavy, {1.0, 0.0, 0.0}, 0, p);
  EXPECT_DOUBLE_EQ(MatchTolerance(m.marks[0], 0.0, p), p.match_m);
  EXPECT_EQ(FindMark(m, SiteMarkKind::kTooHeavy, {1.0 + 0.9 * p.match_m, 0, 0}, p), &m.marks[0]);
  EXPECT_EQ(FindMark(m, SiteMarkKind::kTooHeavy, {1.0 + 1.1 * p.match_m, 0, 0}, p), nullptr);
  EXPECT_EQ(FindMark(m, SiteMarkKind::kCollected, {1.0, 0, 0}, p), nullptr);  // another kind
  m.odometer_m = 1.0;  // 1 m driven: the simulated odometry's 3 sigma is 0.046 m on top
  const double tol = p.match_m + p.drift_per_m;
  EXPECT_DOUBLE_EQ(MatchTolerance(m.marks[0], 1.0, p), tol);
  EXPECT_NE(FindMark(m, SiteMarkKind::kTooHeavy, {1.0, 0.95 * tol, 0}, p), nullptr);
  EXPECT_EQ(FindMark(m, SiteMarkKind::kTooHeavy, {1.0, 1.05 * tol, 0}, p), nullptr);
  m.odometer_m = 50.0;  // capped: neighbouring stones stay apart
  EXPECT_DOUBLE_EQ(MatchTolerance(m.marks[0], 50.0, p), p.max_match_m);
  EXPECT_EQ(FindMark(m, SiteMarkKind::kTooHeavy, {1.0 + 1.05 * p.max_match_m, 0, 0}, p), nullptr);
  // Noting it again refreshes the mark (position and odometer) instead of adding one.
  NoteMark(&m, SiteMarkKind::kTooHeavy, {1.1, 0.0, 0.0}, 3, p);
  ASSERT_EQ(m.marks.size(), 1u);
  EXPECT_DOUBLE_EQ(m.marks[0].odometer_m, 50.0);
  EXPECT_EQ(m.marks[0].view, 3);
  EXPECT_DOUBLE_EQ(MatchTolerance(m.marks[0], 50.0, p), p.match_m);
}

// A boulder (25 x 20 cm) marked too heavy from view 0, seen from view 1 with its box centre 6.3 cm
// away (another side of it, or odometry drift): beyond heavy_match_m (4 cm), but each centre lies
// in the other's footprint, so it stays marked. 15 cm away the footprints miss each other's centre
// by 2.5 cm: marked after a 1 m drive (the tolerance's drift part grows the footprints by 4.6 cm),
// not without one.
TEST(PipelineTest, ATooHeavyBoulderStaysMarkedWhenSeenFromAnotherViewUnderOdometryDrift) {
  const PipelineParams p = ViewParams(2);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame boulder = MakeFrame({{0.9, 0.0, 0.25, 0.2, 0.15}});  // in both views
  struct Case {
    Eigen::Vector3d shift_W;
    double driven_m;
    bool marked;
  };
  for (const Case& c : {Case{{0.06, -0.02, 0.0}, 0.0, true}, Case{{0.06, -0.02, 0.0}, 1.0, true},
                        Case{{0.15, 0.0, 0.0}, 1.0, true}, Case{{0.15, 0.0, 0.0}, 0.0, false}}) {
    SCOPED_TRACE("shift " + std::to_string(c.shift_W.norm()) + ", driven " +
                 std::to_string(c.driven_m));
    PipelineState s = MakePipelineState(p);
    MarkTooHeavyByPushing(boulder, 0, p, reach, &s);
    ASSERT_TRUE(s.site.marks.back().footprint_W.has_value());
    ObserveInView(boulder, 0, p, &s);
    ASSERT_EQ(Decide(p, reach, &s).type, ActionType::kScan);
    ReportDrive(c.driven_m, &s);
    ReportScan(1, &s);
    EXPECT_DOUBLE_EQ(s.site.odometer_m, c.driven_m);
    ObserveInView(boulder, 1, p, &s, c.shift_W);
    const Decision d = Decide(p, reach, &s);
    if (c.marked) {
      EXPECT_EQ(d.type, ActionType::kStop) << d.reason;  // recognised: nothing to push
      EXPECT_EQ(d.stop, StopReason::kNothingToDo);
    } else {
      EXPECT_EQ(d.type, ActionType::kPush) << d.reason;  // another segment
    }
  }
}

// The footprint match is for segments too large to grasp: a stone lying where a marked segment's
// footprint was (it was merged with the boulder when that was marked) is pushed after its grasp
// failed, not left as too heavy.
TEST(PipelineTest, AStoneInsideAMarkedFootprintIsNotTooHeavy) {
  const PipelineParams p = ViewParams(2);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  PipelineState s = MakePipelineState(p);
  MarkTooHeavyByPushing(MakeFrame({{0.9, 0.0, 0.25, 0.2, 0.15}}), 0, p, reach, &s);
  const Frame stone = MakeFrame({{0.98, 0.05, 0.05, 0.04, 0.03}});  // 9.4 cm from the mark
  ObserveInView(stone, 0, p, &s);
  const Decision grasp = Decide(p, reach, &s);
  ASSERT_EQ(grasp.type, ActionType::kGrasp) << grasp.reason;
  ReportGrasp(grasp.grasp, GraspReport::kFailed, p, &s);
  ObserveInView(stone, 0, p, &s);
  const Decision push = Decide(p, reach, &s);
  EXPECT_EQ(push.type, ActionType::kPush) << push.reason;
}

TEST(PipelineTest, AFloorRectContainsWhatLiesInItsRotatedSides) {
  const FloorRect r{{1.0, 2.0}, M_PI / 2, {0.1, 0.05}};  // length along y
  EXPECT_TRUE(r.Contains({1.0, 2.09}));
  EXPECT_FALSE(r.Contains({1.09, 2.0}));
  EXPECT_TRUE(r.Contains({1.09, 2.0}, 0.05));
  EXPECT_TRUE(r.Contains({1.04, 1.91}));
  EXPECT_FALSE(r.Contains({1.0, 2.11}));
}

TEST(PipelineTest, AViewIsNotCalledEmptyFromWhereARelocationLeftTheBase) {
  const PipelineParams p = ViewParams(2);
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  ReportRelocation(&s);
  ObserveInView(MakeFrame({}), 0, p, &s);
  const Decision back = Decide(p, reach, &s);
  ASSERT_EQ(back.type, ActionType::kScan) << back.reason;
  EXPECT_EQ(back.next_view, 0);
  EXPECT_EQ(s.view_status[0], ViewStatus::kUnseen);
  ReportScan(0, &s);
  ObserveInView(MakeFrame({}), 0, p, &s);
  const Decision next = Decide(p, reach, &s);
  ASSERT_EQ(next.type, ActionType::kScan);
  EXPECT_EQ(next.next_view, 1);
  EXPECT_EQ(s.view_status[0], ViewStatus::kEmpty);
}

TEST(PipelineTest, ADriveMakesTheFramesStaleAndBadDistancesAreRejected) {
  const PipelineParams p = Params();
  PipelineState s = MakePipelineState(p);
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  ObserveN(MakeFrame({{0.2, 0.1, 0.05, 0.04, 0.03}}), p.fresh_frames, p, &s);
  ReportDrive(0.5, &s);
  EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kObserve);
  EXPECT_DOUBLE_EQ(s.site.odometer_m, 0.5);
  EXPECT_THROW(ReportDrive(-0.1, &s), std::invalid_argument);
  EXPECT_THROW(ReportDrive(std::nan(""), &s), std::invalid_argument);
}

TEST(PipelineTest, ACloserLookComesOnceAtASpotTooSmallToConfirmThenTheViewIsEmpty) {
  const PipelineParams p = Params();
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Return(Reach()));
  const Frame low = MakeFrame({{0.4, 0.1, 0.03, 0.03, 0.008}});  // lower than min_height_m
  ASSERT_EQ(low.grasps.boxes.at(0).verdict, BoxVerdict::kTooSmall);
  {
    PipelineState s = MakePipelineState(p);
    ObserveN(low, p.fresh_frames, p, &s);
    const Decision look = Decide(p, reach, &s);
    ASSERT_EQ(look.type, ActionType::kLook) << look.reason;
    EXPECT_NEAR(look.look_at_W.x(), 0.4, 0.005);
    EXPECT_NEAR(look.look_at_W.y(), 0.1, 0.005);
    ReportLook(look.look_at_W, p, &s);
    EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kObserve);  // fresh frames from there
    ObserveN(low, p.fresh_frames, p, &s);
    const Decision stop = Decide(p, reach, &s);
    EXPECT_EQ(stop.stop, StopReason::kWorkspaceEmpty) << stop.reason;  // one look per spot
  }
  {
    // From closer, the stone shows whole and is grasped.
    PipelineState s = MakePipelineState(p);
    ObserveN(low, p.fresh_frames, p, &s);
    const Decision look = Decide(p, reach, &s);
    ASSERT_EQ(look.type, ActionType::kLook);
    ReportLook(look.look_at_W, p, &s);
    ObserveN(MakeFrame({{0.4, 0.1, 0.03, 0.03, 0.02}}), p.fresh_frames, p, &s);
    EXPECT_EQ(Decide(p, reach, &s).type, ActionType::kGrasp);
  }
  {
    // Bounded per view; off when disabled.
    PipelineParams one = p;
    one.look.max_per_view = 1;
    PipelineState s = MakePipelineState(one);
    const Frame two = MakeFrame({{0.4, 0.1, 0.03, 0.03, 0.008}, {-0.4, 0.1, 0.03, 0.03, 0.008}});
    ObserveN(two, p.fresh_frames, one, &s);
    const Decision look = Decide(one, reach, &s);
    ASSERT_EQ(look.type, ActionType::kLook);
    ReportLook(look.look_at_W, one, &s);
    ObserveN(two, p.fresh_frames, one, &s);
    EXPECT_EQ(Decide(one, reach, &s).stop, StopReason::kWorkspaceEmpty);
    PipelineParams off = p;
    off.look.enabled = false;
    PipelineState t = MakePipelineState(off);
    ObserveN(low, p.fresh_frames, off, &t);
    EXPECT_EQ(Decide(off, reach, &t).stop, StopReason::kWorkspaceEmpty);
  }
  {
    // A sliver of gravel relief gets no look, nor does a spot seen in one frame only.
    PipelineState s = MakePipelineState(p);
    Observe(low.obs(), p, &s);
    ObserveN(MakeFrame({{0.3, 0.0, 0.02, 0.005, 0.02}}), p.fresh_frames - 1, p, &s);
    EXPECT_EQ(Decide(p, reach, &s).stop, StopReason::kWorkspaceEmpty);
  }
}

}  // namespace
}  // namespace pushgrasp
