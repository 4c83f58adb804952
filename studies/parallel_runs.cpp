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
#include "facl/checkpoint.hpp"

namespace tdswitch::studies {

using experiments::RunRequest;
using experiments::config_hash;
using experiments::run_experiment;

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

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string input_line(const fs::path& p) {
  std::error_code ec;
  const std::string hash = fs::is_regular_file(p, ec) ? config_hash(read_text(p)) : "missing";
  return "input: " + p.string() + " " + hash + "\n";
}

// A stopped run of this request in its own folder, with a checkpoint to continue from.
bool can_resume(const RunRequest& r) {
  if (!r.claim_output || r.checkpoint_role.empty() || !assembly::resumable(r.experiment)) return false;
  const auto status = experiments::read_run_status(r.out);
  if (!status || status->experiment != r.experiment || status->config_hash != config_hash(r.config.to_yaml())) return false;
  std::error_code ec;
  const fs::path dir = r.out / "checkpoints" / r.checkpoint_role;
  return fs::is_directory(dir, ec) && !fs::is_empty(dir, ec);
}

}  // namespace

std::string completion_marker_text(const RunRequest& r) {
  std::string text = "experiment: " + r.experiment + "\n";
  if (r.llp) text += input_line(*r.llp);
  for (const auto& p : r.more_llps) text += input_line(p);
  if (r.hlp) text += input_line(*r.hlp);
  return text + "---\n" + r.config.to_yaml();
}

bool run_is_complete(const RunRequest& r) {
  const fs::path marker = r.out / "complete";
  std::error_code ec;
  if (!fs::is_regular_file(marker, ec)) return false;
  const std::string text = completion_marker_text(r);
  return text.find(" missing\n") == std::string::npos && read_text(marker) == text;
}

void run_unless_complete(const RunRequest& r) {
  if (run_is_complete(r)) return;
  std::error_code ec;
  fs::remove(r.out / "complete", ec);
  RunRequest go = r;
  bool resumed = false;
  if (can_resume(r)) {
    go.resume = true;
    try {
      run_experiment(go);
      resumed = true;
    } catch (const facl::CheckpointError& e) {
      fmt::print(stderr, "{}: cannot resume ({}); running it again from the start\n", r.out.string(), e.what());
    }
  }
  if (!resumed) {
    go.resume = false;
    go.force = r.claim_output;  // a half-written run of this folder is removed first
    run_experiment(go);
  }
  experiments::write_file_atomically(r.out / "complete", completion_marker_text(r));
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
  if (!first_error.empty()) throw experiments::RunError("evaluate: " + first_error);
}

}  // namespace tdswitch::studies
