// sim's ReadPlyVertices (stone meshes, our own parser) on any bytes: vertices, or the
// std::runtime_error naming the source that mesh.h documents (the scenario turns it into a
// ScenarioError, exit 3).
#include <sstream>

#include "fuzz_input.h"
#include "pushgrasp/sim/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(pushgrasp::fuzz::InputText(data, size), std::ios::binary);
  pushgrasp::fuzz::ReadExpecting<std::runtime_error>(
      [&] { pushgrasp::sim::ReadPlyVertices(in, "fuzz-input.ply"); }, "fuzz-input.ply");
  return 0;
}
