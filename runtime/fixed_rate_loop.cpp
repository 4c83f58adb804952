#include "runtime/fixed_rate_loop.hpp"

#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

namespace tdswitch::runtime {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

timespec to_timespec(std::int64_t ns) noexcept {
  return {static_cast<time_t>(ns / kNsPerSecond), static_cast<long>(ns % kNsPerSecond)};
}

void sleep_until(std::int64_t deadline_ns) noexcept {
  const timespec t = to_timespec(deadline_ns);
  // Absolute: an interrupted sleep resumes towards the same deadline.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

// Timer slack 1 ns for this thread while it lives, then the previous value.
class TimerSlack final {
 public:
  TimerSlack() : previous_(prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0)) { (void)prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0); }
  ~TimerSlack() {
    if (previous_ > 0) (void)prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(previous_), 0, 0, 0);
  }
  TimerSlack(const TimerSlack&) = delete;
  TimerSlack& operator=(const TimerSlack&) = delete;

 private:
  int previous_;
};

}  // namespace

std::int64_t monotonic_now_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerSecond + t.tv_nsec;
}

FixedRateLoop::FixedRateLoop(std::size_t window)
    : period_(std::max<std::size_t>(window, 1)),
      lateness_(std::max<std::size_t>(window, 1)),
      exec_(std::max<std::size_t>(window, 1)),
      scratch_(std::max<std::size_t>(window, 1)) {}

LoopStatistics FixedRateLoop::stats() const {
  LoopStatistics s;
  s.nominal_period = nominal_period_;
  s.iterations = iterations_;
  s.missed_periods = missed_;
  s.period = period_.summarise(scratch_);
  s.lateness = lateness_.summarise(scratch_);
  s.exec = exec_.summarise(scratch_);
  return s;
}

LoopStatistics FixedRateLoop::run_impl(std::chrono::nanoseconds period, Trampoline trampoline, void* callback) {
  if (period <= std::chrono::nanoseconds::zero())
    throw std::invalid_argument("fixed-rate loop: the period must be > 0, got " + std::to_string(period.count()) +
                                " ns");
  if (running_.exchange(true)) throw std::logic_error("fixed-rate loop: run() is running already");
  struct Running {
    std::atomic<bool>& flag;
    ~Running() { flag.store(false); }
  } running{running_};

  period_.clear();
  lateness_.clear();
  exec_.clear();
  nominal_period_ = period;
  iterations_ = 0;
  missed_ = 0;
  stop_requested_.store(false, std::memory_order_relaxed);
  const TimerSlack slack;

  // Hot loop: no allocation, no throw of its own.
  const std::int64_t p = period.count();
  std::int64_t deadline = monotonic_now_ns() + p;
  std::int64_t previous_wakeup = 0;
  std::uint64_t missed_before = 0;
  for (;;) {
    sleep_until(deadline);
    const std::int64_t wakeup = monotonic_now_ns();
    if (iterations_ > 0) period_.add(wakeup - previous_wakeup);
    lateness_.add(wakeup - deadline);
    previous_wakeup = wakeup;

    const Tick tick{iterations_, deadline, wakeup, missed_before, missed_};
    const LoopControl control = trampoline(callback, tick);
    const std::int64_t end = monotonic_now_ns();
    exec_.add(end - wakeup);
    ++iterations_;
    if (control == LoopControl::kStop || stop_requested_.load(std::memory_order_relaxed)) break;

    // Deadlines strictly before `end` have passed: skip them (count, never catch up).
    missed_before = end > deadline ? static_cast<std::uint64_t>((end - deadline - 1) / p) : 0;
    missed_ += missed_before;
    deadline += static_cast<std::int64_t>(missed_before + 1) * p;
  }
  return stats();
}

}  // namespace tdswitch::runtime
