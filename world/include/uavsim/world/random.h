// Seeded local random numbers, the project's one module of them. std::mt19937_64's output
// sequence is fixed by the C++ standard, and the conversions below are written out, so a seed
// gives the same draws with every standard library (std::uniform_real_distribution's algorithm
// is implementation-defined). Three kinds, each where it fits:
//   Rng          a stream of draws from a seed and a stream number (events, scenes, generators);
//   SplitMix64   a small stream seeded from mixed keys (Mix), when each of many items (a frame,
//                a content) needs draws of its own without threading one generator through;
//   Hash01       a fixed hash of an integer to [0, 1): jitter that is the same every run, with no
//                generator at all (sprite placement, ragged rims).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace uavsim::world {

class Rng {
 public:
  /// `stream` separates independent uses of one scenario seed (events, policies, ...).
  Rng(std::uint64_t seed, std::uint64_t stream) : Rng(seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1))) {}
  /// The engine seeded with `engine_seed` itself: a policy's own seed (comp3's), its draws the
  /// same as they were from a bare std::mt19937_64.
  explicit Rng(std::uint64_t engine_seed) : engine_(engine_seed) {}

  /// Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Standard normal, by Box and Muller's transform of two uniforms (written out, as the
  /// uniforms are, so that every standard library draws the same).
  double Normal() {
    const double r = std::sqrt(-2.0 * std::log(1.0 - Uniform()));
    return r * std::cos(2.0 * 3.14159265358979323846 * Uniform());
  }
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

/// splitmix64's finaliser: a bijective mix of `x`, also its stream's step.
inline std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Two keys mixed into one seed: Mix(Mix(a, b), c) keys a draw by three numbers.
inline std::uint64_t Mix(std::uint64_t a, std::uint64_t b) { return Mix(Mix(a) ^ (b * 0xd6e8feb86659fd93ULL)); }

/// splitmix64 from a seed (Mix of the keys it belongs to).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t Next() { return state = Mix(state); }
  /// Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// In [0, n) by the remainder: biased by under n / 2^64, nothing for the small n it is used for.
  int Below(int n) { return static_cast<int>(Next() % static_cast<std::uint64_t>(n)); }
};

/// `x` hashed to [0, 1) with 53 random bits (the finaliser of MurmurHash3's 64-bit variant).
inline double Hash01(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

}  // namespace uavsim::world
