#pragma once
// Private helpers of core for parameter validation and timing.
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::detail {

/// Throws std::invalid_argument("<field> <requirement>, got <value>") unless ok.
template <typename T>
void Check(bool ok, const char* field, const char* requirement, T value) {
  if (!ok) {
    throw std::invalid_argument(std::string(field) + " " + requirement + ", got " +
                                std::to_string(value));
  }
}

inline bool Finite(double x) { return std::isfinite(x); }

/// Runs validate() and prefixes the field name in its message with `prefix`.
template <typename F>
void WithPrefix(const char* prefix, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(prefix) + e.what());
  }
}

/// Milliseconds elapsed since `start`.
inline double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace pushgrasp::detail
