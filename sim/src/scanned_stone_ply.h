#pragma once
// The bytes of data/real/augmented_stacking/stone_0.ply, compiled into the library from a source
// file that CMake generates (sim/CMakeLists.txt), so a scenario needs no data file at run time.

#include <cstddef>

namespace pushgrasp::sim {

extern const char kScannedStonePly[];
extern const std::size_t kScannedStonePlySize;

}  // namespace pushgrasp::sim
