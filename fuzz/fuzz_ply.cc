// ReadPly (io, through PCL) on any bytes: a cloud whose valid points are in range, or an IoError
// naming the file (exit 3).
#include "fuzz_input.h"
#include "pushgrasp/core/point_range.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushgrasp;
  const auto path = fuzz::InputFile(data, size, "input.ply");
  PointCloud cloud;
  if (!fuzz::ReadExpecting<IoError>([&] { cloud = ReadPly(path); }, path.string())) return 0;
  if (cloud.organized() || cloud.size() != static_cast<std::size_t>(cloud.width)) {
    fuzz::Finding("a PLY cloud that is not one row of width points");
  }
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.allFinite() && !IsValidPoint(p)) fuzz::Finding("a finite point out of range kept");
  }
  return 0;
}
