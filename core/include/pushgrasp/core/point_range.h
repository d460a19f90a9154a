#pragma once
// The range of a valid point: what the readers keep and the segmenters use.

#include <Eigen/Core>

namespace pushgrasp {

/// The largest |coordinate| of a valid point, in metres (10 km). Farther points are corrupt
/// values, not measurements, and their squared distances overflow float in PCL's k-d tree.
inline constexpr float kMaxCoordinateM = 1e4f;

/// True when every coordinate of p is finite and within ±kMaxCoordinateM.
inline bool IsValidPoint(const Eigen::Vector3f& p) {
  return (p.array().abs() <= kMaxCoordinateM).all();  // false for NaN
}

}  // namespace pushgrasp
