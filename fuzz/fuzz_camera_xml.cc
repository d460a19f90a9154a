// ReadCameraInfo on any bytes as a .xml camera file: intrinsics, or an IoError (malformed file)
// or ConfigError (a missing or out-of-range field) naming the file (exit 3 and 2).
#include "fuzz_input.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp;
  const auto path = fuzz::InputFile(data, size, "camera.xml");
  fuzz::ReadExpecting<IoError, ConfigError>([&] { ReadCameraInfo(path); }, path.string());
  return 0;
}
