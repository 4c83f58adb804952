#pragma once
// What `tdswitch-monitor serve` shows live: a thread that reads the domain as `list` and `dash` do
// (RunGraph for the participants and their matches; taps of EpisodeStart, EpisodeResult and
// LoopStats per run, joining late through their transient-local history) and turns what it read
// into batches of JSON, at most one every kBatchPeriod whatever the run's rate. A page gets the
// snapshot first, then the batches after it (monitor/web/app.js merges them).
//
// A batch or snapshot: {"seq": n, "runs": {RUN: {"ended", "participants": [...], "mismatches": [...],
//   "processes": {ROLE: {...}}, "episodes": {AGENT: [[episode, td_std, td_mean, success_ratio, on]]},
//   "changes": [{episode, environment}], "loop": {ROLE: [[t_s, period p50, p99, lateness p50, p99 (ms),
//   misses]]}, "rates": [[t_s, episodes/s, exchanges/s]]}}}; arrays in a batch are what is new, and
//   "processes" holds the roles whose LoopStats came.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "monitor/commands.hpp"

namespace tdswitch::monitor {

class LiveFeed final {
 public:
  static constexpr std::chrono::milliseconds kBatchPeriod{250};

  // Starts the reading thread; `common.run` non-empty: only that run. Throws when DDS fails.
  explicit LiveFeed(const CommonOptions& common);
  ~LiveFeed();
  LiveFeed(const LiveFeed&) = delete;
  LiveFeed& operator=(const LiveFeed&) = delete;

  // The whole state as JSON, and the seq of the last batch it contains.
  std::pair<std::uint64_t, std::string> snapshot() const;
  // The batches after `seq`, waiting up to `wait` for one. False when `seq` is older than the
  // batches kept (the caller sends a snapshot again) or the feed stopped.
  bool batches_after(std::uint64_t seq, std::chrono::milliseconds wait, std::vector<std::pair<std::uint64_t, std::string>>& out) const;
  bool stopped() const;
  void stop();

 private:
  struct State;
  void run(const CommonOptions& common);
  void publish(nlohmann::ordered_json& batch);

  std::unique_ptr<State> state_;  // the thread's; snapshot() reads it under mutex_
  mutable std::mutex mutex_;
  mutable std::condition_variable batch_ready_;
  std::deque<std::pair<std::uint64_t, std::string>> batches_;  // the last ones
  std::uint64_t seq_ = 0;
  bool stopping_ = false;
  std::string error_;
  std::thread thread_;
};

}  // namespace tdswitch::monitor
