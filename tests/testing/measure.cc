#include "testing/measure.h"

#include <time.h>

#include <algorithm>
#include <fstream>

namespace pushgrasp::testing {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

float ReadPass(const PointCloud& cloud) {
  const float* p = cloud.points.data()->data();
  const std::size_t n = 3 * cloud.points.size();
  float acc[8] = {};
  for (std::size_t i = 0; i + 8 <= n; i += 8) {
    for (int k = 0; k < 8; ++k) acc[k] += p[i + static_cast<std::size_t>(k)];
  }
  float sum = 0.0f;
  for (const float a : acc) sum += a;
  return sum;
}

bool Mapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find(name) != std::string::npos) return true;
  }
  return false;
}

}  // namespace pushgrasp::testing
