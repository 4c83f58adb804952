// Environment and its schedule of changes: fixed lists (docs/design.md 5.2, fig6) and seeded random
// changes every N episodes.
#include "plant/environment.hpp"

#include <algorithm>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tdswitch::plant {
namespace {

Environment hallway_default() { return Environment({{"mass", 1.0}, {"friction", 0.1}}); }

const std::vector<ParameterRange> kRanges = {{"mass", 0.1, 3.0}, {"friction", 0.01, 0.5}};

TEST(Environment, GetAndSet) {
  Environment env = hallway_default();
  EXPECT_EQ(env.get("mass"), 1.0);
  EXPECT_EQ(env.get("friction"), 0.1);
  env.set("friction", 0.3);
  EXPECT_EQ(env.get("friction"), 0.3);
  EXPECT_EQ(env.get("mass"), 1.0);
  EXPECT_THROW(env.get("speed"), std::out_of_range);
  EXPECT_THROW(env.set("speed", 1.0), std::out_of_range);
  ASSERT_EQ(env.values().size(), 2u);
  EXPECT_EQ(env.values()[0].first, "mass");  // order is kept
}

// The paper's fig6 schedule: at 501 b -> 0.01; at 1001 m -> 0.5, b -> 0.05; at 1501 m -> 1.4.
TEST(EnvironmentSchedule, FixedChangesApplyFromTheirEpisodeAndKeepTheRest) {
  const auto s = EnvironmentSchedule::fixed(
      hallway_default(), {{501, {{"friction", 0.01}}}, {1001, {{"mass", 0.5}, {"friction", 0.05}}}, {1501, {{"mass", 1.4}}}});
  EXPECT_EQ(s.initial(), hallway_default());
  EXPECT_EQ(s.at(1), hallway_default());
  EXPECT_EQ(s.at(500), hallway_default());
  EXPECT_EQ(s.at(501).get("mass"), 1.0);  // kept
  EXPECT_EQ(s.at(501).get("friction"), 0.01);
  EXPECT_EQ(s.at(1000).get("friction"), 0.01);
  EXPECT_EQ(s.at(1000).get("mass"), 1.0);
  EXPECT_EQ(s.at(1001).get("mass"), 0.5);
  EXPECT_EQ(s.at(1001).get("friction"), 0.05);
  EXPECT_EQ(s.at(1500).get("mass"), 0.5);
  EXPECT_EQ(s.at(1501).get("mass"), 1.4);
  EXPECT_EQ(s.at(1501).get("friction"), 0.05);  // kept from the previous change
  EXPECT_EQ(s.at(2000).get("mass"), 1.4);
  EXPECT_EQ(s.at(1000000).get("mass"), 1.4);
  EXPECT_FALSE(s.changes_at(1));
  EXPECT_FALSE(s.changes_at(500));
  EXPECT_TRUE(s.changes_at(501));
  EXPECT_FALSE(s.changes_at(502));
  EXPECT_TRUE(s.changes_at(1001));
  EXPECT_TRUE(s.changes_at(1501));
  EXPECT_EQ(s.changes().size(), 3u);
}

TEST(EnvironmentSchedule, NoChanges) {
  const auto s = EnvironmentSchedule::fixed(hallway_default(), {});
  EXPECT_EQ(s.at(1), hallway_default());
  EXPECT_EQ(s.at(99999), hallway_default());
  EXPECT_FALSE(s.changes_at(1));
}

TEST(EnvironmentSchedule, BadFixedSchedulesThrow) {
  // At episode 1 (nothing to change from), out of order, duplicated, and non-positive.
  EXPECT_THROW(EnvironmentSchedule::fixed(hallway_default(), {{1, {{"mass", 2.0}}}}), std::invalid_argument);
  EXPECT_THROW(EnvironmentSchedule::fixed(hallway_default(), {{0, {{"mass", 2.0}}}}), std::invalid_argument);
  EXPECT_THROW(EnvironmentSchedule::fixed(hallway_default(), {{-5, {{"mass", 2.0}}}}), std::invalid_argument);
  EXPECT_THROW(EnvironmentSchedule::fixed(hallway_default(), {{1001, {{"mass", 2.0}}}, {501, {{"mass", 0.5}}}}),
               std::invalid_argument);
  EXPECT_THROW(EnvironmentSchedule::fixed(hallway_default(), {{501, {{"mass", 2.0}}}, {501, {{"mass", 0.5}}}}),
               std::invalid_argument);
  // A parameter the game does not have.
  EXPECT_THROW(EnvironmentSchedule::fixed(hallway_default(), {{501, {{"speed", 2.0}}}}), std::out_of_range);
  EXPECT_NO_THROW(EnvironmentSchedule::fixed(hallway_default(), {{2, {{"mass", 2.0}}}}));
}

TEST(EnvironmentSchedule, RandomChangesAtOnePlusKTimesEvery) {
  const auto s = EnvironmentSchedule::random(hallway_default(), 200, kRanges, 7, 1000);
  // 1 + k * 200 <= 1000 for k = 1..4: 201, 401, 601, 801
  ASSERT_EQ(s.changes().size(), 4u);
  EXPECT_EQ(s.changes()[0].episode, 201);
  EXPECT_EQ(s.changes()[1].episode, 401);
  EXPECT_EQ(s.changes()[2].episode, 601);
  EXPECT_EQ(s.changes()[3].episode, 801);
  EXPECT_EQ(s.at(1), hallway_default());
  EXPECT_EQ(s.at(200), hallway_default());
  EXPECT_TRUE(s.changes_at(201));
  EXPECT_FALSE(s.changes_at(200));
  EXPECT_FALSE(s.changes_at(202));
  for (const auto& c : s.changes()) {
    ASSERT_EQ(c.set.size(), 2u);
    EXPECT_EQ(c.set[0].first, "mass");
    EXPECT_GE(c.set[0].second, 0.1);
    EXPECT_LE(c.set[0].second, 3.0);
    EXPECT_EQ(c.set[1].first, "friction");
    EXPECT_GE(c.set[1].second, 0.01);
    EXPECT_LE(c.set[1].second, 0.5);
    EXPECT_EQ(s.at(c.episode).get("mass"), c.set[0].second);
    EXPECT_EQ(s.at(c.episode + 199).get("friction"), c.set[1].second);
  }
  // The last episode counts: 1001 is included when 1001 episodes are played.
  EXPECT_EQ(EnvironmentSchedule::random(hallway_default(), 200, kRanges, 7, 1001).changes().size(), 5u);
  // Every episode after the first.
  EXPECT_EQ(EnvironmentSchedule::random(hallway_default(), 1, kRanges, 7, 10).changes().size(), 9u);
}

TEST(EnvironmentSchedule, RandomIsDeterministicPerSeed) {
  const auto a = EnvironmentSchedule::random(hallway_default(), 100, kRanges, 42, 2000);
  const auto b = EnvironmentSchedule::random(hallway_default(), 100, kRanges, 42, 2000);
  const auto c = EnvironmentSchedule::random(hallway_default(), 100, kRanges, 43, 2000);
  ASSERT_EQ(a.changes().size(), 19u);
  ASSERT_EQ(c.changes().size(), 19u);
  int differ = 0;
  for (size_t i = 0; i < a.changes().size(); ++i) {
    EXPECT_EQ(a.changes()[i].episode, b.changes()[i].episode);
    EXPECT_EQ(a.changes()[i].set, b.changes()[i].set);
    if (a.changes()[i].set != c.changes()[i].set) ++differ;
  }
  EXPECT_EQ(differ, 19) << "another seed should give other values";
  // Values actually vary from change to change and spread over the range.
  double lo = 1e9, hi = -1e9;
  for (const auto& ch : a.changes()) {
    lo = std::min(lo, ch.set[0].second);
    hi = std::max(hi, ch.set[0].second);
  }
  EXPECT_GT(hi - lo, 1.0);
}

TEST(EnvironmentSchedule, RandomRejectsABadPeriod) {
  EXPECT_THROW(EnvironmentSchedule::random(hallway_default(), 0, kRanges, 1, 100), std::invalid_argument);
  EXPECT_THROW(EnvironmentSchedule::random(hallway_default(), -3, kRanges, 1, 100), std::invalid_argument);
  EXPECT_THROW(EnvironmentSchedule::random(hallway_default(), 10, {{"speed", 0.0, 1.0}}, 1, 100), std::out_of_range);
}

}  // namespace
}  // namespace tdswitch::plant
