// pushgrasp config: print every parameter, resolved (defaults from the Params structs, overridden by
// an optional YAML file), in the YAML format that --config reads.

#include <iostream>

#include "commands.h"
#include "pushgrasp/io/config.h"

namespace pushgrasp::apps {

void AddConfigCommand(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "config", "Print the resolved configuration as YAML (the defaults are the paper's values).");
  cmd->add_option("--config", *file, "YAML file to resolve and check");
  cmd->callback([file] {
    RunCommand("config", [&] {
      const Config config =
          file->empty() ? Config{} : ReadConfiguration([&] { return LoadConfig(*file); });
      std::cout << ConfigToYaml(config);
      return kExitOk;
    });
  });
}

}  // namespace pushgrasp::apps
