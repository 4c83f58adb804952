#pragma once
// A fixed-rate loop on absolute deadlines (docs/design.md 8.3, real time):
//
//   deadline[0]   = start + period
//   deadline[k+1] = deadline[k] + (1 + skipped[k]) * period,
//   skipped[k]    = number of deadlines after deadline[k] that passed before iteration k returned.
//
// The thread sleeps with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until each deadline, so
// errors do not accumulate. An iteration that overruns one or more later deadlines skips them: they
// are counted as missed periods and never caught up in a burst of short periods (ros2_control does
// the same). While running, the thread's timer slack is 1 ns (prctl(PR_SET_TIMERSLACK, 1): measured
// here to tighten wake-ups, docs/middleware-notes.md 4); the previous slack is restored afterwards.
//
// Statistics per iteration: period (wake-up minus the previous wake-up), lateness (wake-up minus its
// deadline) and execution time (callback return minus wake-up). min, max and mean cover the whole
// run; median and p99 (nearest rank) the last `window` iterations, kept in preallocated rings.
// Nothing allocates while running, stats() included.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "runtime/timing_series.hpp"

namespace tdswitch::runtime {

enum class LoopControl { kContinue, kStop };

struct Tick {
  std::uint64_t index = 0;          // iterations before this one
  std::int64_t deadline_ns = 0;     // CLOCK_MONOTONIC
  std::int64_t wakeup_ns = 0;       // CLOCK_MONOTONIC, >= deadline_ns
  std::uint64_t missed_before = 0;  // periods skipped right before this tick (the previous one overran)
  std::uint64_t missed_total = 0;   // periods skipped so far
};

struct LoopStatistics {
  std::chrono::nanoseconds nominal_period{0};
  std::uint64_t iterations = 0;
  std::uint64_t missed_periods = 0;
  LoopPercentiles period;  // iterations - 1 samples
  LoopPercentiles lateness;
  LoopPercentiles exec;
};

std::int64_t monotonic_now_ns() noexcept;  // CLOCK_MONOTONIC

class FixedRateLoop final {
 public:
  static constexpr std::size_t kDefaultWindow = 8192;  // 82 s at 100 Hz

  explicit FixedRateLoop(std::size_t window = kDefaultWindow);  // window >= 1

  // Calls callback(const Tick&) every `period` until it returns LoopControl::kStop (a callback
  // returning void always continues) or stop() is called; returns the statistics. period > 0
  // (std::invalid_argument); not reentrant (std::logic_error). A callback's exception ends the run
  // and propagates.
  template <class Callback>
  LoopStatistics run(std::chrono::nanoseconds period, Callback&& callback);

  // From any thread: the run ends after the current (or next) iteration.
  void stop() noexcept { stop_requested_.store(true, std::memory_order_relaxed); }

  // Of the current or the last run. From the callback too (same thread); O(window).
  LoopStatistics stats() const;

 private:
  using Trampoline = LoopControl (*)(void*, const Tick&);
  LoopStatistics run_impl(std::chrono::nanoseconds period, Trampoline trampoline, void* callback);

  TimingSeries period_;
  TimingSeries lateness_;
  TimingSeries exec_;
  mutable std::vector<std::int64_t> scratch_;
  std::chrono::nanoseconds nominal_period_{0};
  std::uint64_t iterations_ = 0;
  std::uint64_t missed_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
};

template <class Callback>
LoopStatistics FixedRateLoop::run(std::chrono::nanoseconds period, Callback&& callback) {
  using F = std::remove_reference_t<Callback>;
  const Trampoline trampoline = [](void* f, const Tick& tick) -> LoopControl {
    if constexpr (std::is_void_v<std::invoke_result_t<F&, const Tick&>>) {
      (*static_cast<F*>(f))(tick);
      return LoopControl::kContinue;
    } else {
      return (*static_cast<F*>(f))(tick);
    }
  };
  return run_impl(period, trampoline, const_cast<void*>(static_cast<const void*>(std::addressof(callback))));
}

}  // namespace tdswitch::runtime
