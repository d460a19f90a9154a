#pragma once
// Point clouds through PCL, PCD and PLY. PCD: organized and unorganized, NaN holes, ascii / binary /
// binary_compressed, old headers (VERSION .7, integer rgb, no VIEWPOINT). Only x y z are read;
// the VIEWPOINT is not applied (points stay in the frame they were stored in).
//
// Valid points: every coordinate finite and within ±kMaxCoordinateM (10 km, point_range.h); an
// organized cloud's points also need z > 0 (in front of the camera). Any other point is read as
// NaN, an invalid point like a hole, so no later stage sees it.
//
// PCL is not linked into the programs: the first call of any function here loads the shared module
// pushgrasp_io_pcl with dlopen (from where ModuleSearchPath in module_loader.h says), so programs
// that never touch a point cloud file do not map PCL and VTK. A missing module is a
// std::runtime_error naming every place tried.

#include <filesystem>

#include "pushgrasp/core/types.h"

namespace pushgrasp {

/// Reads x, y, z of a PCD file. Throws IoError naming the file if it is missing, truncated,
/// corrupt or has no x/y/z fields. The header and the body length are checked before PCL reads the
/// file. The first call sets PCL's console verbosity to L_ALWAYS, process-wide, so PCL prints no
/// warnings or errors; problems are reported only through the IoError.
PointCloud ReadPcd(const std::filesystem::path& path);

/// Reads the vertices of a PLY file (a point cloud or a mesh; ascii or binary) as an unorganized
/// cloud. Throws IoError naming the file if it is missing, truncated or corrupt.
PointCloud ReadPly(const std::filesystem::path& path);

/// ReadPcd or ReadPly by the file's extension; IoError for any other extension.
PointCloud ReadPointCloud(const std::filesystem::path& path);

/// Writes a cloud as binary PCD (organized if cloud.organized()), atomically: a failure leaves no
/// partial file behind. Throws IoError.
void WritePcd(const std::filesystem::path& path, const PointCloud& cloud);

}  // namespace pushgrasp
