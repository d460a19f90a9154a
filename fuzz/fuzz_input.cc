#include "fuzz_input.h"

#include <stdlib.h>

#include <fstream>
#include <system_error>

namespace pushgrasp::fuzz {
namespace {

struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "pushgrasp-fuzz.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Finding("cannot make a scratch folder in " + pattern);
    path = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

std::filesystem::path InputFile(const std::uint8_t* data, std::size_t size,
                                const std::string& name) {
  static const ScratchDir dir;
  const std::filesystem::path path = dir.path / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) Finding("cannot write " + path.string());
  return path;
}

}  // namespace pushgrasp::fuzz
