#include "experiments/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <fmt/format.h>

namespace tdswitch::experiments {

Progress::Progress(std::string label, int total, std::vector<std::string> agent_names, bool quiet, int first)
    : label_(std::move(label)),
      total_(total),
      first_(first),
      agent_names_(std::move(agent_names)),
      quiet_(quiet),
      live_(::isatty(STDERR_FILENO) != 0),
      start_(Clock::now()),
      last_print_(start_) {}

void Progress::update(int done, std::span<const plant::EpisodeRecord> last) {
  if (quiet_) return;
  const auto now = Clock::now();
  if (now - last_print_ < (live_ ? std::chrono::milliseconds(200) : std::chrono::seconds(5))) return;
  last_print_ = now;
  print(done, last, false);
}

void Progress::finish(int done, std::span<const plant::EpisodeRecord> last) {
  if (!quiet_) print(done, last, true);
}

void Progress::print(int done, std::span<const plant::EpisodeRecord> last, bool final) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0 ? (done - first_) / elapsed : 0.0;
  std::string line = fmt::format("{}: episode {}/{} ({:.0f}%), ", label_, done, total_, 100.0 * done / total_);
  if (exchanges_ > 0) line += fmt::format("{:.0f} exchanges/s", elapsed > 0 ? exchanges_ / elapsed : 0.0);
  else line += fmt::format("{:.0f} episodes/s", rate);
  if (final) line += fmt::format(", done in {:.1f} s", elapsed);
  else if (rate > 0) line += fmt::format(", ETA {:.0f} s", (total_ - done) / rate);
  for (const auto& r : last) line += fmt::format(", {} {:.2f}", agent_names_[r.agent], r.success_ratio);
  if (live_) std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
  else std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace tdswitch::experiments
