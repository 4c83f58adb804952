#include "studies/parallel_runs.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "experiments/run_output.hpp"

namespace tdswitch::app {

RunsProgress::RunsProgress(double total_weight, int runs, bool quiet, std::string label)
    : total_(total_weight), runs_(runs), quiet_(quiet), live_(::isatty(STDERR_FILENO)), label_(std::move(label)) {}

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
  fmt::print(stderr, "{}{} [{}{}] {}/{} runs, {:.0f} s, ETA {:.0f} s{}", live_ ? "\r\033[K" : "", label_,
             std::string(filled, '#'), std::string(width - filled, '.'), done_, runs_, elapsed, eta,
             live_ && !last ? "" : "\n");
}

namespace {

namespace fs = std::filesystem;

std::string marker_text(const RunRequest& r) {
  std::string text = "experiment: " + r.experiment + "\n";
  if (r.llp) text += "llp: " + r.llp->string() + "\n";
  for (const auto& p : r.more_llps) text += "llp: " + p.string() + "\n";
  if (r.hlp) text += "hlp: " + r.hlp->string() + "\n";
  return text + "---\n" + r.config.to_yaml();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

bool run_is_complete(const RunRequest& r) {
  const fs::path marker = r.out / "complete";
  std::error_code ec;
  if (!fs::exists(marker, ec) || read_text(marker) != marker_text(r)) return false;
  std::vector<fs::path> inputs = r.more_llps;
  if (r.llp) inputs.push_back(*r.llp);
  if (r.hlp) inputs.push_back(*r.hlp);
  const auto done = fs::last_write_time(marker);
  return std::all_of(inputs.begin(), inputs.end(),
                     [&](const fs::path& p) { return fs::exists(p) && fs::last_write_time(p) <= done; });
}

void run_unless_complete(const RunRequest& r) {
  if (run_is_complete(r)) return;
  std::error_code ec;
  fs::remove(r.out / "complete", ec);
  run_experiment(r);
  write_file_atomically(r.out / "complete", marker_text(r));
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
