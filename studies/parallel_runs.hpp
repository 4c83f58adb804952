#pragma once
// Independent runs on a few threads, with one progress bar (`tdswitch evaluate`). Runs are
// deterministic, so their results do not depend on the order or the thread.
#include <chrono>
#include <functional>
#include <mutex>
#include <string>

#include "experiments/experiments.hpp"

namespace tdswitch::studies {

// "evaluate [#####.....] done/runs, elapsed, ETA" on stderr: a live line on a terminal, a plain line
// every 10 s otherwise. Each run has a weight (its episodes), so that the ETA of a mix of long and
// short runs is honest. Thread-safe.
class RunsProgress final {
 public:
  RunsProgress(double total_weight, int runs, bool quiet, std::string label = "evaluate");
  void finished(double weight);

 private:
  using Clock = std::chrono::steady_clock;
  std::mutex mutex_;
  double total_, done_weight_ = 0, printed_ = -1e9;
  int runs_, done_ = 0;
  bool quiet_, live_;
  std::string label_;
  Clock::time_point start_ = Clock::now();
};

// A run is complete when OUT/complete exists and records what this request would run: the
// experiment, the effective configuration and a hash of each input policy file's bytes (a retrained
// LLP or switch with other bytes invalidates what used it; one rewritten with the same bytes does
// not). No file times are compared, so a shared file system whose clocks disagree cannot reorder
// it. The marker is written atomically after the run has written everything else, so a run
// interrupted at any moment is not complete. An input that is missing makes the run incomplete.
bool run_is_complete(const experiments::RunRequest& request);
// The marker's text for `request` (reads and hashes its input files; a missing one is "missing").
std::string completion_marker_text(const experiments::RunRequest& request);
// Runs `request` unless it is complete: removes a stale marker, runs, writes the marker. A command's
// own run (claim_output) whose folder holds a stopped run of the same configuration with a
// checkpoint resumes from it (the result equals an uninterrupted run's); any other half-written
// output is removed and the run starts from scratch.
void run_unless_complete(const experiments::RunRequest& request);

// Calls run(i) for i in [0, count) on `threads` threads, and progress.finished(weight(i)) after each.
// The first failure stops what has not started and is rethrown as RunError("evaluate: <what(i)>: ...").
void run_in_parallel(std::size_t count, int threads, const std::function<void(std::size_t)>& run,
                     const std::function<double(std::size_t)>& weight,
                     const std::function<std::string(std::size_t)>& what, RunsProgress& progress);

}  // namespace tdswitch::studies
