#pragma once
// Finding and loading pushgrasp's own dlopen'd modules (the PCL parts of io and reference), in the
// build tree and in an installed, possibly moved, prefix.

#include <filesystem>
#include <string_view>
#include <vector>

namespace pushgrasp {

/// The environment variable naming a folder that is searched first for every module.
inline constexpr const char* kModuleDirEnv = "PUSHGRASP_MODULE_DIR";

/// Where LoadModule looks for the module whose build-tree file is `build_path`, in order:
/// $PUSHGRASP_MODULE_DIR/<file> when set; the installed layout next to the image that holds this
/// code (`<dir>/pushgrasp/<file>` when that is a shared library in <libdir>,
/// `<dir>/../<libdir>/pushgrasp/<file>` when it is an executable in <bindir>); then `build_path`.
std::vector<std::filesystem::path> ModuleSearchPath(const std::filesystem::path& build_path);

/// A loaded module: the file that was loaded and the address of its entry point.
struct LoadedModule {
  std::filesystem::path path;
  void* entry = nullptr;
};

/// dlopens (RTLD_NOW | RTLD_LOCAL, never closed) the first file of ModuleSearchPath(build_path)
/// that loads and exports `entry`. Throws std::runtime_error naming every file tried and why each
/// failed.
LoadedModule LoadModule(const std::filesystem::path& build_path, const char* entry);

}  // namespace pushgrasp
