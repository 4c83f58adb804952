// ReportAggregator without DDS: a switch decides for an episode once every served agent reported.
#include "deploy/report_aggregator.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace tdswitch::deploy {
namespace {

TEST(ReportAggregator, WaitsForEveryServedAgentInTheirOrderWhateverTheArrival) {
  ReportAggregator a({"diana", "sharon"});
  EXPECT_TRUE(a.add("sharon", 1, {2.0, 0.5, 10}, 100));
  EXPECT_FALSE(a.take_complete());
  EXPECT_TRUE(a.add("diana", 1, {1.0, 0.25, 12}, 100));
  const auto td = a.take_complete();
  ASSERT_TRUE(td);
  ASSERT_EQ(td->size(), 2u);
  EXPECT_EQ((*td)[0].mean, 1.0);  // diana first, as served
  EXPECT_EQ((*td)[1].count, 10);
  EXPECT_EQ(a.next(), 2);
  EXPECT_FALSE(a.take_complete());
}

TEST(ReportAggregator, IgnoresOtherAgentsAndDecidedEpisodesAndKeepsLaterOnes) {
  ReportAggregator a({"diana"});
  EXPECT_FALSE(a.add("sharon", 1, {}, 100));
  EXPECT_TRUE(a.add("diana", 2, {2.0, 0.0, 1}, 100));  // early: kept for later
  EXPECT_TRUE(a.add("diana", 1, {1.0, 0.0, 1}, 100));
  EXPECT_EQ(a.take_complete()->front().mean, 1.0);
  EXPECT_FALSE(a.add("diana", 1, {9.0, 0.0, 1}, 100));  // episode 1 is decided
  EXPECT_EQ(a.drops().stale, 1u);
  EXPECT_EQ(a.take_complete()->front().mean, 2.0);
  EXPECT_EQ(a.next(), 3);
}

TEST(ReportAggregator, ARepeatedReportIsADuplicateTheFirstStays) {
  ReportAggregator a({"diana"});
  EXPECT_TRUE(a.add("diana", 1, {1.0, 0.0, 1}, 100));
  EXPECT_FALSE(a.add("diana", 1, {3.0, 0.0, 1}, 100));
  EXPECT_EQ(a.drops().duplicate, 1u);
  EXPECT_EQ(a.take_complete()->front().mean, 1.0);
}

TEST(ReportAggregator, CountsStaleUnknownAgentsAndCountsBeyondTheSteps) {
  ReportAggregator a({"diana"}, {"diana", "sharon"});
  EXPECT_FALSE(a.add("sharon", 1, {1.0, 0.0, 1}, 100));   // another switch's: not counted
  EXPECT_FALSE(a.add("mallory", 1, {1.0, 0.0, 1}, 100));  // no such agent
  EXPECT_EQ(a.drops().unknown_agent, 1u);
  EXPECT_FALSE(a.add("diana", 1, {1.0, 0.0, std::int64_t{1} << 62}, 100));  // td_count > steps
  EXPECT_FALSE(a.add("diana", 1, {1.0, 0.0, 1}, -1));
  EXPECT_EQ(a.invalid(), 2u);
  EXPECT_TRUE(a.add("diana", 1, {1.0, 0.0, 100}, 100));  // as many TD errors as steps: fine
  ASSERT_TRUE(a.take_complete());
  EXPECT_FALSE(a.add("diana", 1, {1.0, 0.0, 1}, 100));
  EXPECT_EQ(a.drops().stale, 1u);
}

TEST(ReportAggregator, RefusesInvalidStatisticsAndFarFutureEpisodes) {
  ReportAggregator a({"diana"});
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(a.add("diana", 1, {nan, 0.1, 10}, 100));
  EXPECT_FALSE(a.add("diana", 1, {0.0, inf, 10}, 100));
  EXPECT_FALSE(a.add("diana", 1, {0.0, -1.0, 10}, 100));  // a std is never negative
  EXPECT_FALSE(a.add("diana", 1, {0.0, 0.1, -5}, 100));
  EXPECT_EQ(a.invalid(), 4u);
  EXPECT_FALSE(a.take_complete()) << "nothing invalid was kept";
  EXPECT_FALSE(a.add("diana", 1 + ReportAggregator::kWindow, {0.0, 0.1, 10}, 100));  // too far ahead
  EXPECT_EQ(a.future(), 1u);
  EXPECT_TRUE(a.add("diana", ReportAggregator::kWindow, {0.0, 0.1, 10}, 100));  // the farthest accepted
  EXPECT_TRUE(a.add("diana", 1, {0.01, 0.2, 10}, 100));
  const auto td = a.take_complete();
  ASSERT_TRUE(td);
  EXPECT_EQ((*td)[0].std, 0.2);
}

TEST(ReportAggregator, WithResultsAnEpisodeIsCompleteOnceEveryOutcomeIsInToo) {
  ReportAggregator a({"diana", "sharon"}, {}, /*with_results=*/true);
  EXPECT_TRUE(a.add("diana", 1, {1.0, 0.25, 12}, 100));
  EXPECT_TRUE(a.add("sharon", 1, {2.0, 0.5, 10}, 100));
  EXPECT_FALSE(a.take_complete()) << "no outcome yet";
  EXPECT_TRUE(a.add_result("sharon", 1, false));
  EXPECT_FALSE(a.take_complete());
  EXPECT_TRUE(a.add_result("diana", 1, true));
  EXPECT_FALSE(a.add_result("diana", 1, false)) << "a second outcome is a duplicate";
  EXPECT_EQ(a.drops().duplicate, 1u);
  ASSERT_TRUE(a.take_complete());
  EXPECT_EQ(a.success(), (std::vector<std::uint8_t>{1, 0}));
  EXPECT_FALSE(a.add_result("diana", 1, true)) << "episode 1 is decided";
  EXPECT_EQ(a.drops().stale, 1u);
  EXPECT_FALSE(a.add_result("diana", 1 + ReportAggregator::kWindow + 1, true));
  EXPECT_EQ(a.drops().future, 1u);
  EXPECT_FALSE(a.add_result("mallory", 2, true));
  EXPECT_EQ(a.drops().unknown_agent, 1u);
}

}  // namespace
}  // namespace tdswitch::deploy
