// ParseConfig on any text: a Config that validates and that ConfigToYaml writes back as itself,
// or a ConfigError (bad key or value, exit 2) or IoError (YAML syntax) naming the source.
#include "fuzz_input.h"
#include "pushgrasp/io/config.h"
#include "pushgrasp/io/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp;
  Config config;
  if (!fuzz::ReadExpecting<ConfigError, IoError>(
          [&] { config = ParseConfig(fuzz::InputText(data, size), "fuzz.yaml"); }, "fuzz.yaml")) {
    return 0;
  }
  const std::string yaml = ConfigToYaml(config);
  if (ConfigToYaml(ParseConfig(yaml, "resolved")) != yaml) {
    fuzz::Finding("a config that does not read back as itself:\n" + yaml);
  }
  return 0;
}
