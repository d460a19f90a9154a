#include "commands.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "pushgrasp/io/error.h"

namespace pushgrasp::apps {
namespace {
int g_exit_code = kExitOk;
}

void RunCommand(const char* name, const std::function<int()>& body) {
  try {
    g_exit_code = body();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "pushgrasp %s: config error: %s\n", name, e.what());
    g_exit_code = kExitUsage;
  } catch (const IoError& e) {
    std::fprintf(stderr, "pushgrasp %s: %s\n", name, e.what());
    g_exit_code = kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pushgrasp %s: %s\n", name, e.what());
    g_exit_code = kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgrasp %s: failed: %s\n", name, e.what());
    g_exit_code = kExitFailure;
  }
}

int LastExitCode() { return g_exit_code; }

void CheckOutputDir(const char* option, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    throw ConfigError(std::string(option) + " " + dir.string() + ": " + why);
  };
  if (dir.empty()) fail("an empty path");
  std::error_code ec;
  // The folder itself, or the nearest of its parents that exists (it will be created there).
  fs::path existing = fs::absolute(dir, ec);
  if (ec) fail(ec.message());
  for (;;) {
    const fs::file_status status = fs::status(existing, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) fail(ec.message());
    if (fs::exists(status)) {
      if (!fs::is_directory(status)) fail(existing.string() + " is not a folder");
      break;
    }
    existing = existing.parent_path();
  }
  const fs::path probe = existing / (".pushgrasp-write-test-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) fail("cannot write in " + existing.string() + ": " + std::strerror(errno));
  ::close(fd);
  fs::remove(probe, ec);
}

}  // namespace pushgrasp::apps
