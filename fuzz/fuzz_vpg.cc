// ReadVpgTestCase on any bytes: 1 to kMaxVpgObjects objects with plain mesh names and finite
// values, or a ScenarioError naming the file (exit 3).
#include "fuzz_input.h"
#include "pushgrasp/sim/scenario.h"
#include "pushgrasp/sim/vpg.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp;
  const auto path = fuzz::InputFile(data, size, "case.txt");
  std::vector<sim::VpgObject> objects;
  if (!fuzz::ReadExpecting<sim::ScenarioError>([&] { objects = sim::ReadVpgTestCase(path); },
                                               path.string())) {
    return 0;
  }
  if (objects.empty() || objects.size() > static_cast<std::size_t>(sim::kMaxVpgObjects)) {
    fuzz::Finding("a case of " + std::to_string(objects.size()) + " objects");
  }
  for (const sim::VpgObject& o : objects) {
    if (o.mesh.empty() || std::filesystem::path(o.mesh).filename() != o.mesh || o.mesh == ".." ||
        o.mesh == ".") {
      fuzz::Finding("a mesh name that is not a plain file name: " + o.mesh);
    }
    if (!o.position.allFinite() || !o.euler_rad.allFinite() || !o.rgb.allFinite()) {
      fuzz::Finding("a value that is not finite");
    }
  }
  return 0;
}
