#pragma once
// Camera files: a small YAML of ours, and PCL's grabber XML (focal lengths, principal point,
// z_multiplication_factor; its image size is taken from the depth image).
//
// YAML format (all lengths in metres, pixels for intrinsics; unknown keys are errors):
//   width: 640                  # width and height: both or neither (then 0, as for XML)
//   height: 480
//   fx: 525.0
//   fy: 525.0
//   cx: 319.5
//   cy: 239.5
//   depth_scale: 0.001          # metres per depth-image unit (optional, default 0.001)
//   X_WC:                       # optional camera pose in the world frame
//     translation: [x, y, z]
//     quaternion: [w, x, y, z]

#include <filesystem>
#include <optional>

#include "pushgrasp/core/types.h"

namespace pushgrasp {

struct CameraInfo {
  CameraIntrinsics intrinsics;  ///< width/height are 0 when the file does not give them (XML)
  double depth_scale = 0.001;   ///< metres per unit of the depth image
  std::optional<Eigen::Isometry3d> X_WC;
};

/// Reads a YAML (.yaml/.yml) or grabber XML (.xml) camera file. Throws IoError for unreadable or
/// malformed files and ConfigError naming the field for missing or out-of-range values.
CameraInfo ReadCameraInfo(const std::filesystem::path& path);

/// Writes the YAML format above, atomically.
void WriteCameraInfoYaml(const std::filesystem::path& path, const CameraInfo& info);

}  // namespace pushgrasp
