#include "pushgrasp/sim/sim_camera.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "pushgrasp/core/perception/organized_segmenter.h"

namespace pushgrasp::sim {
namespace {

Simulation Settled(const std::string& preset, std::uint64_t seed) {
  ScenarioParams p = ScenarioPreset(preset);
  p.seed = seed;
  return Simulation::FromScenario(p);
}

TEST(SimCameraTest, StoneLabelsLieOnValidDepthAboveTheBed) {
  Simulation sim = Settled("pile", 3);
  for (const std::string& cam : CameraPresetNames()) {
    SimCamera camera(sim, CameraPreset(cam));
    const SimFrame f = camera.Capture(sim, 7);
    const CameraIntrinsics& K = f.intrinsics;
    int stone_px = 0, noisy_valid = 0, bed_px = 0;
    std::map<int, int> per_stone;
    for (int v = 0; v < K.height; ++v) {
      for (int u = 0; u < K.width; ++u) {
        const int i = v * K.width + u;
        if (f.labels[i] == kLabelBed) ++bed_px;
        if (f.labels[i] < kLabelStoneBase) continue;
        ++stone_px;
        ++per_stone[f.labels[i] - kLabelStoneBase];
        const float z = f.exact_depth.depth_m[i];
        ASSERT_TRUE(IsValidDepth(z)) << cam << " pixel " << u << "," << v;
        const Eigen::Vector3d p_W =
            f.X_WC * Eigen::Vector3d((u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z);
        const double bed = sim.spec().bed.HeightAt(sim.spec().params.bed, p_W.x(), p_W.y());
        EXPECT_GT(p_W.z(), bed - 0.002) << cam << " pixel " << u << "," << v;
        noisy_valid += IsValidDepth(f.depth.depth_m[i]) ? 1 : 0;
      }
    }
    EXPECT_GT(bed_px, K.width * K.height / 4) << cam;
    EXPECT_EQ(static_cast<int>(per_stone.size()), sim.num_stones()) << cam << ": a stone unseen";
    EXPECT_GT(noisy_valid, 0.8 * stone_px) << cam;
    std::printf(
        "%-3s %dx%d: %d stone pixels, %.1f %% valid after noise, render %.1f ms, noise "
        "%.1f ms\n",
        cam.c_str(), K.width, K.height, stone_px, 100.0 * noisy_valid / stone_px, f.render_ms,
        f.noise_ms);
  }
}

TEST(SimCameraTest, SameSeedSameFrameOtherSeedOtherFrame) {
  auto frame = [](std::uint64_t scenario_seed, std::uint64_t noise_seed) {
    Simulation sim = Settled("pile", scenario_seed);
    SimCamera camera(sim, CameraPreset("S_M"));
    return std::pair(camera.Capture(sim, noise_seed), sim.Truth());
  };
  const auto [a, ta] = frame(5, 1);
  const auto [b, tb] = frame(5, 1);
  EXPECT_EQ(a.depth.depth_m, b.depth.depth_m);
  EXPECT_EQ(a.labels, b.labels);
  ASSERT_EQ(ta.stones.size(), tb.stones.size());
  for (std::size_t i = 0; i < ta.stones.size(); ++i)
    EXPECT_TRUE(ta.stones[i].X_WS.matrix() == tb.stones[i].X_WS.matrix()) << i;
  const auto [c, tc] = frame(6, 1);
  EXPECT_NE(a.exact_depth.depth_m, c.exact_depth.depth_m);
  EXPECT_NE(ta.stones[0].X_WS.translation(), tc.stones[0].X_WS.translation());
  const auto [d, td] = frame(5, 2);
  EXPECT_EQ(a.exact_depth.depth_m, d.exact_depth.depth_m);
  EXPECT_NE(a.depth.depth_m, d.depth.depth_m);
}

// Object-level recall of S1 (organized backend, default params) on scatter with S_M: a stone is
// found when some segment overlaps its visible, validly measured pixels with IoU >= 0.5.
TEST(SimCameraTest, DetectFindsScatteredStonesWithS_M) {
  int stones = 0, found = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Simulation sim = Settled("scatter", seed);
    SimCamera camera(sim, CameraPreset("S_M"));
    const SimFrame f = camera.Capture(sim, DeriveSeed(seed, 0xca3e7a));
    PointCloud cloud;
    DepthToCloud(f.depth, f.intrinsics, &cloud);
    OrganizedSegmenter segmenter;
    SegmentationResult result;
    segmenter.Segment(cloud, std::nullopt, &result);
    ASSERT_EQ(result.status, SegmentationStatus::kOk);
    const int n_seg = static_cast<int>(result.segments.size());
    int found_here = 0;
    std::string missed;
    for (int s = 0; s < sim.num_stones(); ++s) {
      const std::uint16_t label = static_cast<std::uint16_t>(kLabelStoneBase + s);
      std::vector<int> inter(n_seg + 1, 0), seg_size(n_seg + 1, 0);
      int truth = 0;
      for (std::size_t i = 0; i < f.labels.size(); ++i) {
        const int k = result.labels[i];
        if (k > 0) ++seg_size[k];
        if (f.labels[i] != label || !IsValidDepth(f.depth.depth_m[i])) continue;
        ++truth;
        if (k > 0) ++inter[k];
      }
      double best = 0;
      for (int k = 1; k <= n_seg; ++k)
        best = std::max(best, inter[k] / static_cast<double>(truth + seg_size[k] - inter[k]));
      if (best >= 0.5) {
        ++found_here;
      } else {
        char buf[96];
        std::snprintf(buf, sizeof buf, " stone %d (%.0f mm, %d px, IoU %.2f)", s,
                      1000 * MaxExtent(sim.spec().stones[s].vertices), truth, best);
        missed += buf;
      }
    }
    std::printf("seed %2d: %d / %d found, %d segments%s%s\n", static_cast<int>(seed), found_here,
                sim.num_stones(), n_seg, missed.empty() ? "" : "; missed", missed.c_str());
    stones += sim.num_stones();
    found += found_here;
  }
  const double recall = static_cast<double>(found) / stones;
  std::printf("object-level recall: %d / %d = %.3f\n", found, stones, recall);
  EXPECT_GE(recall, 0.95);
}

}  // namespace
}  // namespace pushgrasp::sim
