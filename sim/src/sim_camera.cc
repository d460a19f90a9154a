#include "pushgrasp/sim/sim_camera.h"

#include <chrono>

namespace pushgrasp::sim {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SimCamera::SimCamera(const Simulation& sim, CameraModelParams model, const Eigen::Isometry3d& X_WC)
    : model_(std::move(model)), X_WC_(X_WC) {
  model_.Validate();
  renderer_ = std::make_unique<DepthRenderer>(sim.model());
}

SimCamera::~SimCamera() = default;

SimFrame SimCamera::Capture(Simulation& sim, std::uint64_t seed) {
  SimFrame f;
  f.model = model_;
  f.intrinsics = model_.Intrinsics();
  f.X_WC = X_WC_;
  f.time_s = sim.time();
  auto t0 = std::chrono::steady_clock::now();
  renderer_->Render(sim.model(), sim.data(), f.intrinsics, X_WC_, &f.exact_depth, &geom_ids_);
  f.render_ms = MsSince(t0);
  const auto& geom_labels = sim.GeomLabels();
  f.labels.resize(geom_ids_.size());
  for (std::size_t i = 0; i < geom_ids_.size(); ++i) {
    const int g = geom_ids_[i];
    f.labels[i] = g >= 0 && g < static_cast<int>(geom_labels.size()) ? geom_labels[g]
                                                                     : std::uint16_t{kLabelNone};
  }
  t0 = std::chrono::steady_clock::now();
  f.depth = ApplyDepthNoise(f.exact_depth, f.intrinsics, model_, seed);
  f.noise_ms = MsSince(t0);
  return f;
}

}  // namespace pushgrasp::sim
