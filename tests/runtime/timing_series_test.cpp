// TimingSeries and LoopRecorder against hand-computed statistics, and snapshots taken from another
// thread while one records (what LoopStats does).
#include "runtime/timing_series.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace tdswitch::runtime {
namespace {

TEST(TimingSeries, NearestRankOverTheWindowMinMaxMeanOverAll) {
  TimingSeries s(4);
  std::vector<std::int64_t> scratch(4);
  for (std::int64_t v : {100, 1, 2, 3, 4}) s.add(v);  // the window keeps 1..4; 100 left the ring
  const LoopPercentiles p = s.summarise(scratch);
  EXPECT_EQ(p.median_ns, 2);   // lower median of 1 2 3 4
  EXPECT_EQ(p.p99_ns, 4);      // ceil(0.99 * 4) = 4th
  EXPECT_EQ(p.min_ns, 1);
  EXPECT_EQ(p.max_ns, 100);    // over the whole series
  EXPECT_DOUBLE_EQ(p.mean_ns, 22.0);
  s.clear();
  EXPECT_EQ(s.summarise(scratch).max_ns, 0);
}

TEST(LoopRecorder, PeriodLatenessExecAndRoundTripOfHandMadeTicks) {
  LoopRecorder r(16);
  // Deadlines every 10 ms (in ns: 10'000'000); wake-ups 0.1, 0.3, 0.2 ms late.
  const std::int64_t ms = 1'000'000;
  r.tick(10 * ms + ms / 10, 10 * ms);
  r.round_trip(10 * ms + ms / 10, 10 * ms + ms / 2);  // 0.4 ms
  r.ready(10 * ms + ms);                              // exec 0.9 ms
  r.tick(20 * ms + 3 * ms / 10, 20 * ms);
  r.round_trip(20 * ms + 3 * ms / 10, 20 * ms + ms);  // 0.7 ms
  r.ready(20 * ms + 2 * ms);                          // exec 1.7 ms
  r.tick(30 * ms + 2 * ms / 10, 30 * ms);             // no ready(): exec runs to the next tick
  r.tick(40 * ms, 40 * ms);
  const TickStatistics s = r.snapshot();
  EXPECT_EQ(s.ticks, 4u);
  EXPECT_EQ(s.period.min_ns, 98 * ms / 10);   // 30.2 -> 40.0
  EXPECT_EQ(s.period.max_ns, 102 * ms / 10);  // 10.1 -> 20.3
  EXPECT_EQ(s.lateness.max_ns, 3 * ms / 10);
  EXPECT_EQ(s.lateness.min_ns, 0);
  EXPECT_EQ(s.round_trip.min_ns, 4 * ms / 10);
  EXPECT_EQ(s.round_trip.max_ns, 7 * ms / 10);
  EXPECT_EQ(s.exec.min_ns, 9 * ms / 10);
  EXPECT_EQ(s.exec.max_ns, 98 * ms / 10);  // the tick without ready()
  EXPECT_EQ(s.exec.median_ns, 17 * ms / 10);
}

TEST(LoopRecorder, KeepsTheFirstMissesWithTheirTimesAndNoMore) {
  LoopRecorder r(16);
  EXPECT_TRUE(r.misses().empty());
  for (std::size_t i = 0; i < LoopRecorder::kMaxMisses + 5; ++i)
    r.miss({i % 2 ? LoopMiss::Kind::kPeriod : LoopMiss::Kind::kDeadline, static_cast<std::int64_t>(i) * 1000, 7});
  const auto m = r.misses();
  ASSERT_EQ(m.size(), LoopRecorder::kMaxMisses);
  EXPECT_EQ(m[0].kind, LoopMiss::Kind::kDeadline);
  EXPECT_EQ(m[1].kind, LoopMiss::Kind::kPeriod);
  EXPECT_EQ(m[1].at_ns, 1000);
  EXPECT_EQ(m.back().at_ns, static_cast<std::int64_t>(LoopRecorder::kMaxMisses - 1) * 1000);
}

TEST(LoopRecorder, SnapshotsFromAnotherThreadWhileRecording) {
  LoopRecorder r(1024);
  std::atomic<bool> done{false};
  std::thread reader([&] {
    std::uint64_t last = 0;
    while (!done.load()) {
      const TickStatistics s = r.snapshot();
      EXPECT_GE(s.ticks, last);
      EXPECT_LE(s.lateness.median_ns, s.lateness.max_ns);
      last = s.ticks;
    }
  });
  for (std::int64_t i = 0; i < 200000; ++i) {
    r.tick(i * 10 + 1, i * 10);
    r.ready(i * 10 + 5);
  }
  done.store(true);
  reader.join();
  const TickStatistics s = r.snapshot();
  EXPECT_EQ(s.ticks, 200000u);
  EXPECT_EQ(s.period.median_ns, 10);
  EXPECT_EQ(s.exec.max_ns, 4);
}

}  // namespace
}  // namespace tdswitch::runtime
