// The project's random numbers against published reference values and their stated ranges.
#include "uavsim/world/random.h"

#include <gtest/gtest.h>

#include <set>

namespace uavsim::world {
namespace {

TEST(Random, MixIsSplitMix64) {
  // splitmix64's first output for seed 0, as published with the generator (Vigna, prng.di.unimi.it).
  EXPECT_EQ(Mix(0), 0xe220a8397b1dcdafULL);
  SplitMix64 rng{0};
  EXPECT_EQ(rng.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.Next(), Mix(0xe220a8397b1dcdafULL));
}

TEST(Random, DrawsStayInTheirRanges) {
  SplitMix64 rng{Mix(7, 3)};
  std::set<int> seen;
  for (int k = 0; k < 1000; ++k) {
    const double u = rng.Uniform(-2.0, 3.0);
    EXPECT_GE(u, -2.0);
    EXPECT_LT(u, 3.0);
    seen.insert(rng.Below(5));
    const double h = Hash01(static_cast<std::uint64_t>(k));
    EXPECT_GE(h, 0.0);
    EXPECT_LT(h, 1.0);
  }
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2, 3, 4}));
  EXPECT_NE(Hash01(1), Hash01(2));
  EXPECT_NE(Mix(1, 2), Mix(2, 1));
}

}  // namespace
}  // namespace uavsim::world
