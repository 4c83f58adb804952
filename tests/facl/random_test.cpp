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

// Golden values: every seeded result of the project goes through stream_seed and mt19937_64, so a
// change to either (the FNV-1a of the name, the mixing, the generator) shifts every run silently.
// These are today's outputs; change them only with a change of seeding that is meant (and then the
// golden run of cli.golden changes too: docs/testing.md, "Golden values").
TEST(Random, StreamSeedKnownValues) {
  EXPECT_EQ(stream_seed(1, "diana"), 0xdfe6212de5240a8aULL);
  EXPECT_EQ(stream_seed(42, "switch/diana"), 0x1bf734082f633303ULL);
  EXPECT_EQ(stream_seed(0, ""), 0x21fa69a58f3d62f5ULL);
}

TEST(Random, MakeRngFirstOutputsKnownValues) {
  Rng rng = make_rng(42, "switch/diana");
  EXPECT_EQ(rng(), 0x653060a192c687f0ULL);
  EXPECT_EQ(rng(), 0x6b964e80efcdf978ULL);
  EXPECT_EQ(rng(), 0x6cd752a59aa9315eULL);
}

}  // namespace
}  // namespace tdswitch::facl
