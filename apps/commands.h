#pragma once
// Each subcommand of the pushgrasp CLI registers itself on the root app.
#include <CLI/CLI.hpp>

namespace pushgrasp::apps {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kExitOk = 0,           ///< the command did its work (whatever it found)
  kExitFailure = 1,      ///< an unexpected runtime failure
  kExitUsage = 2,        ///< bad command line or configuration
  kExitBadInput = 3,     ///< an input file is missing, unreadable or malformed
  kExitEmptyInput = 4,   ///< the input holds no valid depth at all
};

void AddDetectCommand(CLI::App& app);

}  // namespace pushgrasp::apps
