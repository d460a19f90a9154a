#include "pushgrasp/sim/renderer.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "pushgrasp/sim/camera_model.h"
#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {
namespace {

// A floor plane, a box at a known place and a hidden-group sphere in front of the camera.
constexpr const char* kScene = R"(
<mujoco>
  <visual><global offwidth="640" offheight="480"/><quality offsamples="0"/></visual>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <geom name="box" type="box" pos="0.2 0.1 0.05" size="0.05 0.05 0.05"/>
    <geom name="hidden" type="sphere" pos="0 0 0.5" size="0.05" group="3"/>
  </worldbody>
</mujoco>)";

CameraIntrinsics Intrinsics(int w, int h, double f) {
  return {w, h, f, f, 0.5 * (w - 1), 0.5 * (h - 1)};
}

// Camera 1 m above the floor looking straight down, image x along +x of the world.
Eigen::Isometry3d DownCamera(double height) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X.translation() = Eigen::Vector3d(0, 0, height);
  return X;
}

TEST(DepthRendererTest, FlatPlaneHasExactMetricDepthAndTheBoxIsWhereItShouldBe) {
  ModelPtr m = LoadMjcf(kScene);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  DepthRenderer r(m.get());
  const CameraIntrinsics K = Intrinsics(320, 240, 262.0);
  DepthImage depth;
  std::vector<int> ids;
  r.Render(m.get(), d.get(), K, DownCamera(1.0), &depth, &ids);
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");
  const int box = mj_name2id(m.get(), mjOBJ_GEOM, "box");
  double max_err = 0;
  int n_box = 0, n_floor = 0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const int i = v * K.width + u;
      // Pixel (u, v) meets the floor at x = (u - cx) / f, y = -(v - cy) / f and the box top
      // plane (0.9 m away) at 0.9 times that.
      const double x = (u - K.cx) / K.fx, y = -(v - K.cy) / K.fy;
      const bool on_box = std::abs(0.9 * x - 0.2) < 0.045 && std::abs(0.9 * y - 0.1) < 0.045;
      const bool off_box = (std::abs(x - 0.2) > 0.07 || std::abs(y - 0.1) > 0.07) &&
                           (std::abs(0.9 * x - 0.2) > 0.07 || std::abs(0.9 * y - 0.1) > 0.07);
      if (on_box) {
        ++n_box;
        EXPECT_EQ(ids[i], box);
        max_err = std::max(max_err, std::abs(depth.depth_m[i] - 0.9));
      } else if (off_box) {
        ++n_floor;
        ASSERT_EQ(ids[i], floor) << u << "," << v;
        max_err = std::max(max_err, std::abs(depth.depth_m[i] - 1.0));
      }
    }
  }
  EXPECT_GT(n_box, 100);
  EXPECT_GT(n_floor, 10000);
  EXPECT_LT(max_err, 1e-4);
}

// A rendered floor at 0.8 m and 1.2 m: exact metric depth everywhere, and each camera model's
// measured noise on it matches its stated sigma within 20 %.
TEST(DepthRendererTest, RenderedPlaneHasMetricDepthAndEachCamerasNoise) {
  ModelPtr m = LoadMjcf(R"(
<mujoco>
  <visual><global offwidth="640" offheight="480"/><quality offsamples="0"/></visual>
  <worldbody><geom name="floor" type="plane" size="5 5 0.1"/></worldbody>
</mujoco>)");
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  DepthRenderer r(m.get());
  for (const std::string& name : CameraPresetNames()) {
    const CameraModelParams model = CameraPreset(name);
    const CameraIntrinsics K = model.Intrinsics();
    for (double z : {0.8, 1.2}) {
      DepthImage exact;
      std::vector<int> ids;
      r.Render(m.get(), d.get(), K, DownCamera(z), &exact, &ids);
      double max_err = 0;
      for (float e : exact.depth_m) max_err = std::max(max_err, std::abs(e - z));
      EXPECT_LT(max_err, 1e-4) << name << " at " << z;
      const DepthImage noisy = ApplyDepthNoise(exact, K, model, 17);
      const double sigma = model.DepthSigma(z);
      double s = 0, s2 = 0;
      int n = 0;
      for (std::size_t i = 0; i < exact.depth_m.size(); ++i) {
        const double e = noisy.depth_m[i] - exact.depth_m[i];
        if (!IsValidDepth(noisy.depth_m[i]) || std::abs(e) > 6 * sigma) continue;  // speckle
        s += e, s2 += e * e, ++n;
      }
      const double measured = std::sqrt(s2 / n - (s / n) * (s / n));
      EXPECT_NEAR(measured, sigma, 0.2 * sigma) << name << " at " << z;
      EXPECT_GT(n, 0.98 * K.width * K.height) << name << " at " << z;
    }
  }
}

TEST(DepthRendererTest, OffCentrePrincipalPointAndRenderTime) {
  ModelPtr m = LoadMjcf(kScene);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  DepthRenderer r(m.get());
  CameraIntrinsics K = Intrinsics(214, 160, 175.0);
  K.cx = 80.0;
  K.cy = 100.0;
  DepthImage depth;
  std::vector<int> ids;
  r.Render(m.get(), d.get(), K, DownCamera(1.0), &depth, &ids);
  // Row of y = 0.1 on the box top; its left edge x = 0.15 is at u = cx + f 0.15 / 0.9 on the
  // top and the floor meets the box side at u = cx + f 0.15.
  const int v = static_cast<int>(std::lround(K.cy - 0.1 / 0.9 * K.fy));
  const int u_top = static_cast<int>(std::lround(K.cx + 0.15 / 0.9 * K.fx));
  const int u_floor = static_cast<int>(std::lround(K.cx + 0.15 * K.fx));
  EXPECT_NEAR(depth.depth_m[v * K.width + u_top + 2], 0.9, 1e-4);
  EXPECT_NEAR(depth.depth_m[v * K.width + u_floor - 2], 1.0, 1e-4);
  EXPECT_GT(depth.depth_m[v * K.width + u_top - 2], 0.9);  // the side wall, seen obliquely
  for (auto [w, h, f] : {std::tuple{640, 480, 525.0}, {320, 240, 262.0}, {214, 160, 175.0}}) {
    const CameraIntrinsics Ki = Intrinsics(w, h, f);
    const auto t0 = std::chrono::steady_clock::now();
    constexpr int kFrames = 5;
    for (int k = 0; k < kFrames; ++k) r.Render(m.get(), d.get(), Ki, DownCamera(1.0), &depth, &ids);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        kFrames;
    std::printf("render %dx%d: %.1f ms per frame\n", w, h, ms);
  }
}

TEST(DepthRendererTest, RejectsNonSquarePixelsAndOversizedImages) {
  ModelPtr m = LoadMjcf(kScene);
  DataPtr d(mj_makeData(m.get()));
  DepthRenderer r(m.get());
  DepthImage depth;
  std::vector<int> ids;
  CameraIntrinsics K = Intrinsics(320, 240, 262.0);
  K.fy = 300;
  EXPECT_THROW(r.Render(m.get(), d.get(), K, DownCamera(1), &depth, &ids), std::invalid_argument);
  EXPECT_THROW(r.Render(m.get(), d.get(), Intrinsics(1280, 960, 1000), DownCamera(1), &depth, &ids),
               std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp::sim
