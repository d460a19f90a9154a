#include "pushgrasp/core/types.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pushgrasp {
namespace {

void Require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string(field) + " " + what);
}

}  // namespace

void CameraIntrinsics::Validate() const {
  Require(width > 0, "intrinsics.width", "must be > 0, got " + std::to_string(width));
  Require(height > 0, "intrinsics.height", "must be > 0, got " + std::to_string(height));
  Require(std::isfinite(fx) && fx > 0, "intrinsics.fx", "must be finite and > 0");
  Require(std::isfinite(fy) && fy > 0, "intrinsics.fy", "must be finite and > 0");
  Require(std::isfinite(cx), "intrinsics.cx", "must be finite");
  Require(std::isfinite(cy), "intrinsics.cy", "must be finite");
}

void PointCloud::Validate() const {
  Require(width >= 0 && height >= 0, "cloud", "dimensions must be >= 0");
  Require(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) == points.size(),
          "cloud",
          "width * height (" + std::to_string(width) + " x " + std::to_string(height) +
              ") does not match its " + std::to_string(points.size()) + " points");
}

Plane TransformPlane(const Eigen::Isometry3f& X_AB, const Plane& plane_B) {
  Plane plane_A;
  plane_A.normal = X_AB.linear() * plane_B.normal;
  plane_A.d = plane_B.d - plane_A.normal.dot(X_AB.translation());
  return plane_A;
}

Eigen::Isometry3f PlaneFrame(const Plane& plane_F) {
  const Eigen::Vector3f z = plane_F.normal.normalized();
  Eigen::Vector3f ref = Eigen::Vector3f::UnitX();
  if (std::abs(z.dot(ref)) > 0.9f) ref = Eigen::Vector3f::UnitY();
  const Eigen::Vector3f x = (ref - z.dot(ref) * z).normalized();
  Eigen::Isometry3f X_FP = Eigen::Isometry3f::Identity();
  X_FP.linear().col(0) = x;
  X_FP.linear().col(1) = z.cross(x);
  X_FP.linear().col(2) = z;
  X_FP.translation() = -plane_F.d * z;
  return X_FP;
}

void DepthToCloud(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                  PointCloud* cloud_C) {
  const DepthImageView view{depth.width, depth.height, depth.depth_m};
  DepthToCloud(view, intrinsics, cloud_C);
}

void DepthToCloud(const DepthImageView& depth, const CameraIntrinsics& intrinsics,
                  PointCloud* cloud_C) {
  intrinsics.Validate();
  if (depth.width != intrinsics.width || depth.height != intrinsics.height) {
    throw std::invalid_argument("depth image is " + std::to_string(depth.width) + "x" +
                                std::to_string(depth.height) + " but the intrinsics are for " +
                                std::to_string(intrinsics.width) + "x" +
                                std::to_string(intrinsics.height));
  }
  if (depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    throw std::invalid_argument("depth image holds " + std::to_string(depth.depth_m.size()) +
                                " values, not width * height");
  }
  cloud_C->width = depth.width;
  cloud_C->height = depth.height;
  cloud_C->points.resize(depth.depth_m.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inv_fx = static_cast<float>(1.0 / intrinsics.fx);
  const float inv_fy = static_cast<float>(1.0 / intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx);
  const float cy = static_cast<float>(intrinsics.cy);
  for (int v = 0; v < depth.height; ++v) {
    const float ry = (static_cast<float>(v) - cy) * inv_fy;
    const float* row = depth.depth_m.data() + static_cast<std::size_t>(v) * depth.width;
    Eigen::Vector3f* out = cloud_C->points.data() + static_cast<std::size_t>(v) * depth.width;
    for (int u = 0; u < depth.width; ++u) {
      const float z = row[u];
      if (IsValidDepth(z)) {
        out[u] = {(static_cast<float>(u) - cx) * inv_fx * z, ry * z, z};
      } else {
        out[u] = {nan, nan, nan};
      }
    }
  }
}

std::optional<CameraIntrinsics> FitIntrinsics(const PointCloud& cloud_C) {
  if (!cloud_C.organized() || cloud_C.size() != static_cast<std::size_t>(cloud_C.width) *
                                                    static_cast<std::size_t>(cloud_C.height)) {
    return std::nullopt;
  }
  // Normal equations of [t 1] * [f c]^T = pixel, per axis.
  Eigen::Matrix2d Ax = Eigen::Matrix2d::Zero(), Ay = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bx = Eigen::Vector2d::Zero(), by = Eigen::Vector2d::Zero();
  int n = 0;
  const int step = std::max(1, cloud_C.height / 120);
  for (int v = 0; v < cloud_C.height; v += step) {
    for (int u = 0; u < cloud_C.width; u += step) {
      const Eigen::Vector3f& p = cloud_C.points[static_cast<std::size_t>(v) * cloud_C.width + u];
      if (!(std::isfinite(p.x()) && std::isfinite(p.y()) && p.z() > 0)) continue;
      const Eigen::Vector2d tx(p.x() / p.z(), 1.0), ty(p.y() / p.z(), 1.0);
      Ax += tx * tx.transpose();
      bx += tx * u;
      Ay += ty * ty.transpose();
      by += ty * v;
      ++n;
    }
  }
  if (n < 16 || std::abs(Ax.determinant()) < 1e-12 || std::abs(Ay.determinant()) < 1e-12) {
    return std::nullopt;
  }
  const Eigen::Vector2d sx = Ax.ldlt().solve(bx), sy = Ay.ldlt().solve(by);
  CameraIntrinsics k{cloud_C.width, cloud_C.height, sx(0), sy(0), sx(1), sy(1)};
  if (!(k.fx > 0 && k.fy > 0 && std::isfinite(k.cx) && std::isfinite(k.cy))) return std::nullopt;
  return k;
}

}  // namespace pushgrasp
