#pragma once
// Minimum-area oriented rectangles of 2D point sets (convex hull + rotating calipers) and the
// 3D boxes standing on the support plane that S2 builds from them.

#include <Eigen/Core>
#include <span>
#include <vector>

namespace pushgrasp {

/// A rectangle in the plane: centre, the direction of its first axis and its two side lengths.
struct Rectangle2 {
  Eigen::Vector2f center = Eigen::Vector2f::Zero();
  float yaw = 0.0f;     ///< angle of the length axis from the x axis, rad, in [-pi/2, pi/2)
  float length = 0.0f;  ///< side along the yaw direction, length >= width
  float width = 0.0f;
};

/// Wraps the angle of an axis (a line, so defined modulo pi) into [-pi/2, pi/2).
float WrapAxisAngle(float yaw);

/// Convex hull (Andrew's monotone chain) of `points`, counter-clockwise, no collinear vertices.
/// Reorders `points` (interior points are discarded first, Akl-Toussaint, then the rest sorted)
/// and writes into `hull` (its storage is reused). Fewer than 3
/// non-collinear points give a degenerate hull of 0, 1 or 2 vertices.
void ConvexHull(std::span<Eigen::Vector2f> points, std::vector<Eigen::Vector2f>* hull);

/// Hull candidates of a large point set in one pass: of each of `columns` equal slices of the x
/// extent, only the points of least and greatest y are kept (moved to the front, in slice
/// order); returns how many (all of them, unchanged, when there are no more than 2 * columns or
/// the x extent is empty). The hull of the kept points lies within one slice width (x extent /
/// columns) of the hull of all: a dropped vertex has kept points of its slice below and above it.
/// columns in [1, 1024].
std::size_t KeepColumnExtremes(std::span<Eigen::Vector2f> points, int columns);

/// Minimum-area enclosing rectangle of a convex polygon by rotating calipers (one edge of the
/// optimal rectangle is collinear with a hull edge). Degenerate hulls give a zero-width rectangle.
Rectangle2 MinAreaRectangle(std::span<const Eigen::Vector2f> hull);

/// A box standing on the support plane, in the plane frame P (z = height above the plane).
struct OrientedBox {
  Rectangle2 footprint;  ///< footprint on the plane (x, y of P)
  float height = 0.0f;   ///< extent above the plane, metres

  /// Size [l, w, h] in metres.
  Eigen::Vector3f size() const { return {footprint.length, footprint.width, height}; }
  /// Centre of the box in P (half its height above the plane).
  Eigen::Vector3f center_P() const {
    return {footprint.center.x(), footprint.center.y(), 0.5f * height};
  }
};

}  // namespace pushgrasp
