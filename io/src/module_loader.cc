#include "pushgrasp/io/module_loader.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;

// The file of the image (executable or shared library) this code is linked into, and whether it
// is the executable; empty when the dynamic linker cannot tell.
struct Image {
  fs::path file;
  bool executable = false;
};

Image ThisImage() {
  Dl_info info;
  link_map* map = nullptr;
  if (!dladdr1(reinterpret_cast<void*>(&ThisImage), &info, reinterpret_cast<void**>(&map),
               RTLD_DL_LINKMAP) ||
      !map) {
    return {};
  }
  // The main program has an empty name in the link map (dladdr would give argv[0]).
  if (map->l_name[0] == '\0') {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? Image{} : Image{exe, true};
  }
  std::error_code ec;
  const fs::path lib = fs::absolute(map->l_name, ec);
  return ec ? Image{} : Image{lib, false};
}

}  // namespace

std::vector<fs::path> ModuleSearchPath(const fs::path& build_path) {
  const fs::path file = build_path.filename();
  std::vector<fs::path> paths;
  if (const char* dir = std::getenv(kModuleDirEnv); dir && *dir)
    paths.push_back(fs::path(dir) / file);
  // The installed layout relative to the image, so that a moved prefix still works.
  if (const Image image = ThisImage(); !image.file.empty()) {
    paths.push_back(
        (image.file.parent_path() /
         (image.executable ? PUSHGRASP_MODULES_FROM_BINDIR : PUSHGRASP_MODULES_FROM_LIBDIR) / file)
            .lexically_normal());
  }
  paths.push_back(build_path);
  // The build tree's own module can come up twice; try each file once.
  std::vector<fs::path> unique;
  for (const fs::path& p : paths) {
    if (std::find(unique.begin(), unique.end(), p) == unique.end()) unique.push_back(p);
  }
  return unique;
}

LoadedModule LoadModule(const fs::path& build_path, const char* entry) {
  std::string tried;
  for (const fs::path& path : ModuleSearchPath(build_path)) {
    std::string why;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      why = "no such file";
    } else if (void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL); !lib) {
      const char* e = dlerror();
      why = e ? e : "dlopen failed";
    } else if (void* symbol = dlsym(lib, entry); !symbol) {
      why = std::string("no symbol ") + entry;
      dlclose(lib);
    } else {
      return {path, symbol};
    }
    tried += "\n  " + path.string() + ": " + why;
  }
  throw std::runtime_error("cannot load the module " + build_path.filename().string() + "; tried:" +
                           tried + "\n(set " + kModuleDirEnv + " to the folder that holds it)");
}

}  // namespace pushgrasp
