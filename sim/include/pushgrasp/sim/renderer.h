#pragma once
// Offscreen OpenGL rendering of exact metric depth and per-pixel geom ids with MuJoCo's renderer on
// OSMesa (software, no display). Pinhole intrinsics are reproduced exactly by setting the OpenGL
// frustum from them (square pixels, fx == fy); multisampling is off (the model's offsamples=0), so
// depth matches ray casting to about 0.01 mm except on silhouette pixels.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "pushgrasp/core/types.h"

struct mjModel_;
struct mjData_;

namespace pushgrasp::sim {

/// Near and far clipping distances of the depth render (metres along the optical axis).
inline constexpr double kRenderNear = 0.05;
inline constexpr double kRenderFar = 10.0;

/// Owns one OSMesa context; each Render makes it current on the calling thread, so use a renderer
/// from one thread at a time (one renderer per thread for parallel rendering).
class DepthRenderer {
 public:
  /// Creates an OSMesa context and MuJoCo's render context for `m` (uploads its meshes and
  /// heightfields; a renderer serves only the model it was made for). The model's offscreen buffer
  /// (visual/global offwidth x offheight) bounds the image size. Throws std::runtime_error.
  explicit DepthRenderer(const mjModel_* m);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  /// Renders from camera pose X_WC (optical frame: z forward, y down) with intrinsics K (fx == fy
  /// within 1e-6 relative). depth: metres along z, 0 where nothing lies within [near, far];
  /// geom_ids: the MuJoCo geom seen at each pixel, -1 for none. Rows top-down (row 0 = v = 0).
  /// Geoms of group kHiddenGeomGroup are not drawn. Throws std::invalid_argument for bad K.
  void Render(const mjModel_* m, mjData_* d, const CameraIntrinsics& K,
              const Eigen::Isometry3d& X_WC, DepthImage* depth, std::vector<int>* geom_ids);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgrasp::sim
