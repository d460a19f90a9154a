// ReadDepthImage on any bytes as a .tiff (depth_image_target.h).
#include "depth_image_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pushgrasp::fuzz::FuzzDepthImage(data, size, "input.tiff");
}
