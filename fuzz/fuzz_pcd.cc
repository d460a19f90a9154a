// ReadPcd on any bytes (ascii, binary and binary_compressed PCD): a cloud whose valid points are
// in range, or an IoError naming the file (exit 3).
#include "fuzz_input.h"
#include "pushgrasp/core/point_range.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp;
  const auto path = fuzz::InputFile(data, size, "input.pcd");
  PointCloud cloud;
  if (!fuzz::ReadExpecting<IoError>([&] { cloud = ReadPcd(path); }, path.string())) return 0;
  if (cloud.size() !=
      static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height)) {
    fuzz::Finding("a cloud whose size is not width * height");
  }
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.allFinite() && !IsValidPoint(p)) fuzz::Finding("a finite point out of range kept");
    if (cloud.organized() && p.allFinite() && !(p.z() > 0)) {
      fuzz::Finding("an organized point with z <= 0 kept");
    }
  }
  return 0;
}
