// ZigguratNormal: the exploration noise N(0, 1) of the LLP and the paper-rule switch. Checked as a
// distribution (moments, a chi-square test against the normal CDF on a fine grid, both tails) and
// for determinism and its documented cost of about one generator draw per sample.
#include "facl/normal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

namespace tdswitch::facl {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(ZigguratNormal, MomentsOfAMillionDraws) {
  Rng rng(20260101);
  const ZigguratNormal& z = standard_normal();
  constexpr int kN = 1'000'000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int positive = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = z(rng);
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    positive += x > 0.0;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  // Standard errors at n = 1e6: mean 0.001, variance sqrt(2/n) = 0.0014, E x^4 sqrt(96/n) = 0.0098,
  // fraction positive 0.0005. Bounds are 5 standard errors.
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(var, 1.0, 0.007);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.05);
  EXPECT_NEAR(static_cast<double>(positive) / kN, 0.5, 0.0025);
}

TEST(ZigguratNormal, ChiSquareAgainstTheNormalCdf) {
  Rng rng(77);
  const ZigguratNormal& z = standard_normal();
  constexpr int kN = 1'000'000;
  // 64 bins of width 0.125 on [-4, 4] plus the two tails beyond +-4.
  constexpr int kBins = 66;
  std::vector<int> count(kBins, 0);
  for (int i = 0; i < kN; ++i) {
    const double x = z(rng);
    int b = 0;  // x < -4
    if (x >= 4.0)
      b = kBins - 1;
    else if (x >= -4.0)
      b = std::min(1 + static_cast<int>((x + 4.0) / 0.125), kBins - 2);  // rounding just below 4
    ++count[b];
  }
  double chi2 = 0.0;
  for (int b = 0; b < kBins; ++b) {
    const double lo = b == 0 ? -INFINITY : -4.0 + (b - 1) * 0.125;
    const double hi = b == kBins - 1 ? INFINITY : -4.0 + b * 0.125;
    const double expected = kN * (normal_cdf(hi) - normal_cdf(lo));
    chi2 += (count[b] - expected) * (count[b] - expected) / expected;
  }
  // 65 degrees of freedom: mean 65, sd 11.4; the 99.99 % quantile is about 112.
  EXPECT_LT(chi2, 112.0) << "the draws do not follow N(0, 1)";
  // The tail beyond the ziggurat's r = 3.654 (handled by a separate path): P(|x| > 3.654) = 2.58e-4,
  // expected 258 of 1e6 (sd 16).
  Rng tail_rng(78);
  int tail = 0;
  for (int i = 0; i < kN; ++i) tail += std::fabs(z(tail_rng)) > 3.6541528853610088;
  EXPECT_NEAR(tail, kN * 2.0 * (1.0 - normal_cdf(3.6541528853610088)), 80.0);
}

TEST(ZigguratNormal, DeterministicPerSeed) {
  const ZigguratNormal& z = standard_normal();
  EXPECT_EQ(&z, &standard_normal());  // one shared table
  Rng a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = z(a);
    EXPECT_EQ(x, z(b));
    differs = differs || x != z(c);
  }
  EXPECT_TRUE(differs);
}

// Golden values (docs/testing.md, "Golden values"): the first draws from Rng(5), bit for bit, and an
// FNV-1a of the bits of its first 10,000 (about 1 % of which take the slow path, wedges and tail),
// so that a change to the layers, the wedge test or the tail shows here rather than as
// every seeded result shifting. Today's outputs on x86-64 (glibc's exp and log build the table).
TEST(ZigguratNormal, FirstDrawsKnownValues) {
  const ZigguratNormal& z = standard_normal();
  Rng rng(5);
  EXPECT_EQ(z(rng), 0x1.9e4b4fdb189a6p-2);
  EXPECT_EQ(z(rng), -0x1.a0360d04f74a1p+0);
  EXPECT_EQ(z(rng), -0x1.def6562a4de59p-1);
  EXPECT_EQ(z(rng), 0x1.21a9b9aa5653cp-2);
  EXPECT_EQ(z(rng), -0x1.dbf4cfc6c5e4cp-2);
  Rng again(5);
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (int i = 0; i < 10'000; ++i) {
    const double x = z(again);
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    for (int k = 0; k < 8; ++k) hash = (hash ^ ((bits >> (8 * k)) & 0xff)) * 0x100000001b3ULL;
  }
  EXPECT_EQ(hash, 0xe2eddd180a4542d2ULL);
}

// "one 64-bit draw of the generator per attempt (99% of draws need exactly one)"
TEST(ZigguratNormal, UsesAboutOneGeneratorDrawPerSample) {
  const ZigguratNormal& z = standard_normal();
  Rng rng(9);
  const Rng start = rng;
  constexpr int kN = 10'000;
  for (int i = 0; i < kN; ++i) z(rng);
  Rng probe = start;
  probe.discard(kN);
  int used = kN;
  while (!(probe == rng) && used < 2 * kN) {
    probe();
    ++used;
  }
  ASSERT_TRUE(probe == rng) << "could not find how many draws were used";
  EXPECT_LT(used, kN * 1.03);
}

}  // namespace
}  // namespace tdswitch::facl
