// A fixed integer hash for jitter that must be the same every run (sprite placement, ragged
// rims): no random generator state to thread through, no dependence on draw order.
#pragma once

#include <cstdint>

namespace uavsim::render {

/// `x` hashed to [0, 1) with 53 random bits (the finaliser of MurmurHash3's 64-bit variant).
inline double Hash01(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

}  // namespace uavsim::render
