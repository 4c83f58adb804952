// RateWindow: what `tdswitch-monitor hz` prints, over the last `window` periods.
#include "monitor/rate.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace tdswitch::monitor {
namespace {

constexpr std::int64_t kMs = 1000000;

TEST(RateWindow, NoPeriodUntilTwoEvents) {
  RateWindow w(10);
  EXPECT_EQ(w.stats().periods, 0u);
  w.add(5 * kMs);
  EXPECT_EQ(w.stats().periods, 0u);
  w.add(15 * kMs);
  EXPECT_EQ(w.stats().periods, 1u);
  EXPECT_DOUBLE_EQ(w.stats().rate_hz, 100.0);
}

TEST(RateWindow, StatisticsOfThePeriodsInTheWindow) {
  RateWindow w(10);
  for (const std::int64_t t : {0, 10, 30, 40, 60}) w.add(t * kMs);  // periods 10, 20, 10, 20 ms
  const RateStats s = w.stats();
  EXPECT_EQ(s.periods, 4u);
  EXPECT_NEAR(s.rate_hz, 1.0 / 0.015, 1e-9);
  EXPECT_NEAR(s.min_s, 0.010, 1e-15);
  EXPECT_NEAR(s.max_s, 0.020, 1e-15);
  EXPECT_NEAR(s.std_s, 0.005, 1e-12);  // population standard deviation, as ros2 topic hz
}

TEST(RateWindow, KeepsOnlyTheLastPeriodsAndIgnoresEventsNotAfterThePrevious) {
  RateWindow w(2);
  for (const std::int64_t t : {0, 100, 110, 120}) w.add(t * kMs);  // periods 100, 10, 10: the first leaves
  w.add(120 * kMs);  // a duplicate
  w.add(50 * kMs);   // a step back
  const RateStats s = w.stats();
  EXPECT_EQ(s.periods, 2u);
  EXPECT_NEAR(s.rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(s.max_s, 0.010, 1e-15);
  EXPECT_THROW(RateWindow(0), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::monitor
