#pragma once
// A simulated depth camera: renders a Simulation from a pose X_WC (the head camera; the robot
// issue moves it with the head), applies the camera model's noise, and labels every pixel.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "pushgrasp/core/types.h"
#include "pushgrasp/sim/camera_model.h"
#include "pushgrasp/sim/renderer.h"
#include "pushgrasp/sim/simulation.h"

namespace pushgrasp::sim {

struct SimFrame {
  CameraModelParams model;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  double time_s = 0.0;     ///< simulation time of the frame
  DepthImage depth;        ///< with the camera's noise (what the pipeline gets)
  DepthImage exact_depth;  ///< noise-free render
  /// Ground truth per pixel of the exact render, see Label (0 none, 1 bed, 2 boulder, 3 other,
  /// 100 + i stone i). Never an input to the pipeline's decisions.
  std::vector<std::uint16_t> labels;
  double render_ms = 0.0;  ///< wall time of the OpenGL render and readback
  double noise_ms = 0.0;   ///< wall time of the noise model
};

class SimCamera {
 public:
  /// Creates the GL context for the simulation's model. Throws std::invalid_argument for invalid
  /// model params, std::runtime_error if OpenGL is unavailable.
  SimCamera(const Simulation& sim, CameraModelParams model,
            const Eigen::Isometry3d& X_WC = HeadCameraPose());
  ~SimCamera();

  void set_pose(const Eigen::Isometry3d& X_WC) { X_WC_ = X_WC; }
  const Eigen::Isometry3d& pose() const { return X_WC_; }
  const CameraModelParams& model() const { return model_; }

  /// Renders the current state. The noise is drawn from `seed` (same state and seed, same frame).
  SimFrame Capture(Simulation& sim, std::uint64_t seed);

 private:
  CameraModelParams model_;
  Eigen::Isometry3d X_WC_;
  std::unique_ptr<DepthRenderer> renderer_;
  std::vector<int> geom_ids_;
};

}  // namespace pushgrasp::sim
