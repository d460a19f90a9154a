#pragma once
// Synthetic depth scenes built in code, for tests and benchmarks: a camera looking down at a tilted
// support plane with boxes and half-ellipsoid "stones" standing on it, ray-cast exactly, then depth
// noise and flying-pixel outliers. Everything comes from the seed.

#include <cstdint>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::testing {

struct SyntheticObject {
  enum class Kind { kBox, kEllipsoid };
  Kind kind = Kind::kBox;
  Eigen::Vector2f center_P = Eigen::Vector2f::Zero();  ///< footprint centre in the plane frame
  float yaw = 0.0f;                                    ///< rad, of the length axis
  Eigen::Vector3f size = {0.05f, 0.04f, 0.03f};        ///< [l, w, h] metres (ellipsoid: diameters
                                                       ///< l, w and height h of the upper half)
  float base_m = 0.0f;  ///< height of its bottom above the plane (an object lying on another)
};

struct SyntheticSceneParams {
  int width = 640;
  int height = 480;
  double hfov_rad = 1.0;     ///< horizontal field of view (~57 deg, Kinect-like)
  double distance_m = 0.8;   ///< camera to plane along the optical axis
  double tilt_rad = 0.26;    ///< plane normal vs. the optical axis (15 deg)
  int num_objects = 10;      ///< placed at random, separated by min_gap_m
  double min_size_m = 0.03;  ///< object extents drawn in [min_size_m, max_size_m]
  double max_size_m = 0.08;
  double min_gap_m = 0.04;        ///< footprint clearance between objects (between the
                                  ///< discs enclosing the footprints, so at least this)
  double area_m = 0.5;            ///< objects placed in a square of this side around the
                                  ///< point of the plane on the optical axis
  double noise_sigma_m = 0.001;   ///< Gaussian depth noise
  double flying_fraction = 0.01;  ///< fraction of valid pixels pushed along their ray
  double flying_sigma_m = 0.05;   ///< by a Gaussian of this sigma
  std::uint64_t seed = 1;
  /// Objects placed by hand instead of at random (then num_objects is ignored).
  std::vector<SyntheticObject> objects;
};

struct SyntheticScene {
  CameraIntrinsics intrinsics;
  DepthImage depth;        ///< with noise and outliers
  PointCloud cloud_C;      ///< depth back-projected, organized
  Plane plane_C;           ///< true support plane in the camera frame
  Eigen::Isometry3f X_CP;  ///< PlaneFrame(plane_C)
  std::vector<SyntheticObject> objects;
  /// Per pixel: 0 = plane (or nothing), k = object k-1 (1-based), before noise.
  std::vector<std::uint16_t> labels;
};

SyntheticScene MakeSyntheticScene(const SyntheticSceneParams& params);

}  // namespace pushgrasp::testing
