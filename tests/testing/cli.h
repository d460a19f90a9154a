#pragma once
// Runs a command line as a user would (through the shell), for end-to-end tests of the CLI.
#include <string>

namespace pushgrasp::testing {

struct CliRun {
  int code = -1;    ///< exit code; -1 when the process did not exit normally (a crash)
  std::string out;  ///< what it printed on stdout
};

/// Runs `command` with stderr discarded.
CliRun RunCli(const std::string& command);

}  // namespace pushgrasp::testing
