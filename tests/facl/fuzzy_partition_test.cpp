// FuzzyPartition (docs/design.md 1.1): K evenly spaced triangles over [lo, hi], input clamped first.
#include "facl/fuzzy_partition.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tdswitch::facl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Range [0, 6], 4 MFs: centres 0, 2, 4, 6 (spacing 6/3 = 2), half-width 2.
struct Row {
  double x;
  double mu[4];
};

// mu_k(x) = max(0, 1 - |clamp(x, 0, 6) - 2k| / 2), worked out by hand:
const Row kTable[] = {
    {-kInf, {1.0, 0.0, 0.0, 0.0}},   // clamped to 0: left shoulder fully on
    {-1.0, {1.0, 0.0, 0.0, 0.0}},    // below lo: clamped to 0
    {0.0, {1.0, 0.0, 0.0, 0.0}},     // lo = c_0
    {1.0, {0.5, 0.5, 0.0, 0.0}},     // halfway between c_0 and c_1: 1 - 1/2
    {2.0, {0.0, 1.0, 0.0, 0.0}},     // centre c_1
    {2.5, {0.0, 0.75, 0.25, 0.0}},   // mu_1 = 1 - 0.5/2, mu_2 = 1 - 1.5/2
    {3.5, {0.0, 0.25, 0.75, 0.0}},   // mu_1 = 1 - 1.5/2, mu_2 = 1 - 0.5/2
    {4.0, {0.0, 0.0, 1.0, 0.0}},     // centre c_2
    {5.5, {0.0, 0.0, 0.25, 0.75}},   // mu_2 = 1 - 1.5/2, mu_3 = 1 - 0.5/2
    {6.0, {0.0, 0.0, 0.0, 1.0}},     // hi = c_3
    {7.5, {0.0, 0.0, 0.0, 1.0}},     // above hi: clamped to 6, right shoulder
    {kInf, {0.0, 0.0, 0.0, 1.0}},    // clamped to 6
};

TEST(FuzzyPartition, CentresAndAccessors) {
  const FuzzyPartition p(0.0, 6.0, 4);
  EXPECT_EQ(p.lo(), 0.0);
  EXPECT_EQ(p.hi(), 6.0);
  EXPECT_EQ(p.count(), 4);
  EXPECT_DOUBLE_EQ(p.centre(0), 0.0);
  EXPECT_DOUBLE_EQ(p.centre(1), 2.0);
  EXPECT_DOUBLE_EQ(p.centre(2), 4.0);
  EXPECT_DOUBLE_EQ(p.centre(3), 6.0);
  // Non-zero lo: [-5, 5] with 5 MFs has centres -5, -2.5, 0, 2.5, 5 (spacing 10/4).
  const FuzzyPartition q(-5.0, 5.0, 5);
  EXPECT_DOUBLE_EQ(q.centre(1), -2.5);
  EXPECT_DOUBLE_EQ(q.centre(2), 0.0);
  EXPECT_DOUBLE_EQ(q.centre(4), 5.0);
}

TEST(FuzzyPartition, MembershipMatchesHandTable) {
  const FuzzyPartition p(0.0, 6.0, 4);
  for (const Row& row : kTable) {
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(p.membership(k, row.x), row.mu[k], 1e-15) << "x = " << row.x << ", k = " << k;
      sum += p.membership(k, row.x);
    }
    EXPECT_NEAR(sum, 1.0, 1e-15) << "x = " << row.x;
  }
}

TEST(FuzzyPartition, FuzzifyMatchesHandTable) {
  const FuzzyPartition p(0.0, 6.0, 4);
  for (const Row& row : kTable) {
    const Fuzzified f = p.fuzzify(row.x);
    ASSERT_GE(f.lower, 0) << "x = " << row.x;
    ASSERT_LE(f.lower, 2) << "x = " << row.x;  // lower + 1 must be a valid MF
    ASSERT_GE(f.upper_degree, 0.0);
    ASSERT_LE(f.upper_degree, 1.0);
    for (int k = 0; k < 4; ++k) {
      const double expected = k == f.lower ? 1.0 - f.upper_degree : (k == f.lower + 1 ? f.upper_degree : 0.0);
      EXPECT_NEAR(expected, row.mu[k], 1e-15) << "x = " << row.x << ", k = " << k;
    }
  }
}

// Both ends: at lo the lower MF 0 fires fully; at hi the top MF fires fully as `lower + 1`.
TEST(FuzzyPartition, FuzzifyEndsAreExplicit) {
  const FuzzyPartition p(0.0, 6.0, 4);
  const Fuzzified at_lo = p.fuzzify(0.0);
  EXPECT_EQ(at_lo.lower, 0);
  EXPECT_EQ(at_lo.upper_degree, 0.0);
  const Fuzzified at_hi = p.fuzzify(6.0);
  EXPECT_EQ(at_hi.lower, 2);
  EXPECT_EQ(at_hi.upper_degree, 1.0);
  const Fuzzified beyond = p.fuzzify(1e300);
  EXPECT_EQ(beyond.lower, 2);
  EXPECT_EQ(beyond.upper_degree, 1.0);
}

const FuzzyPartition kAwkward[] = {{0.0, 15.0, 7},  {-1.0, 3.0, 7}, {-5.0, 5.0, 7},          {-0.02, 0.02, 7},
                                   {0.0, 0.3, 11}, {0.0, 14.142, 11}, {-3.14159, 3.14159, 11}, {0.1, 0.7, 2},
                                   {-2.0, 1.0, 3}};

// On awkward ranges (non-representable spacings), fuzzify and membership agree everywhere and the
// memberships of every input sum to 1.
TEST(FuzzyPartition, FuzzifyAgreesWithMembershipOnRandomInputs) {
  std::mt19937_64 rng(12345);
  for (const auto& p : kAwkward) {
    const double width = p.hi() - p.lo();
    std::uniform_real_distribution<double> x_dist(p.lo() - 0.5 * width, p.hi() + 0.5 * width);
    for (int n = 0; n < 2000; ++n) {
      double x = x_dist(rng);
      if (n < p.count()) x = p.centre(n);  // every centre exactly, too
      const Fuzzified f = p.fuzzify(x);
      ASSERT_GE(f.lower, 0);
      ASSERT_LE(f.lower, p.count() - 2);
      double sum = 0.0;
      for (int k = 0; k < p.count(); ++k) {
        const double mu = p.membership(k, x);
        ASSERT_GE(mu, 0.0);
        ASSERT_LE(mu, 1.0);
        sum += mu;
        const double expected = k == f.lower ? 1.0 - f.upper_degree : (k == f.lower + 1 ? f.upper_degree : 0.0);
        EXPECT_NEAR(mu, expected, 1e-12) << "[" << p.lo() << ", " << p.hi() << "] x " << p.count()
                                         << ", x = " << x << ", k = " << k;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
}

// docs/design.md 1.1: no more than two neighbouring memberships are non-zero. fuzzify() satisfies this by
// construction; the reference membership() must too, or the dense reference fires rules that the
// sparse path (correctly) never lists.
// LIBRARY BUG (facl/fuzzy_partition.cpp, FuzzyPartition::membership): at an interior centre of a
// range whose spacing is not exactly representable, e.g. x = centre(2) = -1.6666666666666665 on
// [-5, 5] x 7, |x - centre(1)| / spacing and |x - centre(3)| / spacing round to 0.9999999999999999,
// so BOTH neighbours get a membership of 1.1e-16 and three memberships are non-zero (summing to
// 1 + 2.2e-16). Computing the distance from the same scaled coordinate as fuzzify,
// |(clamp(x) - lo) * inv_spacing - k|, would keep it consistent. This test fails until then.
TEST(FuzzyPartition, AtMostTwoAdjacentMembershipsAreNonZero) {
  std::mt19937_64 rng(321);
  for (const auto& p : kAwkward) {
    std::uniform_real_distribution<double> x_dist(p.lo(), p.hi());
    for (int n = 0; n < 500; ++n) {
      const double x = n < p.count() ? p.centre(n) : x_dist(rng);
      int nonzero = 0, first = -1, last = -1;
      for (int k = 0; k < p.count(); ++k) {
        if (p.membership(k, x) > 0.0) {
          ++nonzero;
          if (first < 0) first = k;
          last = k;
        }
      }
      EXPECT_GE(nonzero, 1);
      EXPECT_LE(last - first, 1) << "[" << p.lo() << ", " << p.hi() << "] x " << p.count() << ", x = " << x
                                 << ": memberships " << first << " .. " << last << " are non-zero, e.g. mu_"
                                 << first << " = " << p.membership(first, x) << ", mu_" << last << " = "
                                 << p.membership(last, x);
    }
  }
}

TEST(FuzzyPartition, NaNThrowsDomainError) {
  const FuzzyPartition p(0.0, 6.0, 4);
  EXPECT_THROW(p.fuzzify(kNaN), std::domain_error);
  EXPECT_THROW(p.fuzzify(-kNaN), std::domain_error);
  for (int k = 0; k < 4; ++k) EXPECT_THROW(p.membership(k, kNaN), std::domain_error);
}

TEST(FuzzyPartition, InvalidConstructorArgumentsThrow) {
  EXPECT_THROW(FuzzyPartition(1.0, 1.0, 4), std::invalid_argument);   // lo == hi
  EXPECT_THROW(FuzzyPartition(2.0, 1.0, 4), std::invalid_argument);   // lo > hi
  EXPECT_THROW(FuzzyPartition(kNaN, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(FuzzyPartition(0.0, kNaN, 4), std::invalid_argument);
  EXPECT_THROW(FuzzyPartition(-kInf, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(FuzzyPartition(0.0, kInf, 4), std::invalid_argument);
  EXPECT_THROW(FuzzyPartition(0.0, 1.0, 1), std::invalid_argument);   // one MF cannot partition
  EXPECT_THROW(FuzzyPartition(0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(FuzzyPartition(0.0, 1.0, -3), std::invalid_argument);
  EXPECT_NO_THROW(FuzzyPartition(0.0, 1.0, 2));  // the smallest valid partition
}

TEST(FuzzyPartition, EqualityComparesRangeAndCount) {
  EXPECT_EQ(FuzzyPartition(0.0, 6.0, 4), FuzzyPartition(0.0, 6.0, 4));
  EXPECT_NE(FuzzyPartition(0.0, 6.0, 4), FuzzyPartition(0.0, 6.0, 5));
  EXPECT_NE(FuzzyPartition(0.0, 6.0, 4), FuzzyPartition(0.0, 7.0, 4));
  EXPECT_NE(FuzzyPartition(0.0, 6.0, 4), FuzzyPartition(-1.0, 6.0, 4));
}

// Found by the policy_file fuzz target: ranges and counts whose spacing, or its inverse, is not a
// finite positive number made fuzzify compute inf * 0 and cast the NaN to int.
TEST(FuzzyPartition, ASpacingThatOverflowsIsRefused) {
  EXPECT_THROW(FuzzyPartition(-1e308, 1e308, 2), std::invalid_argument);  // hi - lo = inf
  EXPECT_THROW(FuzzyPartition(0.0, 1e-300, 2147483647), std::invalid_argument);  // 1 / spacing = inf
  const FuzzyPartition wide(-1e307, 1e307, 3);  // still representable
  EXPECT_EQ(wide.fuzzify(1e308).lower, 1);
}

TEST(FuzzyPartition, BoundsInMessagesAreShort) {
  try {
    FuzzyPartition(1e306, -1e306, 2);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[1e+306, -1e+306]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tdswitch::facl
