#pragma once
// Measuring helpers shared by `pushgrasp bench` and the Google Benchmark suites.
#include <string>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp::testing {

/// CPU time of the calling thread, milliseconds (immune to other processes' load).
double ThreadCpuMs();

/// Median of v; 0 for an empty v.
double Median(std::vector<double> v);

/// One pass reading every coordinate of the cloud: the memory floor of any per-frame stage. The
/// sum is returned so that the pass cannot be optimised away.
float ReadPass(const PointCloud& cloud);

/// Whether a file whose path contains `name` (a shared library) is mapped into this process.
bool Mapped(const std::string& name);

}  // namespace pushgrasp::testing
