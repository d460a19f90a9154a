#include "pushgrasp/core/push/push.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace pushgrasp {
namespace {

// A 6 x 4 cm box centred at (0.5, 0.2) on the plane z = 0.75 of W, long axis along x.
PushTarget Target() {
  PushTarget t;
  t.segment_id = 3;
  t.X_WP.translation() = Eigen::Vector3d(0, 0, 0.75);
  t.box.footprint.center = {0.5f, 0.2f};
  t.box.footprint.length = 0.06f;
  t.box.footprint.width = 0.04f;
  t.box.height = 0.03f;
  for (int i = 0; i < 20; ++i) t.footprint_P.emplace_back(0.48f + 0.002f * i, 0.19f + 0.001f * i);
  return t;
}

const Eigen::Vector3d kCentre(0.5, 0.0, 0.75);  // straight along -y from the box

TEST(PlanPushTest, MoveObjectPushesThroughTheCentreTowardTheWorkspaceCentre) {
  Rng rng(1);
  const PushPlannerParams p;
  const PushPlan plan = PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng);
  EXPECT_EQ(plan.segment_id, 3);
  EXPECT_NEAR((plan.through_W - Eigen::Vector3d(0.5, 0.2, 0.75 + p.tip_height_m)).norm(), 0, 1e-6);
  const Eigen::Vector3d dir = (plan.end_W - plan.start_W).normalized();
  EXPECT_NEAR(dir.dot(Eigen::Vector3d(0, -1, 0)), 1.0, 1e-6);
  // Starts outside the footprint (half width 2 cm) by the approach distance, ends beyond.
  EXPECT_NEAR(plan.start_W.y(), 0.2 + 0.02 + p.approach_m, 1e-6);
  EXPECT_NEAR(plan.end_W.y(), 0.2 - p.push_length_m, 1e-6);
  EXPECT_NEAR(plan.start_W.z(), 0.75 + p.tip_height_m, 1e-9);
  EXPECT_NEAR(plan.end_W.z(), 0.75 + p.tip_height_m, 1e-9);
}

// A 20 x 20 cm boulder centred at (x, y) on the same plane.
PushTarget Boulder(double x, double y) {
  PushTarget b;
  b.segment_id = 9;
  b.X_WP.translation() = Eigen::Vector3d(0, 0, 0.75);
  b.box.footprint.center = {static_cast<float>(x), static_cast<float>(y)};
  b.box.footprint.length = 0.2f;
  b.box.footprint.width = 0.2f;
  b.box.height = 0.15f;
  return b;
}

TEST(PlanPushTest, APushTurnsRatherThanDriveTheStoneIntoAnObstacle) {
  Rng rng(1);
  const PushPlannerParams p;
  // Between the stone (y = 0.2) and the centre (y = 0), 4 cm below the stone's edge.
  const std::vector<PushTarget> obstacles = {Boulder(0.5, 0.04)};
  const PushPlan straight = PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng);
  EXPECT_FALSE(CorridorClear(Target(), straight, obstacles[0], p.obstacle_clearance_m));
  const PushPlan plan =
      PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, std::nullopt, obstacles);
  EXPECT_FALSE(plan.blocked);
  EXPECT_TRUE(CorridorClear(Target(), plan, obstacles[0], p.obstacle_clearance_m));
  EXPECT_LT((plan.end_W - plan.start_W).normalized().dot(Eigen::Vector3d(0, -1, 0)), 0.9);
}

TEST(PlanPushTest, AStoneTouchingABoulderOnTheCentreSideIsPushedAlongItNotIntoIt) {
  Rng rng(1);
  const PushPlannerParams p;
  // The boulder's top edge touches the stone's -y side (y = 0.18): the rod cannot come down
  // between them, so the stone goes along the boulder's side.
  const std::vector<PushTarget> obstacles = {Boulder(0.5, 0.08)};
  const PushPlan plan =
      PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, std::nullopt, obstacles);
  ASSERT_FALSE(plan.blocked);
  EXPECT_TRUE(CorridorClear(Target(), plan, obstacles[0], p.obstacle_clearance_m));
  EXPECT_GE((plan.end_W - plan.start_W).y(), -1e-9) << "toward the boulder";
  EXPECT_GT(plan.start_W.y(), 0.18 + p.obstacle_clearance_m) << "the rod comes down on it";
  // Farther from it, some push keeps clear of it too.
  const std::vector<PushTarget> farther = {Boulder(0.5, 0.0)};
  const PushPlan away =
      PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, std::nullopt, farther);
  ASSERT_FALSE(away.blocked);
  EXPECT_TRUE(CorridorClear(Target(), away, farther[0], p.obstacle_clearance_m));
}

TEST(PlanPushTest, AStoneBoxedInByObstaclesHasNoPush) {
  Rng rng(1);
  const PushPlannerParams p;
  const std::vector<PushTarget> around = {Boulder(0.5, 0.08), Boulder(0.5, 0.32),
                                          Boulder(0.37, 0.2), Boulder(0.63, 0.2)};
  EXPECT_TRUE(
      PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, std::nullopt, around).blocked);
  // Without them the same push is planned and not blocked.
  EXPECT_FALSE(PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng).blocked);
}

TEST(PlanPushTest, TheCorridorTestSeesTheSweepAndTheRodsStart) {
  Rng rng(1);
  const PushPlannerParams p;
  const PushPlan plan = PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng);  // along -y
  EXPECT_TRUE(CorridorClear(Target(), plan, Boulder(0.9, 0.2), 0.01));   // far to the side
  EXPECT_FALSE(CorridorClear(Target(), plan, Boulder(0.5, 0.0), 0.01));  // on the way
  // Behind the stone, where the rod comes down (the start is 6 cm above the stone's centre).
  EXPECT_FALSE(CorridorClear(Target(), plan, Boulder(0.5, 0.36), 0.01));
  EXPECT_TRUE(CorridorClear(Target(), plan, Boulder(0.5, 0.40), 0.01));
}

TEST(PlanPushTest, SplitGoesThroughAPointOfTheSegment) {
  Rng rng(2);
  const PushTarget t = Target();
  const PushPlan plan = PlanPush(t, PushKind::kSplit, kCentre, PushPlannerParams{}, &rng);
  const Eigen::Vector2f through = plan.through_W.head<2>().cast<float>();
  EXPECT_TRUE(std::any_of(t.footprint_P.begin(), t.footprint_P.end(),
                          [&](const Eigen::Vector2f& q) { return (q - through).norm() < 1e-6f; }));
  Rng same(2);
  EXPECT_EQ(PlanPush(t, PushKind::kSplit, kCentre, PushPlannerParams{}, &same).through_W,
            plan.through_W);
}

TEST(PlanPushTest, BorderPushOnlyCrossesTheEdgeOfTheFootprint) {
  const PushPlannerParams p;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    const PushPlan plan = PlanPush(Target(), PushKind::kBorder, kCentre, p, &rng);
    // The stroke runs along -y at x = 0.5 +- (3 cm half length - overlap), the overlap being the
    // smaller of the border depth and half the half length.
    EXPECT_NEAR(std::abs(plan.start_W.x() - 0.5), 0.03 - std::min(p.border_depth_m, 0.015), 1e-6);
    EXPECT_NEAR(plan.start_W.x(), plan.end_W.x(), 1e-9);
    EXPECT_GT(plan.start_W.y(), 0.2 + 0.02);
  }
}

TEST(PlanPushTest, TheBorderPushOfASmallStoneStillMissesItsCentre) {
  PushTarget t = Target();
  t.box.footprint.length = 0.03;  // half widths of 1.5 cm, below the 2 cm border depth
  t.box.footprint.width = 0.03;
  Rng rng(2);
  const PushPlan centre = PlanPush(t, PushKind::kMoveObject, kCentre, PushPlannerParams{}, &rng);
  const PushPlan border = PlanPush(t, PushKind::kBorder, kCentre, PushPlannerParams{}, &rng);
  // The stroke is parallel to the centre push, offset by half the half width.
  EXPECT_NEAR(std::abs(border.start_W.x() - centre.start_W.x()), 0.0075, 1e-6);
}

TEST(PlanPushTest, AtTheCentreTheDirectionIsRandomButDeterministic) {
  Rng a(5), b(5);
  const Eigen::Vector3d centre(0.5, 0.2, 0.75);
  const PushPlan pa = PlanPush(Target(), PushKind::kMoveObject, centre, PushPlannerParams{}, &a);
  const PushPlan pb = PlanPush(Target(), PushKind::kMoveObject, centre, PushPlannerParams{}, &b);
  EXPECT_EQ(pa.end_W, pb.end_W);
  EXPECT_GT((pa.end_W - pa.start_W).norm(), 0.1);
}

TEST(PlanPushTest, AgainstAWallTheStrokeTurnsUntilItStartsWhereTheRodFits) {
  Rng rng(1);
  PushPlannerParams p;
  const PushPlan straight = PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng);
  // A wall just behind the box: the straight stroke (along -y) would start at y = 0.26.
  Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.4), Eigen::Vector2d(1.0, 0.25));
  const PushPlan turned = PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, area);
  EXPECT_TRUE(area.contains(turned.start_W.head<2>())) << turned.start_W.transpose();
  EXPECT_NEAR((turned.through_W - straight.through_W).norm(), 0, 1e-9);  // still the box centre
  const double turn = std::acos((turned.end_W - turned.start_W)
                                    .normalized()
                                    .dot((straight.end_W - straight.start_W).normalized()));
  EXPECT_GT(turn, 0.1);
  EXPECT_LE(turn, p.max_turn_rad + 1e-9);
  // Room enough: the stroke is the straight one; no room anywhere: the straight one too.
  area = Eigen::AlignedBox2d(Eigen::Vector2d(0.0, -0.4), Eigen::Vector2d(1.0, 0.4));
  EXPECT_EQ(PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, area).start_W,
            straight.start_W);
  area = Eigen::AlignedBox2d(Eigen::Vector2d(0.49, 0.19), Eigen::Vector2d(0.51, 0.21));
  EXPECT_EQ(PlanPush(Target(), PushKind::kMoveObject, kCentre, p, &rng, area).start_W,
            straight.start_W);
}

TEST(PlanPushTest, RejectsNonsenseParams) {
  Rng rng(1);
  PushPlannerParams p;
  p.push_length_m = 0;
  EXPECT_THROW(PlanPush(Target(), PushKind::kSplit, kCentre, p, &rng), std::invalid_argument);
  PushPlannerParams q;
  q.turn_steps = 0;
  EXPECT_THROW(q.Validate(), std::invalid_argument);
  PushPlannerParams r;
  r.obstacle_clearance_m = -0.01;
  EXPECT_THROW(r.Validate(), std::invalid_argument);
  const Eigen::AlignedBox2d inverted(Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 0));
  EXPECT_THROW(PlanPush(Target(), PushKind::kSplit, kCentre, {}, &rng, inverted),
               std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
