#pragma once
// The paper's four depth cameras and their noise models, as pure functions over an exact depth
// image (testable without OpenGL).
//
//   name  sensor                              image    fps  f [px]  baseline  sigma_d [px]
//   A     PrimeSense Carmine 1.09 (active)    640x480  30   572     0.075 m   0.08, 1/8 px steps
//   S_H   Roboception rc_visard 65 (stereo)   640x480   3   543     0.065 m   0.06
//   S_M   rc_visard 65, medium                320x240  15   271.5   0.065 m   0.06
//   S_L   rc_visard 65, low                   214x160  25   181     0.065 m   0.06
//
// Depth noise (every camera): depth comes from a disparity d = f b / z; the disparity is
// perturbed by a Gaussian of sigma_d pixels, so sigma_z = z^2 sigma_d / (f b), growing with z^2,
// and larger at lower resolution (smaller f): at 1 m, A 1.9 mm (2.0 mm with quantisation),
// S_H 1.7 mm, S_M 3.4 mm, S_L 5.1 mm. The disparity error is spatially correlated like the
// matching window of a real sensor: a white Gaussian field averaged over a (2r+1)^2 box and
// rescaled to unit variance. The active camera reports disparity in 1/8 pixel steps, so its depth
// comes in structured-light-like layers (~3 mm apart at 1 m). Per-pixel effects on top:
//   - missing pixels at depth discontinuities: at a jump larger than edge_jump_rel * z, the
//     background pixels within edge_band_px of the foreground lie in the stereo occlusion (or the
//     projector's shadow) and are dropped with probability edge_dropout; so are pixels next to
//     nothing (no return at all);
//   - flying pixels: a foreground pixel at a jump is, with probability flying_prob, moved to a
//     random depth between its own and the far side of the jump (mixed foreground/background);
//   - steep surfaces: pixels whose surface normal is more than steep_start_rad away from the
//     viewing ray are dropped with a probability rising linearly to 1 at steep_max_rad;
//   - speckle: a fraction speckle_prob of the valid pixels gets an outlier depth error of
//     speckle_sigma_m (half of them are dropped instead);
//   - range: depth outside [min_range_m, max_range_m] is invalid.
// Everything is drawn from the seed: the same seed and image give the same noisy image.

#include <cstdint>
#include <string>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::sim {

struct CameraModelParams {
  std::string name = "S_M";
  bool active = false;  ///< structured light (quantised disparity) vs passive stereo
  int width = 320;      ///< pixels, > 0
  int height = 240;
  double hfov_rad = 1.0647;          ///< horizontal field of view (61 deg), in (0, pi)
  double fps = 15.0;                 ///< frame rate, > 0
  double baseline_m = 0.065;         ///< > 0
  double disparity_sigma_px = 0.06;  ///< >= 0
  double disparity_step_px = 0.0;    ///< quantisation step of the disparity, 0 = none, >= 0
  int correlation_radius_px = 2;     ///< radius of the noise's box correlation, >= 0
  double min_range_m = 0.2;          ///< > 0
  double max_range_m = 3.0;          ///< > min_range_m
  double edge_jump_rel = 0.02;       ///< discontinuity: neighbour depth differs by > this * z
  int edge_band_px = 1;              ///< >= 0
  double edge_dropout = 0.5;         ///< probability, [0, 1]
  double flying_prob = 0.3;          ///< probability, [0, 1]
  double steep_start_rad = 1.22;     ///< 70 deg, in [0, pi/2]
  double steep_max_rad = 1.45;       ///< 83 deg, in [steep_start_rad, pi/2]
  double speckle_prob = 0.002;       ///< probability, [0, 1]
  double speckle_sigma_m = 0.03;     ///< >= 0

  /// Throws std::invalid_argument naming the field.
  void Validate() const;
  /// Focal length in pixels (square pixels): width / 2 / tan(hfov / 2).
  double focal_px() const;
  /// Centred pinhole intrinsics, cx = (width - 1) / 2, cy = (height - 1) / 2.
  CameraIntrinsics Intrinsics() const;
  /// The model's depth standard deviation at distance z (metres), quantisation included:
  /// z^2 sqrt(sigma_d^2 + step^2 / 12) / (f b).
  double DepthSigma(double z_m) const;
};

/// A (the active camera), S_H, S_M or S_L; throws std::invalid_argument for other names.
CameraModelParams CameraPreset(const std::string& name);
std::vector<std::string> CameraPresetNames();

/// Applies the camera model to an exact depth image (metres, 0 = nothing) with the intrinsics it
/// was rendered with. Pure function of its inputs. Throws std::invalid_argument for mismatched
/// sizes or invalid params.
DepthImage ApplyDepthNoise(const DepthImage& exact, const CameraIntrinsics& K,
                           const CameraModelParams& model, std::uint64_t seed);

}  // namespace pushgrasp::sim
