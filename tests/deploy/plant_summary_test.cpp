// merge_plant_summary: what tdswitch-plant adds to summary.json (no DDS entity is made here).
#include "deploy/plant_summary.hpp"

#include <gtest/gtest.h>

namespace tdswitch::deploy {
namespace {

PlantSummaryInput lockstep_input() {
  PlantSummaryInput in;
  in.run = "r1";
  in.domain = 3;
  in.pace = "lockstep";
  in.counters.steps = 120;
  in.counters.drops.stale = 1;
  in.counters.drops.future = 1;
  in.counters.drops.invalid = 1;
  in.counters.drops.foreign_writer = 3;
  in.counters.drops.add_foreign_role("rogue");
  in.counters.resent = 4;
  return in;
}

TEST(PlantSummary, AddsTheTransportCountersToTheRunsSummary) {
  const auto s = merge_plant_summary(nlohmann::json{{"episodes", 10}}, lockstep_input());
  EXPECT_EQ(s["episodes"], 10);  // the run's own keys stay
  EXPECT_EQ(s["dds"]["run"], "r1");
  EXPECT_EQ(s["dds"]["domain"], 3);
  EXPECT_EQ(s["dds"]["steps"], 120);
  EXPECT_EQ(s["dds"]["dropped_stale"], 2);
  EXPECT_EQ(s["dds"]["dropped_invalid"], 1);
  EXPECT_EQ(s["dds"]["dropped"]["future"], 1);
  EXPECT_EQ(s["dds"]["dropped"]["foreign_writer"], 3);
  EXPECT_EQ(s["dds"]["dropped"]["foreign_writer_roles"][0], "rogue");
  EXPECT_EQ(s["dds"]["resent_observations"], 4);
  EXPECT_FALSE(s.contains("realtime"));
  EXPECT_FALSE(s.contains("error"));
}

TEST(PlantSummary, RealTimeAddsTickStatisticsInMicroseconds) {
  PlantSummaryInput in = lockstep_input();
  in.pace = "realtime";
  in.period_s = 0.01;
  in.counters.deadline_misses = 5;
  in.ticks.ticks = 1000;
  in.ticks.lateness.median_ns = 73000;
  in.ticks.round_trip.p99_ns = 450000;
  const auto s = merge_plant_summary(nlohmann::json::object(), in);
  EXPECT_EQ(s["realtime"]["ticks"], 1000);
  EXPECT_EQ(s["realtime"]["deadline_misses"], 5);
  EXPECT_DOUBLE_EQ(s["realtime"]["lateness_median_us"].get<double>(), 73.0);
  EXPECT_DOUBLE_EQ(s["realtime"]["round_trip_us"]["p99"].get<double>(), 450.0);
  EXPECT_EQ(s["realtime"]["cpus"], "not pinned");
}

TEST(PlantSummary, ExchangesPerSecondArePlantStepsOverTheWallTime) {
  const auto s = merge_plant_summary(nlohmann::json{{"wall_time_s", 4.0}}, lockstep_input());
  EXPECT_DOUBLE_EQ(s["exchanges_per_s"].get<double>(), 30.0);  // 120 steps in 4 s
  EXPECT_FALSE(merge_plant_summary(nlohmann::json::object(), lockstep_input()).contains("exchanges_per_s"));
}

TEST(PlantSummary, RealTimeKeepsEachMissWithItsMonotonicTime) {
  PlantSummaryInput in = lockstep_input();
  in.pace = "realtime";
  in.misses = {{runtime::LoopMiss::Kind::kDeadline, 5'000'000'000, 10'000'000},
               {runtime::LoopMiss::Kind::kPeriod, 6'000'000'000, 23'000'000}};
  const auto s = merge_plant_summary(nlohmann::json::object(), in);
  const auto& m = s["realtime"]["misses"];
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0]["kind"], "deadline");
  EXPECT_EQ(m[0]["at_ns"], 5'000'000'000);
  EXPECT_EQ(m[0]["span_ns"], 10'000'000);
  EXPECT_EQ(m[1]["kind"], "period");
  EXPECT_EQ(m[1]["span_ns"], 23'000'000);
  in.misses.clear();
  EXPECT_TRUE(merge_plant_summary(nlohmann::json::object(), in)["realtime"]["misses"].empty());
}

TEST(PlantSummary, AfterAFailureStartsFreshWithTheCountersAndTheError) {
  PlantSummaryInput in = lockstep_input();
  in.error = "lost participant controller/diana (run r1, episode 4)";
  const auto s = merge_plant_summary(nlohmann::json{{"stale", true}}, in);
  EXPECT_FALSE(s.contains("stale"));
  EXPECT_EQ(s["dds"]["steps"], 120);
  EXPECT_EQ(s["error"], in.error);
}

}  // namespace
}  // namespace tdswitch::deploy
