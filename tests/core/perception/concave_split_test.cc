// The organized backend's concave split (ConvexityParams) on synthetic scenes built in code:
// convex objects that touch are split into one segment each, one convex object stays whole.

#include "perception/concave_split.h"

#include <gtest/gtest.h>

#include <string>

#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/eval/segmentation_score.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

using Obj = testing::SyntheticObject;

testing::SyntheticScene Scene(std::vector<Obj> objects, double noise_m = 0.001,
                              std::uint64_t seed = 1, double tilt_rad = 0.26) {
  testing::SyntheticSceneParams p;
  p.tilt_rad = tilt_rad;
  p.flying_fraction = 0.0;
  p.noise_sigma_m = noise_m;
  p.seed = seed;
  p.objects = std::move(objects);
  return testing::MakeSyntheticScene(p);
}

eval::SegmentationScore SegmentScene(const testing::SyntheticScene& scene, bool split) {
  SegmentationParams params;
  params.convexity.enabled = split;
  OrganizedSegmenter segmenter(params);
  SegmentationResult r;
  segmenter.Segment(scene.cloud_C, std::nullopt, &r);
  EXPECT_EQ(r.status, SegmentationStatus::kOk);
  for (const Segment& s : r.segments) {
    for (const std::int32_t i : r.SegmentIndices(s)) EXPECT_EQ(r.labels[i], s.id);
  }
  return eval::ScoreSegmentation(scene.labels, r.labels);
}

std::string Describe(const eval::SegmentationScore& s) {
  return "found " + std::to_string(s.found) + " of " + std::to_string(s.num_objects()) + " by " +
         std::to_string(s.num_segments()) + " segments, merges " + std::to_string(s.merges) +
         ", fragmented " + std::to_string(s.fragmented);
}

TEST(ConcaveSplitTest, TwoBoxesSideBySide) {
  // Touching faces, tops 8 mm apart in height (equal tops would be one flat face, no crease): a
  // step below the cluster tolerance, so Euclidean clustering joins them.
  const auto scene = Scene({Obj{Obj::Kind::kBox, {-0.04f, 0.0f}, 0.0f, {0.08f, 0.07f, 0.05f}},
                            Obj{Obj::Kind::kBox, {0.04f, 0.0f}, 0.0f, {0.08f, 0.07f, 0.058f}}});
  const auto joined = SegmentScene(scene, false);
  EXPECT_EQ(joined.merges, 1) << Describe(joined);
  const auto split = SegmentScene(scene, true);
  EXPECT_EQ(split.found, 2) << Describe(split);
  EXPECT_EQ(split.merges, 0) << Describe(split);
  // A strip of the taller box's side face can come off as a third segment.
  EXPECT_LE(split.num_segments(), 3) << Describe(split);
}

TEST(ConcaveSplitTest, ThreeStonesTouchingInAHeap) {
  // Half-ellipsoids whose footprints overlap, so they meet above the ground margin.
  const auto scene =
      Scene({Obj{Obj::Kind::kEllipsoid, {-0.035f, 0.0f}, 0.0f, {0.09f, 0.08f, 0.05f}},
             Obj{Obj::Kind::kEllipsoid, {0.035f, 0.0f}, 0.3f, {0.09f, 0.08f, 0.06f}},
             Obj{Obj::Kind::kEllipsoid, {0.0f, 0.06f}, -0.4f, {0.09f, 0.08f, 0.055f}}});
  const auto joined = SegmentScene(scene, false);
  EXPECT_LT(joined.found, 3) << Describe(joined);
  const auto split = SegmentScene(scene, true);
  EXPECT_EQ(split.found, 3) << Describe(split);
  EXPECT_EQ(split.merges, 0) << Describe(split);
}

TEST(ConcaveSplitTest, ABoxLyingOnABox) {
  // A smaller box on the top face of a flat one, seen at 45 degrees as the mOSD scenes are (from
  // above, the upper box's top is a depth step away from the lower one's and clustering alone
  // separates them): they touch along a whole face, so Euclidean clustering joins them; the
  // concave edge where the upper box stands on the lower one cuts.
  constexpr double kTilt = 0.8;
  const Eigen::Vector2f c =
      (Scene({}, 0.001, 1, kTilt).X_CP.inverse() * Eigen::Vector3f(0.0f, 0.0f, 0.8f)).head<2>();
  const auto scene = Scene({Obj{Obj::Kind::kBox, c, 0.0f, {0.16f, 0.12f, 0.04f}},
                            Obj{Obj::Kind::kBox, c, 0.3f, {0.09f, 0.06f, 0.05f}, 0.04f}},
                           0.001, 1, kTilt);
  const auto joined = SegmentScene(scene, false);
  EXPECT_EQ(joined.merges, 1) << Describe(joined);
  const auto split = SegmentScene(scene, true);
  EXPECT_EQ(split.found, 2) << Describe(split);
  EXPECT_EQ(split.merges, 0) << Describe(split);
  EXPECT_LE(split.num_segments(), 3) << Describe(split);
}

TEST(ConcaveSplitTest, OneConvexStoneWithNoiseStaysWhole) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto scene =
        Scene({Obj{Obj::Kind::kEllipsoid, {0.0f, 0.0f}, 0.5f, {0.10f, 0.07f, 0.05f}}}, 0.003, seed);
    const auto split = SegmentScene(scene, true);
    EXPECT_EQ(split.found, 1) << Describe(split);
    EXPECT_EQ(split.num_segments(), 1) << Describe(split);
  }
}

// A stone lying on gravel relief: pebbles 1.5-3 cm across and 4-14 mm high (most below the 1 cm
// ground margin; the crests above it, some touching the stone, come out as segments of their
// own) packed around and under the stone, 3 mm depth noise. The stone's base meets the bumps in
// concave creases; the split must not cut the stone itself into pieces. Only the stone is scored
// (pebble pixels count as background).
testing::SyntheticScene StoneOnGravel(std::uint64_t seed) {
  std::vector<Obj> objects;
  objects.push_back(Obj{Obj::Kind::kEllipsoid, {0.0f, 0.0f}, 0.4f, {0.08f, 0.06f, 0.045f}, 0.004f});
  std::uint64_t state = seed * 0x9E3779B97F4A7C15ull;
  const auto uniform = [&](float lo, float hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<float>(state >> 40) / static_cast<float>(1 << 24);
  };
  for (float y = -0.12f; y <= 0.12f; y += 0.02f) {
    for (float x = -0.14f; x <= 0.14f; x += 0.02f) {
      const float d = uniform(0.015f, 0.03f);
      objects.push_back(Obj{Obj::Kind::kEllipsoid,
                            {x + uniform(-0.006f, 0.006f), y + uniform(-0.006f, 0.006f)},
                            uniform(-1.5f, 1.5f),
                            {d, d * uniform(0.7f, 1.0f), uniform(0.004f, 0.014f)}});
    }
  }
  auto scene = Scene(std::move(objects), 0.003, seed);
  for (std::uint16_t& l : scene.labels) l = l == 1 ? 1 : 0;
  return scene;
}

TEST(ConcaveSplitTest, OneStoneOnGravelReliefStaysWhole) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto scene = StoneOnGravel(seed);
    const auto joined = SegmentScene(scene, false);
    const auto split = SegmentScene(scene, true);
    EXPECT_EQ(joined.found, 1) << "seed " << seed << ": " << Describe(joined);
    EXPECT_EQ(split.found, 1) << "seed " << seed << ": " << Describe(split);
    EXPECT_EQ(split.fragmented, 0) << "seed " << seed << ": " << Describe(split);
    EXPECT_EQ(split.false_pieces, 0) << "seed " << seed << ": " << Describe(split);
  }
}

TEST(ConcaveSplitTest, OneBoxWithStrongNoiseStaysWhole) {
  // Depth noise of 6 mm, as the far stereo camera S_L gives at 1.2 m.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto scene =
        Scene({Obj{Obj::Kind::kBox, {0.0f, 0.0f}, 0.4f, {0.10f, 0.08f, 0.06f}}}, 0.006, seed);
    const auto split = SegmentScene(scene, true);
    EXPECT_EQ(split.found, 1) << Describe(split);
    EXPECT_EQ(split.fragmented, 0) << Describe(split);
  }
}

TEST(ConcaveSplitTest, FocalLengthFromTheCloud) {
  const auto scene = Scene({});
  EXPECT_NEAR(detail::EstimateFocalPx(scene.cloud_C), scene.intrinsics.fx,
              0.01 * scene.intrinsics.fx);
  PointCloud empty;
  EXPECT_EQ(detail::EstimateFocalPx(empty), 0.0f);
}

}  // namespace
}  // namespace pushgrasp
