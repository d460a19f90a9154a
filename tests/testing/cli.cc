#include "testing/cli.h"

#include <sys/wait.h>

#include <cstdio>

namespace pushgrasp::testing {

CliRun RunCli(const std::string& command) {
  CliRun r;
  FILE* p = popen((command + " 2>/dev/null").c_str(), "r");
  if (!p) return r;
  char buf[65536];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace pushgrasp::testing
