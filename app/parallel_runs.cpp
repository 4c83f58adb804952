#include "app/parallel_runs.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fmt/format.h>
#include <thread>
#include <vector>

#include "app/run_output.hpp"

namespace tdswitch::app {

RunsProgress::RunsProgress(double total_weight, int runs, bool quiet)
    : total_(total_weight), runs_(runs), quiet_(quiet), live_(::isatty(STDERR_FILENO)) {}

void RunsProgress::finished(double weight) {
  std::lock_guard lock(mutex_);
  done_weight_ += weight;
  ++done_;
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const bool last = done_ == runs_;
  if (!live_ && !last && elapsed - printed_ < 10) return;
  printed_ = elapsed;
  const int width = 30;
  const double f = total_ > 0 ? std::min(1.0, done_weight_ / total_) : 1.0;
  const int filled = static_cast<int>(f * width);
  const double eta = f > 0 ? elapsed / f * (1 - f) : 0.0;
  fmt::print(stderr, "{}evaluate [{}{}] {}/{} runs, {:.0f} s, ETA {:.0f} s{}", live_ ? "\r\033[K" : "",
             std::string(filled, '#'), std::string(width - filled, '.'), done_, runs_, elapsed, eta,
             live_ && !last ? "" : "\n");
}

void run_in_parallel(std::size_t count, int threads, const std::function<void(std::size_t)>& run,
                     const std::function<double(std::size_t)>& weight,
                     const std::function<std::string(std::size_t)>& what, RunsProgress& progress) {
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::string first_error;
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        run(i);
      } catch (const std::exception& e) {
        std::lock_guard g(lock);
        if (first_error.empty()) first_error = fmt::format("{}: {}", what(i), e.what());
        next = count;
      }
      progress.finished(weight(i));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!first_error.empty()) throw RunError("evaluate: " + first_error);
}

}  // namespace tdswitch::app
