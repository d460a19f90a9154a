#pragma once
// Stone shapes as vertex clouds. MuJoCo collides with (and computes the inertia of) the convex hull
// of a mesh's vertices, so a shape here is only its vertices, in metres, in the stone's frame.

#include <Eigen/Core>
#include <filesystem>
#include <istream>
#include <vector>

#include "pushgrasp/core/random.h"

namespace pushgrasp::sim {

using Vertices = std::vector<Eigen::Vector3d>;

/// Reads the vertex positions of a PLY file (ascii or binary little/big endian; float or double
/// x, y, z; other vertex properties and elements are skipped). Throws std::runtime_error naming the
/// file when it is missing or malformed.
Vertices ReadPlyVertices(const std::filesystem::path& path);
/// The same from a stream; `name` stands for the source in the errors.
Vertices ReadPlyVertices(std::istream& in, const std::filesystem::path& name);

/// Reads the `v x y z` lines of a Wavefront OBJ file. Throws std::runtime_error naming the file.
Vertices ReadObjVertices(const std::filesystem::path& path);

/// Shape of a random stone: points on a randomly stretched ellipsoid with radial jitter, whose hull
/// is an irregular convex stone. Axis lengths relative to the longest one are drawn in
/// [min_ratio, 1] (middle axis) and [min_ratio * flat, middle] (short axis, z), so stones tend to
/// rest flat as real ones do.
struct RandomStoneParams {
  int num_points = 24;      ///< hull points, >= 8
  double min_ratio = 0.55;  ///< smallest middle/long axis ratio, in (0, 1]
  double flatness = 0.8;    ///< extra factor on the short axis, in (0, 1]
  double jitter = 0.15;     ///< radial jitter fraction, in [0, 0.5)
  void Validate() const;
  bool operator==(const RandomStoneParams&) const = default;
};

/// Random stone vertices centred at the origin, longest extent `size_m` (> 0).
Vertices RandomStone(Rng& rng, double size_m, const RandomStoneParams& params = {});

/// Largest extent of the axis-aligned bounding box.
double MaxExtent(const Vertices& v);
/// Radius of the footprint: the largest horizontal distance of a vertex from the origin once
/// rotated by R (the body's orientation in W).
double HorizontalRadius(const Vertices& v, const Eigen::Matrix3d& R);
/// Moves the vertices so the bounding-box centre is at the origin and scales them uniformly so the
/// largest extent is `size_m`. Throws std::invalid_argument for an empty or degenerate set.
Vertices Normalized(const Vertices& v, double size_m);
/// Radius of the smallest origin-centred sphere holding every vertex.
double Radius(const Vertices& v);

}  // namespace pushgrasp::sim
