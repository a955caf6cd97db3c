// Seeded local random numbers. std::mt19937_64's output sequence is fixed by the C++ standard, and
// the conversions below are written out, so a seed gives the same draws with every standard
// library (std::uniform_real_distribution's algorithm is implementation-defined).
#pragma once

#include <cstdint>
#include <random>

namespace uavsim::world {

class Rng {
 public:
  /// `stream` separates independent uses of one scenario seed (events, policies, ...).
  Rng(std::uint64_t seed, std::uint64_t stream) : engine_(seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1))) {}

  /// Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (rejection sampling, unbiased).
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return x % n;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace uavsim::world
