#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"pushgrasp: collect unknown stones from gravel with depth and force only"};
  app.require_subcommand(1);
  pushgrasp::apps::AddDetectCommand(app);
  pushgrasp::apps::AddConfigCommand(app);
  pushgrasp::apps::AddScoreCommand(app);
  pushgrasp::apps::AddViewCommand(app);
#ifdef PUSHGRASP_WITH_SIM
  pushgrasp::apps::AddSimCommand(app);
  pushgrasp::apps::AddBenchCommand(app);
  pushgrasp::apps::AddRunCommand(app);
  pushgrasp::apps::AddEvalCommand(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : pushgrasp::apps::kExitUsage;
  }
  return pushgrasp::apps::LastExitCode();
}
