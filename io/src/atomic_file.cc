#include "pushgrasp/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <string>
#include <system_error>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace fs = std::filesystem;

namespace {

std::string ErrnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

// Creates a unique empty file beside `path`; open() applies the umask like for any new file.
fs::path MakeTempFile(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (int attempt = 0;; ++attempt) {
    const fs::path name = dir / ("." + path.filename().string() + ".tmp." +
                                 std::to_string(getpid()) + "." + std::to_string(counter++));
    const int fd = open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      close(fd);
      return name;
    }
    if (errno != EEXIST || attempt > 100) {
      throw IoError(path.string() + ": cannot create a temporary file in '" + dir.string() +
                    "': " + ErrnoText(errno));
    }
  }
}

}  // namespace

void WriteFileAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  if (path.empty() || !path.has_filename()) {
    throw IoError("'" + path.string() + "': not a file path");
  }
  const fs::path tmp = MakeTempFile(path);
  std::error_code ignored;
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ignored);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    fs::remove(tmp, ignored);
    throw IoError(path.string() + ": cannot rename the temporary file onto it: " + ErrnoText(err));
  }
}

void WriteTextFile(const fs::path& path, std::string_view content) {
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw IoError(path.string() + ": write failed");
  });
}

}  // namespace pushgrasp
