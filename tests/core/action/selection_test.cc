#include "pushgrasp/core/action/selection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace pushgrasp {
namespace {

using ::testing::_;
using ::testing::Invoke;

class MockReachability : public ReachabilityModel {
 public:
  MOCK_METHOD(Reachability, Check, (const Eigen::Isometry3d& X_WG), (const, override));
};

FilteredHypothesis At(double x, double y) {
  FilteredHypothesis h;
  h.hypothesis.X_FG.translation() =
      Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 0);
  h.support = 10;
  return h;
}

// Reachability by x: x < 0.5 reachable from here, 0.5 <= x < 1 after a base move, else never;
// limit distance grows with y.
Reachability ByPosition(const Eigen::Isometry3d& X) {
  const double x = X.translation().x();
  Reachability r;
  r.reachable = x < 0.5;
  r.needs_relocation = x >= 0.5 && x < 1.0;
  r.limit_distance = 0.1 + X.translation().y();
  return r;
}

TEST(SelectGraspTest, PrefersNoRelocationThenLargestLimitDistance) {
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Invoke(ByPosition));
  const std::vector<FilteredHypothesis> theta = {At(0.2, 0.1), At(0.7, 0.3), At(0.3, 0.2),
                                                 At(1.5, 0.4)};
  const GraspSelection s = SelectGrasp(theta, {}, reach, SelectionParams{});
  EXPECT_EQ(s.chosen, 2);  // no relocation beats the larger limit distance of index 1
  EXPECT_EQ(s.num_executable, 3);
  EXPECT_EQ(s.candidates[3].status, CandidateStatus::kUnreachable);
  const std::vector<FilteredHypothesis> far = {At(0.7, 0.1), At(0.8, 0.3), At(1.5, 0.4)};
  EXPECT_EQ(SelectGrasp(far, {}, reach, SelectionParams{}).chosen, 1);  // theta_reloc then
}

TEST(SelectGraspTest, AFailedGraspIsNeverRetriedWithinEpsDiscard) {
  MockReachability reach;
  // The reachability of a hypothesis near a failure is not even asked.
  EXPECT_CALL(reach, Check(_)).Times(0);
  const std::vector<FilteredHypothesis> theta = {At(0.2, 0.0), At(0.2, 0.06)};
  const std::vector<Eigen::Vector3d> failed = {{0.2, 0.04, 0.0}};  // 4 cm and 2 cm away
  const GraspSelection s = SelectGrasp(theta, failed, reach, SelectionParams{});
  EXPECT_EQ(s.candidates[0].status, CandidateStatus::kNearFailed);
  EXPECT_EQ(s.candidates[1].status, CandidateStatus::kNearFailed);
  EXPECT_EQ(s.chosen, -1);
  EXPECT_EQ(s.num_executable, 0);
  MockReachability reach2;
  EXPECT_CALL(reach2, Check(_)).WillRepeatedly(Invoke(ByPosition));
  const std::vector<FilteredHypothesis> other = {At(0.2, 0.0), At(0.3, 0.2)};  // 4 cm, 18 cm
  const GraspSelection s2 = SelectGrasp(other, failed, reach2, SelectionParams{});
  EXPECT_EQ(s2.chosen, 1);
}

// Two hypotheses of one 4 x 3 cm footprint 2 cm tall, closing across its width and along its
// length: with prefer_short_side the one across the width wins over a larger limit distance; a
// square footprint, a box taller than short_side_max_height_m, or reachability, still come first.
TEST(SelectGraspTest, TheShortSideComesFirstWhenPreferred) {
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Invoke(ByPosition));
  auto with = [](FilteredHypothesis h, float to_width, float length, float width,
                 float height = 0.02f) {
    h.hypothesis.closing_to_width_rad = to_width;
    h.hypothesis.box.footprint.length = length;
    h.hypothesis.box.footprint.width = width;
    h.hypothesis.box.height = height;
    return h;
  };
  const std::vector<FilteredHypothesis> theta = {with(At(0.2, 0.1), 0.1f, 0.04f, 0.03f),
                                                 with(At(0.2, 0.3), 1.4f, 0.04f, 0.03f)};
  SelectionParams p;
  EXPECT_EQ(SelectGrasp(theta, {}, reach, p).chosen, 1);  // the paper's rule: limit distance
  p.prefer_short_side = true;
  EXPECT_EQ(SelectGrasp(theta, {}, reach, p).chosen, 0);
  const std::vector<FilteredHypothesis> square = {with(At(0.2, 0.1), 0.1f, 0.03f, 0.03f),
                                                  with(At(0.2, 0.3), 1.4f, 0.03f, 0.03f)};
  EXPECT_EQ(SelectGrasp(square, {}, reach, p).chosen, 1);
  const std::vector<FilteredHypothesis> tall = {with(At(0.2, 0.1), 0.1f, 0.04f, 0.03f, 0.035f),
                                                with(At(0.2, 0.3), 1.4f, 0.04f, 0.03f, 0.035f)};
  EXPECT_EQ(SelectGrasp(tall, {}, reach, p).chosen, 1);
  p.short_side_max_height_m = 0.04;
  EXPECT_EQ(SelectGrasp(tall, {}, reach, p).chosen, 0);
  const std::vector<FilteredHypothesis> reloc = {with(At(0.7, 0.1), 0.1f, 0.04f, 0.03f),
                                                 with(At(0.2, 0.0), 1.4f, 0.04f, 0.03f)};
  EXPECT_EQ(SelectGrasp(reloc, {}, reach, p).chosen, 1);
  p.short_side_min_aspect = 0.5;
  EXPECT_THROW(SelectGrasp({}, {}, reach, p), std::invalid_argument);
  p = SelectionParams{};
  p.short_side_max_angle_rad = 2.0;
  EXPECT_THROW(SelectGrasp({}, {}, reach, p), std::invalid_argument);
  p = SelectionParams{};
  p.short_side_max_height_m = 0.0;
  EXPECT_THROW(SelectGrasp({}, {}, reach, p), std::invalid_argument);
}

// A hypothesis at y = 0.3 closing along +y, the centre at the origin: with close_toward_centre
// the pose rotated by pi about z_G (closing along -y) is chosen when it is reachable, the
// hypothesis as it is when only it is; one closing toward the centre, or within
// close_toward_centre_min_m of it, is left alone. A segment too large to grasp within
// shove_obstacle_m on one side turns the hand away from it, whatever the centre says.
TEST(SelectGraspTest, TheHandClosesTowardTheCentreAndAwayFromABoulder) {
  FilteredHypothesis h = At(0.2, 0.3);
  h.hypothesis.X_FG.linear() =
      Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const GraspSurroundings around{Eigen::Vector3d::Zero(), {}};
  const auto closing_y = [](const GraspSelection& s) {
    return s.candidates[static_cast<std::size_t>(s.chosen)].hypothesis.hypothesis.X_FG.linear()(1,
                                                                                                0);
  };
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).WillRepeatedly(Invoke(ByPosition));
  SelectionParams p;
  p.close_toward_centre = false;
  const std::vector<FilteredHypothesis> theta = {h};
  EXPECT_GT(closing_y(SelectGrasp(theta, {}, reach, p, around)), 0.99);  // off: as it is
  p.close_toward_centre = true;
  EXPECT_GT(closing_y(SelectGrasp(theta, {}, reach, p)), 0.99);  // no centre given
  const GraspSelection s = SelectGrasp(theta, {}, reach, p, around);
  EXPECT_LT(closing_y(s), -0.99);
  EXPECT_TRUE(s.candidates[0].flipped);
  EXPECT_NEAR(s.candidates[0].hypothesis.hypothesis.X_FG.linear().col(2).z(), 1.0, 1e-6);
  // Only the hypothesis as it is reachable: it stays.
  MockReachability one_way;
  EXPECT_CALL(one_way, Check(_)).WillRepeatedly(Invoke([](const Eigen::Isometry3d& X) {
    Reachability r = ByPosition(X);
    r.reachable = X.linear()(1, 0) > 0;
    return r;
  }));
  const GraspSelection kept = SelectGrasp(theta, {}, one_way, p, around);
  EXPECT_GT(closing_y(kept), 0.99);
  EXPECT_FALSE(kept.candidates[0].flipped);
  // Closing toward the centre already: no flip.
  const GraspSurroundings beyond{Eigen::Vector3d(0.2, 0.6, 0), {}};
  EXPECT_GT(closing_y(SelectGrasp(theta, {}, reach, p, beyond)), 0.99);
  // A boulder 15 cm toward the centre: the hand keeps closing away from it, toward the wall.
  const GraspSurroundings boulder{Eigen::Vector3d::Zero(), {Eigen::Vector3d(0.2, 0.15, 0)}};
  EXPECT_GT(closing_y(SelectGrasp(theta, {}, reach, p, boulder)), 0.99);
  // ... and turns away from one on the far side although the centre lies behind it already.
  const GraspSurroundings ahead{Eigen::Vector3d(0.2, 0.6, 0), {Eigen::Vector3d(0.2, 0.45, 0)}};
  EXPECT_LT(closing_y(SelectGrasp(theta, {}, reach, p, ahead)), -0.99);
  // Boulders on both sides, or beyond shove_obstacle_m: the centre decides.
  const GraspSurroundings both{Eigen::Vector3d::Zero(),
                               {Eigen::Vector3d(0.2, 0.15, 0), Eigen::Vector3d(0.2, 0.45, 0)}};
  EXPECT_LT(closing_y(SelectGrasp(theta, {}, reach, p, both)), -0.99);
  const GraspSurroundings far{Eigen::Vector3d::Zero(), {Eigen::Vector3d(0.2, 0.05, 0)}};
  EXPECT_LT(closing_y(SelectGrasp(theta, {}, reach, p, far)), -0.99);
  p.close_toward_centre_min_m = 0.35;
  EXPECT_GT(closing_y(SelectGrasp(theta, {}, reach, p, around)), 0.99);
  p.close_toward_centre_min_m = -0.1;
  EXPECT_THROW(SelectGrasp(theta, {}, reach, p, around), std::invalid_argument);
  p = SelectionParams{};
  p.shove_obstacle_m = -1;
  EXPECT_THROW(SelectGrasp(theta, {}, reach, p, around), std::invalid_argument);
}

TEST(SelectGraspTest, EmptyThetaPrimeChoosesNothing) {
  MockReachability reach;
  EXPECT_CALL(reach, Check(_)).Times(0);
  const GraspSelection s = SelectGrasp({}, {}, reach, SelectionParams{});
  EXPECT_EQ(s.chosen, -1);
  EXPECT_TRUE(s.candidates.empty());
}

TEST(SelectGraspTest, RejectsANegativeEpsDiscard) {
  MockReachability reach;
  SelectionParams p;
  p.eps_discard_m = -0.01;
  EXPECT_THROW(SelectGrasp({}, {}, reach, p), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
