// Steady-state frames allocate nothing: S1 (organized backend) and S2 reuse their buffers. Counts
// every global operator new of this test executable (a deterministic count, not a timing), which
// sanitizer builds cannot (testing/allocation_counter.h): there the tests are skipped.
#include <gtest/gtest.h>

#include <vector>

#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "testing/allocation_counter.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

testing::SyntheticScene Scene(int width, int height, std::uint64_t seed) {
  testing::SyntheticSceneParams p;
  p.width = width;
  p.height = height;
  p.noise_sigma_m = 0.002;
  p.flying_fraction = 0.02;
  p.seed = seed;
  return testing::MakeSyntheticScene(p);
}

class AllocationTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(AllocationTest, SteadyStateFrameAllocatesNothing) {
  if (!testing::AllocationCountingAvailable()) {
    GTEST_SKIP() << "allocation counting unavailable under sanitizers (their allocator stays)";
  }
  const auto [w, h] = GetParam();
  // Two noise realisations of one scene, like consecutive frames of a stream.
  testing::SyntheticSceneParams p;
  p.width = w;
  p.height = h;
  p.objects = Scene(w, h, 1).objects;
  p.noise_sigma_m = 0.002;
  p.flying_fraction = 0.02;
  p.seed = 100;
  const testing::SyntheticScene a = testing::MakeSyntheticScene(p);
  p.seed = 101;
  const testing::SyntheticScene b = testing::MakeSyntheticScene(p);
  OrganizedSegmenter segmenter;
  SegmentationResult seg;
  GraspWorkspace ws;
  GraspResult grasps;
  const GraspParams params;
  auto frame = [&](const testing::SyntheticScene& s) {
    segmenter.Segment(s.cloud_C, std::nullopt, &seg);
    GenerateHypotheses(seg, params, &ws, &grasps);
  };
  frame(a);
  frame(b);  // warm-up: buffers grow to the larger of the two frames
  for (const testing::SyntheticScene* s : {&a, &b, &a}) {
    const long before = testing::AllocationCount();
    frame(*s);
    EXPECT_EQ(testing::AllocationCount() - before, 0);
  }
  EXPECT_EQ(seg.status, SegmentationStatus::kOk);
  EXPECT_EQ(seg.segments.size(), a.objects.size());
  EXPECT_GT(grasps.hypotheses.size(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, AllocationTest,
                         ::testing::Values(std::pair{640, 480}, std::pair{320, 240},
                                           std::pair{214, 160}),
                         [](const auto& param_info) {
                           return std::to_string(param_info.param.first) + "x" +
                                  std::to_string(param_info.param.second);
                         });

}  // namespace
}  // namespace pushgrasp
