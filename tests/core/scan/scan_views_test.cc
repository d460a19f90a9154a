#include "pushgrasp/core/scan/scan_views.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace pushgrasp {
namespace {

using ::testing::HasSubstr;

WorkspaceRegion Field() {
  WorkspaceRegion r;
  r.min_W = {0.45, -1.2};
  r.max_W = {1.45, 1.2};  // 1.0 m (x) by 2.4 m (y): several views along y, two rows in x
  r.floor_z_W = 0.75;
  return r;
}

// The base frame B of a view: the coverage's corners expressed in it.
Eigen::Vector2d InBase(const PlannedView& v, const Eigen::Vector2d& p_W) {
  const Eigen::Rotation2Dd R(v.base_yaw_rad);
  return R.inverse() * (p_W - v.base_W);
}

TEST(ScanViewsTest, ARectangleSmallerThanOneViewGetsOneViewInFrontOfTheRobot) {
  WorkspaceRegion bed;  // today's bed: 0.6 m x 0.8 m in front of the robot at the origin
  const std::vector<PlannedView> views = PlanScanViews(bed, ScanViewParams{});
  ASSERT_EQ(views.size(), 1u);
  EXPECT_NEAR(views[0].base_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(views[0].base_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(views[0].base_yaw_rad, 0.0, 1e-9);
  EXPECT_TRUE(views[0].look_at_W.isApprox(Eigen::Vector3d(0.75, 0.0, 0.75)));
  EXPECT_TRUE(views[0].coverage_W.min().isApprox(bed.min_W));
  EXPECT_TRUE(views[0].coverage_W.max().isApprox(bed.max_W));
}

TEST(ScanViewsTest, TheOtherSideViewStandsAsFarBeyondTheBedFacingBack) {
  WorkspaceRegion bed;  // 0.6 m x 0.8 m, centre line x = 0.75
  const std::vector<PlannedView> front = PlanScanViews(bed, ScanViewParams{});
  const std::vector<PlannedView> back = OtherSideViews(front, bed);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].base_W.x(), 1.5, 1e-9);
  EXPECT_NEAR(back[0].base_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(back[0].base_yaw_rad), M_PI, 1e-9);
  EXPECT_EQ(back[0].row, 1);
  EXPECT_TRUE(back[0].look_at_W.isApprox(front[0].look_at_W));
  EXPECT_TRUE(back[0].coverage_W.isApprox(front[0].coverage_W));
  // The look-at point is as far ahead of the base, in its own frame, from either side.
  const Eigen::Vector2d look = front[0].look_at_W.head<2>();
  EXPECT_TRUE(InBase(back[0], look).isApprox(InBase(front[0], look), 1e-9));
  WorkspaceRegion bad = bed;
  bad.max_W.x() = bad.min_W.x();
  EXPECT_THROW(OtherSideViews(front, bad), std::invalid_argument);
}

TEST(ScanViewsTest, ARegionDeeperThanTheBandByARoundingErrorIsOneRow) {
  // `pushgrasp run` with a profile scanning from 0.7 m: the band is the region's depth computed
  // another way, 2e-16 m shorter; the row step was 0 / 0 and every view NaN.
  WorkspaceRegion r;
  r.min_W = {0.45 + 0.02, -0.28};
  r.max_W = {1.05, 0.88};
  r.floor_z_W = 0.75;
  ScanViewParams p;
  p.standoff_m = 0.7 + 0.02;
  p.reach_depth_m = r.max_W.x() - r.min_W.x();
  const std::vector<PlannedView> views = PlanScanViews(r, p);
  ASSERT_EQ(views.size(), 2u);
  for (const PlannedView& v : views) {
    EXPECT_TRUE(v.base_W.allFinite());
    EXPECT_TRUE(v.look_at_W.allFinite());
    EXPECT_EQ(v.row, 0);
    EXPECT_NEAR(v.base_W.x(), r.min_W.x() - p.standoff_m, 1e-9);
  }
}

TEST(ScanViewsTest, ViewsCoverTheRectangleWithTheStatedOverlapFromWhereTheArmReaches) {
  for (const double overlap : {0.0, 0.2, 0.5}) {
    SCOPED_TRACE("overlap " + std::to_string(overlap));
    ScanViewParams p;
    p.overlap = overlap;
    const WorkspaceRegion field = Field();
    const std::vector<PlannedView> views = PlanScanViews(field, p);
    ASSERT_GT(views.size(), 2u);
    const ViewFootprint f = ComputeViewFootprint(p, p.camera_B.z() - field.floor_z_W);
    for (const PlannedView& v : views) {
      // Inside the workspace, and inside the band the arm works on and the camera sees.
      const Eigen::Vector2d eps = Eigen::Vector2d::Constant(1e-9);
      EXPECT_TRUE(Eigen::AlignedBox2d(field.min_W - eps, field.max_W + eps).contains(v.coverage_W));
      for (const auto corner : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::TopRight,
                                Eigen::AlignedBox2d::BottomRight, Eigen::AlignedBox2d::TopLeft}) {
        const Eigen::Vector2d b = InBase(v, v.coverage_W.corner(corner));
        EXPECT_GE(b.x(), f.near_m - 1e-9);
        EXPECT_LE(b.x(), f.far_m + 1e-9);
        EXPECT_LE(std::abs(b.y()), f.half_width_m + 1e-9);
      }
      EXPECT_NEAR(v.look_at_W.z(), field.floor_z_W, 1e-12);
      EXPECT_TRUE(v.coverage_W.contains(Eigen::Vector2d(v.look_at_W.head<2>())));
    }
    // Every point of the rectangle is covered.
    for (double x = field.min_W.x(); x <= field.max_W.x() + 1e-9; x += 0.01) {
      for (double y = field.min_W.y(); y <= field.max_W.y() + 1e-9; y += 0.01) {
        const Eigen::Vector2d q(std::min(x, field.max_W.x()), std::min(y, field.max_W.y()));
        ASSERT_TRUE(std::any_of(views.begin(), views.end(), [&](const PlannedView& v) {
          return v.coverage_W.contains(q);
        })) << q.transpose();
      }
    }
    // Neighbours in a row share at least `overlap` of a view's extent along the row, and rows
    // share it across.
    for (std::size_t i = 1; i < views.size(); ++i) {
      const Eigen::AlignedBox2d& a = views[i - 1].coverage_W;
      const Eigen::AlignedBox2d& b = views[i].coverage_W;
      const Eigen::AlignedBox2d shared = a.intersection(b);
      ASSERT_FALSE(shared.isEmpty()) << i;
      if (views[i].row == views[i - 1].row) {
        EXPECT_GE(shared.sizes().y(), overlap * a.sizes().y() - 1e-9) << i;
      } else {
        EXPECT_GE(shared.sizes().x(), overlap * std::min(a.sizes().x(), b.sizes().x()) - 1e-9);
      }
    }
  }
}

TEST(ScanViewsTest, MoreOverlapMeansMoreViews) {
  ScanViewParams a, b;
  a.overlap = 0.1;
  b.overlap = 0.6;
  EXPECT_LT(PlanScanViews(Field(), a).size(), PlanScanViews(Field(), b).size());
}

TEST(ScanViewsTest, RowsDeeperThanTheArmsBandAreWorkedFromTheFarSideFacingBack) {
  const std::vector<PlannedView> views = PlanScanViews(Field(), ScanViewParams{});
  int near = 0, far = 0;
  for (const PlannedView& v : views) {
    if (v.base_W.x() < Field().min_W.x()) {
      ++near;
      EXPECT_NEAR(v.base_yaw_rad, 0.0, 1e-9);
    } else {
      ++far;
      EXPECT_GT(v.base_W.x(), Field().max_W.x());
      EXPECT_NEAR(std::abs(v.base_yaw_rad), M_PI, 1e-9);
    }
  }
  EXPECT_EQ(near, far);
  EXPECT_GT(near, 0);
}

// The shortest open path over the view's base positions from the start, by brute force.
double ShortestPath(const std::vector<PlannedView>& views, const Eigen::Vector2d& start) {
  std::vector<int> order(views.size());
  std::iota(order.begin(), order.end(), 0);
  double best = 1e30;
  do {
    double length = (views[static_cast<std::size_t>(order[0])].base_W - start).norm();
    for (std::size_t i = 1; i < order.size(); ++i) {
      length += (views[static_cast<std::size_t>(order[i])].base_W -
                 views[static_cast<std::size_t>(order[i - 1])].base_W)
                    .norm();
    }
    best = std::min(best, length);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(ScanViewsTest, TheScanOrderIsShortAndStartsAtTheEndNearestTheRobot) {
  for (const double start_y : {-1.5, 1.5}) {
    SCOPED_TRACE("start y " + std::to_string(start_y));
    ScanViewParams p;
    p.start_W = Eigen::Vector2d(0.0, start_y);
    WorkspaceRegion r = Field();
    r.min_W.y() = -0.9;
    r.max_W.y() = 0.9;  // small enough for the brute force
    const std::vector<PlannedView> views = PlanScanViews(r, p);
    ASSERT_GE(views.size(), 4u);
    ASSERT_LE(views.size(), 8u);
    const double length = ScanPathLength(views, p.start_W);
    EXPECT_LE(length, 1.001 * ShortestPath(views, *p.start_W));
    // The first view is the one nearest the start.
    for (const PlannedView& v : views) {
      EXPECT_LE((views[0].base_W - *p.start_W).norm(), (v.base_W - *p.start_W).norm() + 1e-9);
    }
    // A row-major order (every row from the same end) drives farther.
    std::vector<PlannedView> row_major = views;
    std::sort(row_major.begin(), row_major.end(), [&](const PlannedView& a, const PlannedView& b) {
      return a.row != b.row ? a.row < b.row
                            : std::abs(a.base_W.y() - start_y) < std::abs(b.base_W.y() - start_y);
    });
    EXPECT_LT(length, ScanPathLength(row_major, p.start_W) - 0.1);
  }
}

TEST(ScanViewsTest, BadParamsAndUnseeableBandsNameWhatIsWrong) {
  const auto message = [](const WorkspaceRegion& r, const ScanViewParams& p) {
    try {
      PlanScanViews(r, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ScanViewParams p;
  p.overlap = 0.95;
  EXPECT_THAT(message(Field(), p), HasSubstr("overlap"));
  p = {};
  p.standoff_m = 0.0;
  EXPECT_THAT(message(Field(), p), HasSubstr("standoff_m"));
  p = {};
  p.max_pitch_rad = 2.0;
  EXPECT_THAT(message(Field(), p), HasSubstr("max_pitch_rad"));
  p = {};
  p.intrinsics.fx = 0;
  EXPECT_THAT(message(Field(), p), HasSubstr("intrinsics.fx"));
  p = {};
  p.camera_B.z() = 0.5;  // below the bed's surface
  EXPECT_THAT(message(Field(), p), HasSubstr("camera_B.z"));
  p = {};
  p.max_pitch_rad = 0.1;  // looks at the horizon: the band near the base is out of sight
  p.standoff_m = 0.2;
  p.reach_depth_m = 0.3;
  EXPECT_THAT(message(Field(), p), HasSubstr("does not see"));
  WorkspaceRegion r = Field();
  r.max_W.x() = r.min_W.x();
  EXPECT_THAT(message(r, ScanViewParams{}), HasSubstr("region."));
}

}  // namespace
}  // namespace pushgrasp
