// ParseScenario on any text: scenario params that ScenarioToYaml writes back as themselves, or a
// ScenarioError naming the source (exit 3).
#include "fuzz_input.h"
#include "pushgrasp/sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp::sim;
  ScenarioParams params;
  if (!pushgrasp::fuzz::ReadExpecting<ScenarioError>(
          [&] { params = ParseScenario(pushgrasp::fuzz::InputText(data, size), "fuzz.yaml"); },
          "fuzz.yaml")) {
    return 0;
  }
  const std::string yaml = ScenarioToYaml(params);
  if (!(ParseScenario(yaml, "resolved") == params)) {
    pushgrasp::fuzz::Finding("a scenario that does not read back as itself:\n" + yaml);
  }
  return 0;
}
