#include "launch/launch_watch.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string_view>

#include "assembly/parameters.hpp"
#include "runtime/cpu_affinity.hpp"

namespace fs = std::filesystem;

namespace tdswitch::launch {

namespace {

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

}  // namespace

void EpisodesCsvTail::poll() {
  std::error_code ec;
  const auto size = fs::file_size(path_, ec);
  if (ec) return;
  if (size < offset_) offset_ = 0, episodes_ = 0, header_ = true;  // exchanges played stay played
  if (size == offset_) return;
  std::ifstream in(path_, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset_));
  std::string line;
  while (std::getline(in, line) && !in.eof()) {  // eof: a line not ended yet is read next time
    offset_ += line.size() + 1;
    if (header_) {
      header_ = false;
      continue;
    }
    // episode,agent,learning_on,td_mean,td_std,td_count,return,steps,...
    std::vector<std::string_view> f;
    std::string_view rest(line);
    for (int i = 0; i < 8 && !rest.empty(); ++i) {
      const auto comma = rest.find(',');
      f.push_back(rest.substr(0, comma));
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    if (f.size() < 8 || f[1] != agent_) continue;
    ++episodes_;
    if (const int e = std::atoi(std::string(f[0]).c_str()); e > played_before_) {
      // steps + 1: the driver also exchanges the episode's first observation
      exchanges_ += std::strtoull(std::string(f[7]).c_str(), nullptr, 10) + 1;
      played_before_ = e;  // a row read again after a cut is not counted twice
    }
  }
}

void PlacementTrial::observe(std::uint64_t exchanges, int episodes) {
  if (decided_ || episodes == last_episodes_) return;
  last_episodes_ = episodes;
  const auto now = std::chrono::steady_clock::now();
  if (window_start_episodes_ < 0) {  // the first episode end in this placement opens its window
    window_start_episodes_ = episodes;
    window_start_exchanges_ = exchanges;
    window_start_ = now;
    return;
  }
  if (episodes - window_start_episodes_ < kEpisodes) return;
  const double seconds = std::chrono::duration<double>(now - window_start_).count();
  const double rate = seconds > 0 ? (exchanges - window_start_exchanges_) / seconds : 0.0;
  (window_ % 2 == 0 ? pinned_rates_ : spread_rates_).push_back(rate);
  if (++window_ == kWindows) return decide(episodes);
  move(window_ % 2 == 0);
}

void PlacementTrial::unfinished() {
  if (!decided_) note_ = "--cpus auto: CPU " + std::to_string(cpu_) + " (the run ended before both placements were measured)";
}

void PlacementTrial::move(bool to_one_cpu) {
  for (const pid_t pid : nodes_) (void)runtime::pin_threads_of(pid, to_one_cpu ? std::vector<int>{cpu_} : all_);
  window_start_episodes_ = -1;  // the episode under way is not counted
}

void PlacementTrial::decide(int episodes) {
  const double one = mean(pinned_rates_), spread = mean(spread_rates_);
  // Not pinned only when clearly faster: just after a move the threads still sit on the one CPU
  // (the scheduler spreads them over time), so its windows read close to the pinned ones, and
  // on 21 Dec two windows within 4 % led to a run at half the pinned speed.
  pinned_ = spread < kSpreadMargin * one;
  decided_ = true;
  move(pinned_);
  note_ = fmt::format("--cpus auto: {} (measured on episodes 1-{}: {:.0f} exchanges/s on CPU {}, {:.0f} not pinned)",
                      pinned_ ? "CPU " + std::to_string(cpu_) : "not pinned", episodes, one, cpu_, spread);
}


AttemptWatch::AttemptWatch(Deployment& d, WatchState& state, const std::vector<pid_t>& nodes, int resume_from)
    : d_(d),
      state_(state),
      tail_(d.out_dir / "episodes.csv", d.names.front(), std::max(0, resume_from)),
      last_poll_(std::chrono::steady_clock::now()) {
  if (!state_.progress)
    state_.progress.emplace("deploy " + d.experiment, assembly::read_parameters(d.config).episodes.deploy, d.names,
                            d.quiet, std::max(0, resume_from));
  if (!d.trial_cpus.empty() && !state_.placement_decided) trial_.emplace(std::stoi(d.cpus), d.trial_cpus, nodes);
}

std::uint64_t AttemptWatch::read_episodes() {
  const std::uint64_t before = tail_.exchanges();
  tail_.poll();
  state_.played_exchanges += tail_.exchanges() - before;
  return tail_.exchanges() - before;
}

void AttemptWatch::poll() {
  const bool trying = trial_ && !trial_->decided();
  const auto now = std::chrono::steady_clock::now();
  if (now - last_poll_ < (trying ? std::chrono::milliseconds(0) : std::chrono::milliseconds(200))) return;
  last_poll_ = now;
  if (read_episodes() == 0) return;
  if (trying) {
    trial_->observe(tail_.exchanges(), tail_.episodes());
    if (trial_->decided()) {
      state_.placement_decided = true;
      state_.placement_note = trial_->note();
      if (!trial_->pinned()) d_.cpus = "none";
      if (!d_.quiet)
        std::fprintf(stderr, "%stdswitch-launch: %s\n", ::isatty(STDERR_FILENO) ? "\r\033[K" : "",
                     state_.placement_note.c_str());
    }
  }
  state_.progress->set_exchanges(state_.played_exchanges);
  state_.progress->update(tail_.episodes(), {});
}

void AttemptWatch::finish() {
  read_episodes();
  state_.progress->set_exchanges(state_.played_exchanges);
  state_.progress->finish(tail_.episodes(), {});  // ends the live line
  if (trial_ && !trial_->decided()) {
    trial_->unfinished();
    state_.placement_note = trial_->note();
  }
}

}  // namespace tdswitch::launch
