// pcd.h: the PCL work is done by the shared module pushgrasp_io_pcl (pcd.cc), loaded on the first
// call; see pcd_module.h.

#include <cctype>
#include <stdexcept>
#include <string>

#include "pcd_module.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/module_loader.h"
#include "pushgrasp/io/pcd.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;

// Loaded once per process (ModuleSearchPath: installed beside this library, or the build tree's)
// and never unloaded.
const pcd_module::Table& Module() {
  static const pcd_module::Table& table = []() -> const pcd_module::Table& {
    const LoadedModule lib = LoadModule(PUSHGRASP_IO_PCL_MODULE, "pushgrasp_io_pcl_module");
    const pcd_module::Table* t = reinterpret_cast<decltype(&pushgrasp_io_pcl_module)>(lib.entry)();
    if (!t || t->abi_version != pcd_module::kAbiVersion) {
      throw std::runtime_error("the PCD module " + lib.path.string() +
                               " is not this build's (rebuild or reinstall it)");
    }
    return *t;
  }();
  return table;
}

}  // namespace

PointCloud ReadPcd(const fs::path& path) { return Module().read_pcd(path); }

PointCloud ReadPly(const fs::path& path) { return Module().read_ply(path); }

PointCloud ReadPointCloud(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pcd") return ReadPcd(path);
  if (ext == ".ply") return ReadPly(path);
  throw IoError(path.string() + ": unknown point cloud type '" + ext + "' (expected .pcd or .ply)");
}

void WritePcd(const fs::path& path, const PointCloud& cloud) { Module().write_pcd(path, cloud); }

}  // namespace pushgrasp
