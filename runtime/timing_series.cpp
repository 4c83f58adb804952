#include "runtime/timing_series.hpp"

#include <algorithm>

namespace tdswitch::runtime {

TimingSeries::TimingSeries(std::size_t window) : ring_(std::max<std::size_t>(window, 1)) {}

void TimingSeries::clear() noexcept {
  next_ = 0;
  count_ = 0;
  min_ = max_ = 0;
  sum_ = 0.0L;
}

void TimingSeries::add(std::int64_t v) noexcept {
  ring_[next_] = v;
  next_ = next_ + 1 == ring_.size() ? 0 : next_ + 1;
  min_ = count_ == 0 ? v : std::min(min_, v);
  max_ = count_ == 0 ? v : std::max(max_, v);
  sum_ += static_cast<long double>(v);
  ++count_;
}

LoopPercentiles TimingSeries::summarise(std::vector<std::int64_t>& scratch) const noexcept {
  LoopPercentiles p;
  if (count_ == 0) return p;
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(count_, ring_.size()));
  // The newest n values are a contiguous or wrapped range of the ring; order does not matter here.
  std::copy_n(ring_.begin(), n, scratch.begin());
  const auto first = scratch.begin();
  const auto last = first + static_cast<std::ptrdiff_t>(n);
  const std::size_t median = (n - 1) / 2;                                  // lower median
  const std::size_t p99 = std::max<std::size_t>((99 * n + 99) / 100, 1) - 1;  // nearest rank: ceil(0.99 n)
  std::nth_element(first, first + static_cast<std::ptrdiff_t>(median), last);
  p.median_ns = scratch[median];
  std::nth_element(first + static_cast<std::ptrdiff_t>(median), first + static_cast<std::ptrdiff_t>(p99), last);
  p.p99_ns = scratch[p99];
  p.min_ns = min_;
  p.max_ns = max_;
  p.mean_ns = static_cast<double>(sum_ / static_cast<long double>(count_));
  return p;
}

LoopRecorder::LoopRecorder(std::size_t window)
    : period_(window), lateness_(window), exec_(window), round_trip_(window), copy_(window),
      scratch_(copy_.window()) {
  misses_.reserve(kMaxMisses);
}

void LoopRecorder::tick(std::int64_t wakeup_ns, std::int64_t deadline_ns) noexcept {
  std::lock_guard lock(mutex_);
  if (awake_) exec_.add(wakeup_ns - last_wakeup_ns_);  // no ready(): the whole gap was work
  if (ticks_ > 0) period_.add(wakeup_ns - last_wakeup_ns_);
  lateness_.add(wakeup_ns - deadline_ns);
  last_wakeup_ns_ = wakeup_ns;
  awake_ = true;
  ++ticks_;
}

void LoopRecorder::round_trip(std::int64_t sent_ns, std::int64_t done_ns) noexcept {
  std::lock_guard lock(mutex_);
  round_trip_.add(done_ns - sent_ns);
}

void LoopRecorder::ready(std::int64_t now_ns) noexcept {
  std::lock_guard lock(mutex_);
  if (!awake_) return;
  exec_.add(now_ns - last_wakeup_ns_);
  awake_ = false;
}

void LoopRecorder::miss(LoopMiss m) noexcept {
  std::lock_guard lock(mutex_);
  if (misses_.size() < kMaxMisses) misses_.push_back(m);
}

std::vector<LoopMiss> LoopRecorder::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

TickStatistics LoopRecorder::snapshot() const {
  std::lock_guard one_at_a_time(snapshot_mutex_);  // copy_ and scratch_ are shared
  TickStatistics s;
  // One series at a time: the lock covers a copy into copy_'s own storage (same window, no
  // allocation); the percentiles are computed after it is released.
  const auto summarise = [&](const TimingSeries& series) {
    {
      std::lock_guard lock(mutex_);
      copy_ = series;
      if (&series == &period_) s.ticks = ticks_;
    }
    return copy_.summarise(scratch_);
  };
  s.period = summarise(period_);
  s.lateness = summarise(lateness_);
  s.exec = summarise(exec_);
  s.round_trip = summarise(round_trip_);
  return s;
}

}  // namespace tdswitch::runtime
