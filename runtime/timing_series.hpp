#pragma once
// Order statistics of loop timings without allocating while recording.
//
// TimingSeries keeps the newest `window` values in a preallocated ring: median and p99 (nearest
// rank) cover that window; min, max and mean the whole series.
// LoopRecorder is the plant's record of its real-time ticks (period, lateness, execution, command
// round trip): one thread records, any thread may take a snapshot (for LoopStats, about 1 Hz). A
// mutex guards the rings: uncontended on the hot path except while a snapshot copies one (about
// 12 us for a full ring); the percentiles are computed after the lock is released.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

namespace tdswitch::runtime {

struct LoopPercentiles {
  std::int64_t min_ns = 0;
  std::int64_t median_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
  double mean_ns = 0.0;
};

class TimingSeries final {
 public:
  explicit TimingSeries(std::size_t window);  // window >= 1
  void clear() noexcept;
  void add(std::int64_t v) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  // `scratch` must hold window() values; it is overwritten.
  LoopPercentiles summarise(std::vector<std::int64_t>& scratch) const noexcept;
  std::size_t window() const noexcept { return ring_.size(); }

 private:
  std::vector<std::int64_t> ring_;
  std::size_t next_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  long double sum_ = 0.0L;
};

// One miss of the real-time loop, on CLOCK_MONOTONIC, so that a test can align it with
// cyclictest's wake-ups (its --spike timestamps use the same clock).
struct LoopMiss {
  enum class Kind : std::uint8_t { kDeadline, kPeriod };
  Kind kind = Kind::kDeadline;
  std::int64_t at_ns = 0;  // deadline: the missed deadline; period: the late wake-up
  // deadline: the time the commands had (deadline minus observations out); period: how late the
  // plant was ready for its tick (one period or more)
  std::int64_t span_ns = 0;
};

struct TickStatistics {
  std::uint64_t ticks = 0;
  LoopPercentiles period;      // wake-up minus the previous wake-up
  LoopPercentiles lateness;    // wake-up minus its deadline
  LoopPercentiles exec;        // wake-up until the plant was ready to sleep again
  LoopPercentiles round_trip;  // observations out until every command is in (or the deadline passed)
};

class LoopRecorder final {
 public:
  static constexpr std::size_t kDefaultWindow = 1 << 14;  // 164 s at 100 Hz, 27 min at 10 Hz
  static constexpr std::size_t kMaxMisses = 1024;  // kept with their times; all are counted anyway

  explicit LoopRecorder(std::size_t window = kDefaultWindow);

  // The tick's wake-up and deadline (also ends the previous tick's execution time).
  void tick(std::int64_t wakeup_ns, std::int64_t deadline_ns) noexcept;
  // Observations published at `sent_ns`, the commands complete (or given up) at `done_ns`.
  void round_trip(std::int64_t sent_ns, std::int64_t done_ns) noexcept;
  // The plant is about to sleep until its next tick.
  void ready(std::int64_t now_ns) noexcept;
  // A miss with its time; beyond kMaxMisses only counted (by the caller's counters).
  void miss(LoopMiss m) noexcept;
  std::vector<LoopMiss> misses() const;  // allocates: at the end of the run

  // Any thread. No allocation: LoopStats takes one every second, and the copies of the windows
  // it made per call (640 KiB) churned the heap of a long run (bench/soak.py).
  TickStatistics snapshot() const;

 private:
  mutable std::mutex mutex_;
  TimingSeries period_, lateness_, exec_, round_trip_;
  std::vector<LoopMiss> misses_;  // reserved up front: no allocation on the hot path
  mutable std::mutex snapshot_mutex_;  // one snapshot at a time: it uses the two below
  mutable TimingSeries copy_;          // a series as of the snapshot
  mutable std::vector<std::int64_t> scratch_;
  std::uint64_t ticks_ = 0;
  std::int64_t last_wakeup_ns_ = 0;
  bool awake_ = false;  // between tick() and ready()
};

}  // namespace tdswitch::runtime
