#include "pushgrasp/reference/pcl_segmenter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "testing/segmentation_score.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

using testing::MakeSyntheticScene;
using testing::SyntheticScene;
using testing::SyntheticSceneParams;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

SyntheticScene Scene(int width, int height, std::uint64_t seed) {
  SyntheticSceneParams p;
  p.width = width;
  p.height = height;
  p.seed = seed;
  return MakeSyntheticScene(p);
}

std::string Describe(const testing::SegmentationScore& score) {
  std::string out;
  for (const testing::RegionMatch& m : score.matches) {
    out += "segment " + std::to_string(m.segment_id) + " -> region " + std::to_string(m.region) +
           " IoU " + std::to_string(m.iou) + "\n";
  }
  return out;
}

// Each segment must match a distinct object of the scene with pixel IoU >= 0.8.
void ExpectSegmentsMatchObjects(const SyntheticScene& scene, const SegmentationResult& r,
                                std::span<const int> to_pixel = {}) {
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  const int num_objects = static_cast<int>(scene.objects.size());
  ASSERT_EQ(static_cast<int>(r.segments.size()), num_objects);
  const testing::SegmentationScore score =
      testing::ScoreSegmentation(scene.labels, num_objects, r, 0.8, to_pixel);
  EXPECT_EQ(score.matched, num_objects) << Describe(score);
}

void ExpectPlaneNear(const Plane& estimate, const Plane& truth) {
  EXPECT_GT(estimate.normal.dot(truth.normal), std::cos(0.5 * std::numbers::pi / 180.0));
  EXPECT_NEAR(estimate.d, truth.d, 0.003);
}

TEST(PclSegmenterTest, TenObjectScenesGiveOneSegmentPerObject) {
  PclSegmenter segmenter;
  SegmentationResult r;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const SyntheticScene scene = Scene(640, 480, seed);
    segmenter.Segment(scene.cloud_C, std::nullopt, &r);
    ExpectSegmentsMatchObjects(scene, r);
    ExpectPlaneNear(r.plane_C, scene.plane_C);
    EXPECT_FALSE(r.plane_given);
  }
}

TEST(PclSegmenterTest, ResultIsConsistent) {
  const SyntheticScene scene = Scene(320, 240, 4);
  PclSegmenter segmenter;
  SegmentationResult r;
  segmenter.Segment(scene.cloud_C, std::nullopt, &r);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  ASSERT_FALSE(r.segments.empty());

  int finite = 0;
  for (const auto& p : scene.cloud_C.points) finite += p.allFinite() ? 1 : 0;
  EXPECT_EQ(r.num_valid_points, finite);
  EXPECT_GT(r.num_outliers, 0);
  EXPECT_GT(r.num_ground_points, 0);
  EXPECT_LE(static_cast<int>(r.indices.size()),
            r.num_valid_points - r.num_outliers - r.num_ground_points);
  ASSERT_EQ(r.points_P.size(), r.indices.size());

  ASSERT_EQ(r.labels.size(), scene.cloud_C.size());
  std::size_t labelled = 0;
  for (const auto l : r.labels) labelled += l > 0 ? 1 : 0;
  EXPECT_EQ(labelled, r.indices.size());
  int previous_first = -1;
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const Segment& s = r.segments[k];
    EXPECT_EQ(s.id, static_cast<int>(k) + 1);
    EXPECT_GE(s.num_points(), SegmentationParams{}.cluster.min_points);
    const auto idx = r.SegmentIndices(s);
    EXPECT_GT(idx.front(), previous_first);
    previous_first = idx.front();
    for (const std::int32_t i : idx) EXPECT_EQ(r.labels[i], s.id);
    for (const auto& p : r.SegmentPoints(s)) {
      EXPECT_GT(p.z(), 0.01f);
      EXPECT_LE(p.z(), s.max_height_m);
    }
  }
  EXPECT_GE(r.timing.outlier_ms, 0.0);
  EXPECT_GE(r.timing.plane_ms, 0.0);
  EXPECT_GE(r.timing.cluster_ms, 0.0);
  EXPECT_GE(r.timing.total_ms, r.timing.outlier_ms + r.timing.plane_ms + r.timing.cluster_ms);
}

TEST(PclSegmenterTest, UnorganizedCloudWorks) {
  const SyntheticScene scene = Scene(640, 480, 5);
  PointCloud flat;
  std::vector<int> to_pixel;
  for (std::size_t i = 0; i < scene.cloud_C.size(); ++i) {
    if (!scene.cloud_C.points[i].allFinite()) continue;
    flat.points.push_back(scene.cloud_C.points[i]);
    to_pixel.push_back(static_cast<int>(i));
  }
  flat.width = static_cast<int>(flat.points.size());
  flat.height = 1;
  EXPECT_EQ(ChooseBackend("organized", flat), "pcl");

  PclSegmenter segmenter;
  SegmentationResult r;
  segmenter.Segment(flat, std::nullopt, &r);
  ExpectSegmentsMatchObjects(scene, r, to_pixel);
  ExpectPlaneNear(r.plane_C, scene.plane_C);
  EXPECT_TRUE(r.labels.empty());
}

TEST(PclSegmenterTest, NoValidPoints) {
  PclSegmenter segmenter;
  SegmentationResult r;

  PointCloud all_nan;
  all_nan.width = 64;
  all_nan.height = 48;
  all_nan.points.assign(64 * 48, Eigen::Vector3f(kNaN, kNaN, kNaN));
  segmenter.Segment(all_nan, std::nullopt, &r);
  EXPECT_EQ(r.status, SegmentationStatus::kNoValidPoints);
  EXPECT_TRUE(r.segments.empty());
  EXPECT_TRUE(r.indices.empty());
  EXPECT_EQ(r.num_valid_points, 0);

  all_nan.width = 64 * 48;
  all_nan.height = 1;
  segmenter.Segment(all_nan, std::nullopt, &r);
  EXPECT_EQ(r.status, SegmentationStatus::kNoValidPoints);
  EXPECT_TRUE(r.segments.empty());

  const SyntheticScene scene = Scene(214, 160, 6);
  segmenter.Segment(scene.cloud_C, std::nullopt, &r);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  segmenter.Segment(PointCloud{}, std::nullopt, &r);
  EXPECT_EQ(r.status, SegmentationStatus::kNoValidPoints);
  EXPECT_TRUE(r.segments.empty());
  EXPECT_TRUE(r.points_P.empty());
  EXPECT_TRUE(r.labels.empty());
}

TEST(PclSegmenterTest, TooFewPointsForAPlane) {
  PointCloud cloud;
  cloud.points = {{0.0f, 0.0f, 1.0f}, {0.1f, 0.0f, 1.0f}, {kNaN, kNaN, kNaN}};
  cloud.width = 3;
  cloud.height = 1;
  PclSegmenter segmenter;
  SegmentationResult r;
  segmenter.Segment(cloud, std::nullopt, &r);
  EXPECT_EQ(r.status, SegmentationStatus::kNoPlane);
  EXPECT_EQ(r.num_valid_points, 2);
  EXPECT_TRUE(r.segments.empty());
}

TEST(PclSegmenterTest, InconsistentCloudThrows) {
  PointCloud cloud;
  cloud.width = 4;
  cloud.height = 4;
  cloud.points.assign(15, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  PclSegmenter segmenter;
  SegmentationResult r;
  EXPECT_THROW(segmenter.Segment(cloud, std::nullopt, &r), std::invalid_argument);
}

TEST(PclSegmenterTest, InvalidParamsThrow) {
  SegmentationParams params;
  params.cluster.tolerance_m = -1.0;
  EXPECT_THAT([&] { PclSegmenter s(params); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                   ::testing::HasSubstr("cluster.tolerance_m")));
}

// Without its ground pixels the cloud's dominant plane is no longer the support plane, so only the
// given plane can give the objects back.
TEST(PclSegmenterTest, KnownPlaneSkipsRansac) {
  SyntheticScene scene = Scene(640, 480, 7);
  for (std::size_t i = 0; i < scene.labels.size(); ++i) {
    if (scene.labels[i] == 0) scene.cloud_C.points[i] = Eigen::Vector3f(kNaN, kNaN, kNaN);
  }
  PclSegmenter segmenter;
  SegmentationResult r;
  segmenter.Segment(scene.cloud_C, scene.plane_C, &r);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  EXPECT_TRUE(r.plane_given);
  EXPECT_EQ(r.plane_C.normal, scene.plane_C.normal);
  EXPECT_EQ(r.plane_C.d, scene.plane_C.d);
  EXPECT_TRUE(r.X_CP.isApprox(PlaneFrame(scene.plane_C)));
  EXPECT_EQ(r.segments.size(), scene.objects.size());

  segmenter.Segment(scene.cloud_C, std::nullopt, &r);
  EXPECT_FALSE(r.plane_given);
  const bool near_truth = r.plane_C.normal.dot(scene.plane_C.normal) > std::cos(0.02f) &&
                          std::abs(r.plane_C.d - scene.plane_C.d) < 0.005f;
  EXPECT_FALSE(near_truth);
}

TEST(PclSegmenterTest, Deterministic) {
  const SyntheticScene scene = Scene(320, 240, 8);
  PclSegmenter a, b;
  SegmentationResult ra, ra2, rb;
  a.Segment(scene.cloud_C, std::nullopt, &ra);
  a.Segment(scene.cloud_C, std::nullopt, &ra2);
  b.Segment(scene.cloud_C, std::nullopt, &rb);
  for (const SegmentationResult* other : {&ra2, &rb}) {
    EXPECT_EQ(other->indices, ra.indices);
    EXPECT_EQ(other->labels, ra.labels);
    EXPECT_EQ(other->plane_C.normal, ra.plane_C.normal);
    EXPECT_EQ(other->plane_C.d, ra.plane_C.d);
    EXPECT_EQ(other->num_outliers, ra.num_outliers);
    EXPECT_EQ(other->num_ground_points, ra.num_ground_points);
  }
}

TEST(MakeSegmenterTest, Backends) {
  EXPECT_EQ(MakeSegmenter("pcl", {})->name(), "pcl");
  EXPECT_EQ(MakeSegmenter("organized", {})->name(), "organized");
  EXPECT_THAT([] { MakeSegmenter("octree", {}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("octree")));
}

TEST(ChooseBackendTest, OrganizedCloudKeepsRequest) {
  PointCloud cloud;
  cloud.width = 2;
  cloud.height = 2;
  cloud.points.assign(4, Eigen::Vector3f::Zero());
  EXPECT_EQ(ChooseBackend("organized", cloud), "organized");
  EXPECT_EQ(ChooseBackend("pcl", cloud), "pcl");
}

class BackendsAgreeTest : public ::testing::TestWithParam<std::pair<int, int>> {};

// The backends differ in one place by design: PCL's outlier removal (exact 20 nearest neighbours)
// strips one or two pixels of rim on steep object sides that the organized test (4 nearest of the 8
// pixel neighbours) keeps. So: the same segments, matched one to one; where a segment's centroid
// or box differs by more than 5 mm, the organized segment must be the one closer to the truth.
TEST_P(BackendsAgreeTest, SameSegments) {
  const auto [width, height] = GetParam();
  PclSegmenter pcl;
  OrganizedSegmenter organized;
  SegmentationResult rp, ro;
  for (const std::uint64_t seed : {11u, 12u}) {
    SCOPED_TRACE(seed);
    const SyntheticScene scene = Scene(width, height, seed);
    pcl.Segment(scene.cloud_C, std::nullopt, &rp);
    organized.Segment(scene.cloud_C, std::nullopt, &ro);
    ASSERT_EQ(rp.status, SegmentationStatus::kOk);
    ASSERT_EQ(ro.status, SegmentationStatus::kOk);
    ASSERT_EQ(ro.segments.size(), rp.segments.size());
    const testing::SegmentationScore score =
        testing::ScoreSegmentation(ro.labels, static_cast<int>(ro.segments.size()), rp, 0.5);
    EXPECT_EQ(score.matched, score.num_regions) << "regions are organized segments\n"
                                                << Describe(score);
    const int num_objects = static_cast<int>(scene.objects.size());
    const auto truth_p = testing::ScoreSegmentation(scene.labels, num_objects, rp, 0.5);
    const auto truth_o = testing::ScoreSegmentation(scene.labels, num_objects, ro, 0.5);
    EXPECT_GE(truth_o.mean_iou, truth_p.mean_iou - 0.01);
    GraspWorkspace ws;
    GraspResult gp, go;
    GenerateHypotheses(rp, GraspParams{}, &ws, &gp);
    GenerateHypotheses(ro, GraspParams{}, &ws, &go);
    for (std::size_t k = 0; k < rp.segments.size(); ++k) {
      const int region = score.matches[k].region;
      if (region == 0) continue;
      const std::size_t o = static_cast<std::size_t>(region - 1);
      const Segment& so = ro.segments[o];
      ASSERT_EQ(so.id, region);
      float diff = (so.centroid_C - rp.segments[k].centroid_C).norm();
      for (int a = 0; a < 3; ++a) {
        diff =
            std::max(diff, std::abs(go.boxes[o].trimmed.size()(a) - gp.boxes[k].trimmed.size()(a)));
      }
      if (diff > 0.005f) {
        const double iou_p = truth_p.matches[k].iou;
        const double iou_o = truth_o.matches[o].iou;
        EXPECT_EQ(truth_p.matches[k].region, truth_o.matches[o].region);
        EXPECT_GT(iou_o, iou_p) << "pcl segment " << rp.segments[k].id << " and organized " << so.id
                                << " differ by " << diff << " m";
      }
      EXPECT_EQ(go.boxes[o].verdict, gp.boxes[k].verdict) << "segment " << so.id;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Resolutions, BackendsAgreeTest,
                         ::testing::Values(std::pair{640, 480}, std::pair{320, 240},
                                           std::pair{214, 160}),
                         [](const auto& param_info) {
                           return std::to_string(param_info.param.first) + "x" +
                                  std::to_string(param_info.param.second);
                         });

TEST(PclSegmenterTest, HugeFiniteCoordinatesAreInvalidNotAnAbort) {
  // 800 points with every coordinate uniform in +-3e38 aborted in FLANN's k-d tree (SIGABRT).
  PointCloud cloud;
  std::uint32_t state = 7;
  auto uniform = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0f; };
  for (int i = 0; i < 800; ++i) {
    cloud.points.emplace_back((2 * uniform() - 1) * 3e38f, (2 * uniform() - 1) * 3e38f,
                              (2 * uniform() - 1) * 3e38f);
  }
  for (int i = 0; i < 100; ++i) cloud.points.emplace_back(0.01f * (i % 10), 0.01f * (i / 10), 1.0f);
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.height = 1;
  PclSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(cloud, std::nullopt, &result);
  EXPECT_EQ(result.num_valid_points, 100);
}

TEST(PclSegmenterTest, OrganizedFrameWithoutAPlaneStillGetsItsLabels) {
  PointCloud cloud;
  cloud.width = 32;
  cloud.height = 24;
  cloud.points.assign(32 * 24, Eigen::Vector3f::Constant(kNaN));
  cloud.points[5] = {0.0f, 0.0f, 1.0f};
  cloud.points[40] = {0.1f, 0.0f, 1.0f};
  PclSegmenter segmenter;
  SegmentationResult result;
  segmenter.Segment(cloud, std::nullopt, &result);
  EXPECT_EQ(result.status, SegmentationStatus::kNoPlane);
  EXPECT_EQ(result.labels, std::vector<std::uint16_t>(32 * 24, 0));
}

}  // namespace
}  // namespace pushgrasp
