// Seeding (docs/design.md 1.6): one generator per component, derived from the run seed and a stream name.
#include "facl/random.hpp"

#include <cstdint>

#include <gtest/gtest.h>

namespace tdswitch::facl {
namespace {

TEST(Random, StreamSeedIsDeterministicAndSeparatesStreamsAndRuns) {
  EXPECT_EQ(stream_seed(1, "diana"), stream_seed(1, "diana"));
  EXPECT_NE(stream_seed(1, "diana"), stream_seed(1, "sharon"));
  EXPECT_NE(stream_seed(1, "diana"), stream_seed(2, "diana"));
  EXPECT_NE(stream_seed(0, ""), stream_seed(1, ""));
  static_assert(stream_seed(3, "plant") == stream_seed(3, "plant"), "usable at compile time");
}

TEST(Random, MakeRngReproducesTheSameSequence) {
  Rng a = make_rng(42, "switch/diana");
  Rng b = make_rng(42, "switch/diana");
  Rng c = make_rng(42, "switch/sharon");
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a();
    EXPECT_EQ(x, b());
    differs = differs || x != c();
  }
  EXPECT_TRUE(differs);
}

// splitmix64 finaliser of 0 (the first output of splitmix64 seeded with 0), a published constant.
TEST(Random, Mix64KnownValue) { EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL); }

}  // namespace
}  // namespace tdswitch::facl
