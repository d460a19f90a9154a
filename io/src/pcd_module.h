#pragma once
// PCD and PLY through PCL live in a shared module (pushgrasp_io_pcl: pcd.cc), loaded with dlopen
// on the first call of a pcd.h function (pcd_loader.cc), so that programs which never read or
// write a point cloud do not map PCL and the VTK under it (about 40 MB of resident pages; see
// docs/PERFORMANCE.md, Memory). This is the table the module hands over.

#include <filesystem>

#include "pushgrasp/core/types.h"

namespace pushgrasp::pcd_module {

// The module's implementations of pcd.h (same contracts).
PointCloud ReadPcd(const std::filesystem::path& path);
PointCloud ReadPly(const std::filesystem::path& path);
void WritePcd(const std::filesystem::path& path, const PointCloud& cloud);

/// Bumped whenever Table changes, so a stale module is refused instead of called.
inline constexpr int kAbiVersion = 1;

struct Table {
  int abi_version = kAbiVersion;
  decltype(&ReadPcd) read_pcd = nullptr;
  decltype(&ReadPly) read_ply = nullptr;
  decltype(&WritePcd) write_pcd = nullptr;
};

}  // namespace pushgrasp::pcd_module

/// The module's one exported entry point.
extern "C" const pushgrasp::pcd_module::Table* pushgrasp_io_pcl_module();
