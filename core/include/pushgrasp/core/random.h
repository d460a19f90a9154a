#pragma once
// A seeded random source whose streams are identical on every platform: std::mt19937_64 bits with
// our own uniform and normal transforms (std::*_distribution is implementation-defined).

#include <cstdint>
#include <random>

namespace pushgrasp {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n), n >= 1.
  std::uint64_t Index(std::uint64_t n) { return static_cast<std::uint64_t>(Uniform() * n) % n; }
  /// Standard normal (Box-Muller, both values of a pair used).
  double Normal();
  /// A seed for an independent sub-stream.
  std::uint64_t Split() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Mixes a base seed with a stream number (splitmix64), so derived seeds do not collide.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace pushgrasp
