// ReadDepthImage on any bytes as a .png: an image of width * height depths in metres (0 or
// finite and >= 0), or an IoError naming the file (exit 3).
#include <cmath>

#include "fuzz_input.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp;
  const auto path = fuzz::InputFile(data, size, "input.png");
  DepthImage depth;
  if (!fuzz::ReadExpecting<IoError>([&] { depth = ReadDepthImage(path); }, path.string())) {
    return 0;
  }
  if (depth.width <= 0 || depth.height <= 0 ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    fuzz::Finding("an image whose size is not width * height");
  }
  for (const float d : depth.depth_m) {
    if (!std::isfinite(d) || d < 0) fuzz::Finding("a depth that is not finite and >= 0");
  }
  return 0;
}
