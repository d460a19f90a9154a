#include "commands.h"

#include <cstdio>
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

}  // namespace pushgrasp::apps
