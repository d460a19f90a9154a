#include "pushgrasp/sim/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

namespace pushgrasp::sim {
namespace {

DepthImage Constant(const CameraIntrinsics& K, float z) {
  return {K.width, K.height, std::vector<float>(static_cast<std::size_t>(K.width) * K.height, z)};
}

// Standard deviation of noisy - exact over the valid pixels, ignoring speckle outliers (> 6 sigma).
double MeasuredSigma(const DepthImage& exact, const DepthImage& noisy, double sigma) {
  double s = 0, s2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < exact.depth_m.size(); ++i) {
    if (!IsValidDepth(noisy.depth_m[i])) continue;
    const double e = noisy.depth_m[i] - exact.depth_m[i];
    if (std::abs(e) > 6 * sigma) continue;
    s += e;
    s2 += e * e;
    ++n;
  }
  const double mean = s / n;
  return std::sqrt(s2 / n - mean * mean);
}

TEST(CameraModelTest, PresetsAreThePapersCameras) {
  const auto a = CameraPreset("A"), h = CameraPreset("S_H"), m = CameraPreset("S_M"),
             l = CameraPreset("S_L");
  EXPECT_TRUE(a.active);
  EXPECT_EQ(std::tuple(a.width, a.height, a.fps), std::tuple(640, 480, 30.0));
  EXPECT_EQ(std::tuple(h.width, h.height, h.fps), std::tuple(640, 480, 3.0));
  EXPECT_EQ(std::tuple(m.width, m.height, m.fps), std::tuple(320, 240, 15.0));
  EXPECT_EQ(std::tuple(l.width, l.height, l.fps), std::tuple(214, 160, 25.0));
  EXPECT_NEAR(a.focal_px(), 572.0, 1e-9);
  // Lower stereo resolution, more depth noise; the stereo camera is noisier than A at S_M.
  EXPECT_LT(h.DepthSigma(1.0), m.DepthSigma(1.0));
  EXPECT_LT(m.DepthSigma(1.0), l.DepthSigma(1.0));
  EXPECT_LT(a.DepthSigma(1.0), m.DepthSigma(1.0));
  // sigma_z = z^2 sigma_d / (f b): quadratic in z.
  EXPECT_NEAR(m.DepthSigma(2.0) / m.DepthSigma(1.0), 4.0, 1e-12);
  EXPECT_NEAR(m.DepthSigma(1.0), 0.06 / (m.focal_px() * 0.065), 1e-12);
  EXPECT_THROW(CameraPreset("B"), std::invalid_argument);
}

TEST(CameraModelTest, MeasuredNoiseOnAFlatPlaneMatchesTheModelAt08And12m) {
  for (const std::string& name : CameraPresetNames()) {
    const CameraModelParams m = CameraPreset(name);
    const CameraIntrinsics K = m.Intrinsics();
    for (double z : {0.8, 1.2}) {
      const DepthImage exact = Constant(K, static_cast<float>(z));
      const DepthImage noisy = ApplyDepthNoise(exact, K, m, 11);
      const double expected = m.DepthSigma(z);
      const double measured = MeasuredSigma(exact, noisy, expected);
      std::printf("%-3s z %.1f m: sigma model %.2f mm, measured %.2f mm\n", name.c_str(), z,
                  1e3 * expected, 1e3 * measured);
      EXPECT_NEAR(measured, expected, 0.2 * expected) << name << " at " << z;
    }
  }
}

TEST(CameraModelTest, ActiveCameraQuantisesDisparity) {
  const CameraModelParams m = CameraPreset("A");
  const CameraIntrinsics K = m.Intrinsics();
  const DepthImage noisy = ApplyDepthNoise(Constant(K, 1.0f), K, m, 3);
  std::set<float> values(noisy.depth_m.begin(), noisy.depth_m.end());
  const double fb = K.fx * m.baseline_m;
  int off_grid = 0;
  for (float z : values) {
    if (!IsValidDepth(z)) continue;
    const double steps = fb / z / m.disparity_step_px;
    if (std::abs(steps - std::round(steps)) > 1e-3) ++off_grid;
  }
  // Only the speckle outliers leave the disparity grid.
  EXPECT_LT(off_grid, 0.002 * K.width * K.height);
  EXPECT_LT(values.size(), 50u + off_grid);
}

TEST(CameraModelTest, SteepSurfacesLosePixels) {
  const CameraModelParams m = CameraPreset("S_M");
  const CameraIntrinsics K = m.Intrinsics();
  // A plane through (0, 0, 1) tilted by `tilt` about the camera's y axis: z(u) = 1 / (1 - tan * x).
  auto valid_fraction = [&](double tilt) {
    DepthImage d = Constant(K, 0);
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u)
        d.depth_m[v * K.width + u] =
            static_cast<float>(1.0 / (1.0 - std::tan(tilt) * (u - K.cx) / K.fx));
    const DepthImage noisy = ApplyDepthNoise(d, K, m, 5);
    int n = 0, c = 0;
    for (int v = 0; v < K.height; ++v) {
      const int u = static_cast<int>(K.cx);  // the central column: incidence == tilt
      for (int du = -3; du <= 3; ++du, ++c) n += IsValidDepth(noisy.depth_m[v * K.width + u + du]);
    }
    return static_cast<double>(n) / c;
  };
  EXPECT_GT(valid_fraction(0.3), 0.98);
  EXPECT_LT(valid_fraction(1.5), 0.02);
}

TEST(CameraModelTest, JumpsDropBackgroundPixelsAndMakeFlyingOnes) {
  CameraModelParams m = CameraPreset("S_H");
  m.speckle_prob = 0;
  const CameraIntrinsics K = m.Intrinsics();
  DepthImage d = Constant(K, 1.2f);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width / 2; ++u) d.depth_m[v * K.width + u] = 0.8f;
  const DepthImage noisy = ApplyDepthNoise(d, K, m, 9);
  const int edge = K.width / 2;
  int bg_dropped = 0, fg_flying = 0, interior_dropped = 0;
  for (int v = 0; v < K.height; ++v) {
    bg_dropped += !IsValidDepth(noisy.depth_m[v * K.width + edge]);
    const float fg = noisy.depth_m[v * K.width + edge - 1];
    fg_flying += IsValidDepth(fg) && fg > 0.85f && fg < 1.15f;
    interior_dropped += !IsValidDepth(noisy.depth_m[v * K.width + 40]);
  }
  EXPECT_NEAR(bg_dropped, m.edge_dropout * K.height, 0.15 * K.height);
  EXPECT_GT(fg_flying, 0.5 * m.flying_prob * K.height);
  EXPECT_EQ(interior_dropped, 0);
}

TEST(CameraModelTest, DeterministicInTheSeedAndRangeLimited) {
  const CameraModelParams m = CameraPreset("S_L");
  const CameraIntrinsics K = m.Intrinsics();
  const DepthImage exact = Constant(K, 1.0f);
  EXPECT_EQ(ApplyDepthNoise(exact, K, m, 1).depth_m, ApplyDepthNoise(exact, K, m, 1).depth_m);
  EXPECT_NE(ApplyDepthNoise(exact, K, m, 1).depth_m, ApplyDepthNoise(exact, K, m, 2).depth_m);
  const DepthImage too_far = ApplyDepthNoise(Constant(K, 5.0f), K, m, 1);
  for (float z : too_far.depth_m) ASSERT_FALSE(IsValidDepth(z));
  const DepthImage nothing = ApplyDepthNoise(Constant(K, 0.0f), K, m, 1);
  for (float z : nothing.depth_m) ASSERT_FALSE(IsValidDepth(z));
}

TEST(CameraModelTest, ValidateNamesTheField) {
  CameraModelParams m;
  m.baseline_m = 0;
  try {
    m.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.baseline_m"), std::string::npos);
  }
  m = {};
  m.steep_max_rad = 0.5;
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  const CameraIntrinsics K = CameraPreset("S_M").Intrinsics();
  DepthImage wrong{10, 10, std::vector<float>(100, 1.0f)};
  EXPECT_THROW(ApplyDepthNoise(wrong, K, CameraPreset("S_M"), 1), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::sim
