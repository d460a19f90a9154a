#pragma once
// VPG test cases (Zeng et al., "Learning Synergies between Pushing and Grasping"): one object a
// line, `mesh.obj r g b x y z rx ry rz`, in the upstream simulator's world frame, with Euler
// angles in V-REP's convention R = Rx(rx) * Ry(ry) * Rz(rz).
//
// Mapping onto our world: the upstream workspace (x in [-0.724, -0.276], y in [-0.224, 0.224],
// z in [-0.0001, 0.4], robot base at the origin looking along -x) is turned by 180 degrees about z
// and its centre moved onto our bed centre, so "away from the robot" stays away from the robot.
// Heights are kept relative to the support (upstream table at z = 0, ours the local gravel top),
// plus a small drop clearance. Objects whose upstream position lies outside the upstream
// workspace are dropped and reported.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "pushgrasp/sim/world.h"

namespace pushgrasp::sim {

/// The most objects a test case may hold (the scenarios' limit on stones; upstream cases have 10
/// to 30). More would not fit the bed, and MuJoCo runs out of its preallocated memory.
inline constexpr int kMaxVpgObjects = 50;

struct VpgObject {
  std::string mesh;           ///< mesh file name as written in the test case, in mesh_dir
  Eigen::Vector3d rgb;        ///< colour (unused: depth only)
  Eigen::Vector3d position;   ///< upstream world, metres
  Eigen::Vector3d euler_rad;  ///< rx, ry, rz
  int line = 0;               ///< 1-based line in the file
};

/// Reads a test case (at most kMaxTextFileBytes of text_file.h). Throws ScenarioError naming the
/// file and line for a missing or too large file, a line without exactly 10 fields, a mesh name
/// that is not a plain file name (a path such as `../x` would be opened outside mesh_dir),
/// non-numeric or non-finite values, an empty case or more than kMaxVpgObjects objects.
std::vector<VpgObject> ReadVpgTestCase(const std::filesystem::path& path);

struct VpgWorkspace {
  Eigen::Vector3d min = {-0.724, -0.224, -0.0001};
  Eigen::Vector3d max = {-0.276, 0.224, 0.4};
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
};

struct VpgPlacement {
  std::vector<BodySpec> bodies;      ///< kept objects, named "stone_<k>", posed in W
  std::vector<std::string> dropped;  ///< "line 8: 6.obj at (...) is outside the workspace"
};

/// Maps the objects onto our bed. Meshes are read from `mesh_dir` (their vertices; MuJoCo collides
/// with the convex hull, so concave blocks become convex). Throws ScenarioError for a missing or
/// malformed mesh.
VpgPlacement PlaceVpgObjects(const std::vector<VpgObject>& objects,
                             const std::filesystem::path& mesh_dir, const WorldParams& world,
                             const Heightfield& bed, double density_kg_m3,
                             const VpgWorkspace& upstream = {});

}  // namespace pushgrasp::sim
