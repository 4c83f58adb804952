#pragma once
// The state `tdswitch-monitor dash` shows, fed from the run's samples, and its rendering into at
// most 80x24 characters (pure: no terminal, no DDS; the main loop draws the lines).
//
//   per agent:   the switch state in force (EpisodeStart.learning), the episode, the success ratio
//                (EpisodeResult: the plant's window; the territory's win ratio), TD mean and std of
//                the last episode and a sparkline of the TD std of recent episodes
//   run:         the environment in force and the episodes of the last changes (EpisodeStart)
//   per process: loop timing from LoopStats (nominal period, measured rate, lateness p99, misses)
//                and whether discovery still sees its participant
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "monitor/topic_tap.hpp"

namespace tdswitch::monitor {

struct AgentView {
  bool learning_on = false;
  bool have_result = false;
  std::int64_t result_episode = 0;
  double success_ratio = 0.0;
  double td_mean = 0.0;
  double td_std = 0.0;
  std::string outcome;
  std::deque<double> recent_td_std;  // oldest first
};

struct ProcessView {
  std::string process;
  std::string pid;
  bool alive = true;
  bool have_stats = false;
  std::int64_t nominal_period_ns = 0;  // 0: lockstep
  std::uint64_t iterations = 0;
  double rate_per_s = 0.0;  // iterations per second between the last two LoopStats
  std::int64_t lateness_p99_ns = 0;
  std::uint64_t misses = 0;  // deadline misses + missed periods
  std::int64_t last_source_ns = 0;
};

class DashState final {
 public:
  static constexpr std::size_t kSparkEpisodes = 24;

  explicit DashState(std::string run) : run_(std::move(run)) {}

  void on_episode_start(const Json& s);
  void on_episode_result(const Json& s);
  void on_loop_stats(const Json& s, std::int64_t source_ns);
  void set_process(const std::string& role, const std::string& process, const std::string& pid, bool alive);

  // The frame: at most `height` lines of at most `width` columns. `unicode`: block-character
  // sparklines, else ASCII.
  std::vector<std::string> render(int width, int height, bool unicode) const;

  std::int64_t episode() const { return episode_; }
  bool has_data() const { return episode_ > 0 || !agents_.empty(); }

 private:
  std::string run_;
  std::int64_t episode_ = 0;
  std::vector<std::pair<std::string, double>> environment_;
  std::vector<std::int64_t> changes_;  // episodes whose start changed the environment, ascending
  std::vector<std::string> agent_order_;
  std::map<std::string, AgentView> agents_;
  std::map<std::string, ProcessView> processes_;  // by role
};

// A sparkline of `values` scaled to their own range; `unicode`: U+2581..U+2588, else " .:-=+*#".
std::string sparkline(const std::deque<double>& values, bool unicode);

}  // namespace tdswitch::monitor
