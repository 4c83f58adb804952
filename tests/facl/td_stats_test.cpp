// TdStats: mean (16) and sample standard deviation (17, divisor T - 1) of one episode's TDs.
#include "facl/td_stats.hpp"

#include <gtest/gtest.h>

namespace tdswitch::facl {
namespace {

TEST(TdStats, EmptyIsAllZero) {
  const TdSummary s = TdStats{}.summary();
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.mean, 0.0);
  EXPECT_EQ(s.std, 0.0);
}

TEST(TdStats, OneValueHasZeroStd) {
  TdStats t;
  t.add(-0.7);
  const TdSummary s = t.summary();
  EXPECT_EQ(s.count, 1);
  EXPECT_DOUBLE_EQ(s.mean, -0.7);
  EXPECT_EQ(s.std, 0.0);
}

TEST(TdStats, MeanAndSampleStdHandComputed) {
  TdStats t;
  for (double d : {1.0, 2.0, 4.0, -3.0}) t.add(d);
  const TdSummary s = t.summary();
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.mean, 1.0, 1e-15);  // (1 + 2 + 4 - 3) / 4
  // deviations 0, 1, 3, -4; squares 0 + 1 + 9 + 16 = 26; 26 / (4 - 1) = 8.666..., sqrt = 2.9439...
  // (a population std, divisor 4, would be sqrt(6.5) = 2.5495)
  EXPECT_NEAR(s.std, 2.943920288775949, 1e-14);
}

TEST(TdStats, TwoValues) {
  TdStats t;
  t.add(0.5);
  t.add(0.25);
  const TdSummary s = t.summary();
  EXPECT_NEAR(s.mean, 0.375, 1e-15);               // (0.5 + 0.25) / 2
  EXPECT_NEAR(s.std, 0.1767766952966369, 1e-15);   // |0.5 - 0.25| / sqrt(2) = 0.25 / 1.41421...
}

// Welford's update keeps the std exact on a large common offset, where the naive sum-of-squares
// formula loses every digit (1e18 + small values).
TEST(TdStats, StableUnderALargeOffset) {
  TdStats t;
  for (double d : {1.0, 2.0, 4.0, -3.0}) t.add(1e9 + d);
  const TdSummary s = t.summary();
  EXPECT_NEAR(s.mean, 1e9 + 1.0, 1e-6);
  EXPECT_NEAR(s.std, 2.943920288775949, 1e-6);
}

TEST(TdStats, ClearStartsOver) {
  TdStats t;
  for (double d : {10.0, -10.0, 3.0}) t.add(d);
  t.clear();
  t.add(2.0);
  t.add(4.0);
  const TdSummary s = t.summary();
  EXPECT_EQ(s.count, 2);
  EXPECT_NEAR(s.mean, 3.0, 1e-15);                // (2 + 4) / 2
  EXPECT_NEAR(s.std, 1.4142135623730951, 1e-15);  // sqrt((1 + 1) / 1)
}

}  // namespace
}  // namespace tdswitch::facl
