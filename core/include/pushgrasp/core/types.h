#pragma once
// Plain data types shared by every stage: camera intrinsics, depth images, point clouds, planes.
//
// Conventions (see docs/CONVENTIONS.md): SI units throughout (metres, radians, seconds). The camera
// frame C is the optical frame: x right, y down, z forward along the viewing ray. A pose is named
// X_AB: the pose of frame B expressed in frame A, so p_A = X_AB * p_B.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace pushgrasp {

/// Pinhole intrinsics of a depth camera (no distortion: depth images are rectified).
struct CameraIntrinsics {
  int width = 0;    ///< image width in pixels, > 0
  int height = 0;   ///< image height in pixels, > 0
  double fx = 0.0;  ///< focal length along x in pixels, > 0
  double fy = 0.0;  ///< focal length along y in pixels, > 0
  double cx = 0.0;  ///< principal point x in pixels
  double cy = 0.0;  ///< principal point y in pixels

  /// Throws std::invalid_argument naming the first field that is not finite or out of range.
  void Validate() const;
};

/// A depth image in metres, row-major. A pixel is invalid when it is 0, negative or not finite.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;  ///< width * height values
};

/// A depth image in metres held by someone else (a DepthImage, a numpy array, a driver's frame
/// buffer), read in place: row-major, width * height values, valid as long as that storage is.
struct DepthImageView {
  int width = 0;
  int height = 0;
  std::span<const float> depth_m;
};

/// A point cloud. Organized when height > 1: points[v * width + u] is pixel (u, v), and invalid
/// pixels hold NaN. Unorganized clouds have height == 1 and may still contain NaN points.
struct PointCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points;

  bool organized() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  /// Throws std::invalid_argument if width * height != points.size() or a dimension is negative.
  void Validate() const;
};

/// An oriented plane n·p + d = 0 with unit normal n. For a support plane seen by a camera, n points
/// toward the camera side (d > 0 in the camera frame), so signed distances are heights above it.
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0f;

  float SignedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
};

/// Expresses plane_B (given in frame B) in frame A.
Plane TransformPlane(const Eigen::Isometry3f& X_AB, const Plane& plane_B);

/// The support-plane frame P of a plane given in frame F: z along the plane normal, origin at the
/// projection of F's origin onto the plane, x along F's x axis projected onto the plane (or F's y
/// axis where x is nearly parallel to the normal). Returns X_FP.
Eigen::Isometry3f PlaneFrame(const Plane& plane_F);

/// True when a depth value is a valid measurement.
inline bool IsValidDepth(float z) { return z > 0.0f && z < 1e30f; }

/// Back-projects a depth image into an organized cloud in the camera frame (invalid pixels → NaN).
/// Reuses cloud_C's storage. Throws std::invalid_argument if the sizes of depth and intrinsics
/// differ or the intrinsics are invalid.
void DepthToCloud(const DepthImage& depth, const CameraIntrinsics& intrinsics, PointCloud* cloud_C);
/// The same on a view, reading the depth where it lies (no copy of it).
void DepthToCloud(const DepthImageView& depth, const CameraIntrinsics& intrinsics,
                  PointCloud* cloud_C);

/// Fits pinhole intrinsics to an organized cloud from its pixel grid: least squares on
/// u = fx * x / z + cx and v = fy * y / z + cy over the valid points. Returns nullopt for an
/// unorganized cloud, fewer than 16 valid points, or points that do not span the image.
std::optional<CameraIntrinsics> FitIntrinsics(const PointCloud& cloud_C);

}  // namespace pushgrasp
