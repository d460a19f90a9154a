#pragma once
// The body of fuzz_depth_png and fuzz_depth_tiff: ReadDepthImage on any bytes saved under `name`
// (its extension picks the format): an image of width * height depths in metres (0 or finite and
// >= 0), or an IoError naming the file (exit 3).
#include <cmath>

#include "fuzz_input.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"

namespace pushgrasp::fuzz {

inline int FuzzDepthImage(const std::uint8_t* data, std::size_t size, const char* name) {
  const auto path = InputFile(data, size, name);
  DepthImage depth;
  if (!ReadExpecting<IoError>([&] { depth = ReadDepthImage(path); }, path.string())) return 0;
  if (depth.width <= 0 || depth.height <= 0 ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    Finding("an image whose size is not width * height");
  }
  for (const float d : depth.depth_m) {
    if (!std::isfinite(d) || d < 0) Finding("a depth that is not finite and >= 0");
  }
  return 0;
}

}  // namespace pushgrasp::fuzz
