#pragma once
// LoopStats, about 1 Hz, best effort (docs/design.md 8.2): a background thread of each node
// publishes its iteration count, deadline misses and, for the real-time plant, the period, lateness
// and execution-time percentiles of its ticks (LoopRecorder::snapshot). The counters are read
// without locks (relaxed atomics); the hot path pays only the recorder's uncontended mutex.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "runtime/timing_series.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::runtime {

// The counts LoopStats reports, kept by the loop that does the work (the plant's ports extend
// them with their drops): written by that loop's thread, read here with relaxed atomic loads.
struct LoopCounters {
  std::uint64_t steps = 0;            // iterations (exchanges)
  std::uint64_t deadline_misses = 0;  // real time: an answer later than its period
  std::uint64_t missed_periods = 0;   // real time: ticks skipped because an iteration overran
};

// The node's refused samples per reason, as LoopStats carries them (DropCounts in the IDL).
struct DropTally {
  std::uint64_t invalid = 0, wrong_run = 0, stale = 0, future = 0, duplicate = 0, unknown_agent = 0,
                foreign_writer = 0;
};

class LoopStatsPublisher final {
 public:
  LoopStatsPublisher(const Participant& participant, std::string run, std::string role, std::string process,
                     Pacing pacing, std::chrono::nanoseconds period)
      : run_(std::move(run)), role_(std::move(role)), process_(std::move(process)),
        period_(pacing == Pacing::kRealtime ? period.count() : 0),
        publisher_(participant, partition_qos(run_)),
        topic_(make_topic<tdswitch_msg_LoopStats>(participant)),
        writer_(make_writer(publisher_, topic_)),
        thread_([this] { loop(); }) {}
  ~LoopStatsPublisher() { stop(); }
  LoopStatsPublisher(const LoopStatsPublisher&) = delete;
  LoopStatsPublisher& operator=(const LoopStatsPublisher&) = delete;

  void track(const LoopCounters* counters, const LoopRecorder* ticks = nullptr) {
    ticks_.store(ticks);
    counters_.store(counters);
  }
  void count_iteration() { iterations_.fetch_add(1, std::memory_order_relaxed); }
  // Set by the node's own thread at its safe points; published with the next sample.
  void set_drops(const DropTally& drops) {
    std::lock_guard lock(drops_mutex_);
    drops_ = drops;
  }

  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; })) publish();
  }
  void publish() {
    tdswitch_msg_LoopStats s{};
    s.participant = const_cast<char*>(role_.c_str());
    s.run = const_cast<char*>(run_.c_str());
    s.process = const_cast<char*>(process_.c_str());
    s.pid = static_cast<std::int32_t>(::getpid());
    s.nominal_period_ns = period_;
    s.iterations = iterations_.load(std::memory_order_relaxed);
    if (const LoopCounters* c = counters_.load()) {
      s.iterations = __atomic_load_n(&c->steps, __ATOMIC_RELAXED);
      s.deadline_misses = __atomic_load_n(&c->deadline_misses, __ATOMIC_RELAXED);
      s.missed_periods = __atomic_load_n(&c->missed_periods, __ATOMIC_RELAXED);
    }
    if (const LoopRecorder* r = ticks_.load(); r != nullptr && period_ > 0) {
      const TickStatistics t = r->snapshot();
      const auto copy = [](const LoopPercentiles& p, tdswitch_msg_Percentiles& out) {
        out = {p.min_ns, p.median_ns, p.p99_ns, p.max_ns};
      };
      copy(t.period, s.period);
      copy(t.lateness, s.lateness);
      copy(t.exec, s.exec);
    }
    {
      std::lock_guard drops_lock(drops_mutex_);
      s.dropped = {drops_.invalid, drops_.wrong_run,  drops_.stale,         drops_.future,
                   drops_.duplicate, drops_.unknown_agent, drops_.foreign_writer};
    }
    // For watchers only: a failed write is said once on stderr (the call and its code), and the
    // node's run goes on; the next sample a second later tries again.
    const dds_return_t rc = writer_.write_if_watched(s);
    if (rc != DDS_RETCODE_OK && !write_failed_) {
      write_failed_ = true;
      report_dds_error(rc, "dds_write", "writing tdswitch_LoopStats of " + role_);
    }
  }
  bool write_failed_ = false;  // the publishing thread's own

  std::string run_, role_, process_;
  std::int64_t period_;
  Publisher publisher_;
  Topic<tdswitch_msg_LoopStats> topic_;
  Writer<tdswitch_msg_LoopStats> writer_;
  std::atomic<const LoopCounters*> counters_{nullptr};
  std::atomic<const LoopRecorder*> ticks_{nullptr};
  std::atomic<std::uint64_t> iterations_{0};
  std::mutex drops_mutex_;
  DropTally drops_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace tdswitch::runtime
