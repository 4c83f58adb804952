#pragma once
// What a deployed switch waits for before it decides: the EpisodeReport of every agent it serves
// (one, or the whole team), episode by episode, whatever order they arrive in. Without DDS
// (SwitchNode carries the reports).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "deploy/drop_counters.hpp"
#include "facl/td_stats.hpp"

namespace tdswitch::deploy {

class ReportAggregator final {
 public:
  // `known`: every agent of the game (a report of another one is counted in unknown_agent); empty:
  // the served ones.
  explicit ReportAggregator(std::vector<std::string> served, std::vector<std::string> known = {});

  // Reports further ahead of next() than this are refused (the EpisodeReport history is 64 deep).
  static constexpr int kWindow = 64;

  // A report of `agent` for `episode` after `steps` steps; false (ignored) when the agent is not
  // served (counted only when the game has no such agent), or, counted per reason in drops(): the
  // statistics are not finite, the std or the count is negative, the count exceeds the steps
  // (invalid); the episode was already decided (stale), is kWindow or more ahead (future), or the
  // agent's report of it is already in (duplicate: the first one, bound to its sender, stays).
  bool add(const std::string& agent, int episode, const facl::TdSummary& td, std::int64_t steps);
  std::uint64_t invalid() const { return drops_.invalid; }
  std::uint64_t future() const { return drops_.future; }
  DropCounters& drops() { return drops_; }
  const DropCounters& drops() const { return drops_; }
  // The served agents' summaries of next(), in their order, once all are in; next() moves on.
  std::optional<std::vector<facl::TdSummary>> take_complete();
  int next() const { return next_; }  // the episode whose reports are awaited
  // A switch resumed from its checkpoint of `episode`: the reports of episode + 1 come next.
  void resume_after(int episode) { next_ = episode + 1; }

 private:
  std::vector<std::string> served_;
  std::vector<std::string> known_;
  std::map<int, std::vector<std::optional<facl::TdSummary>>> reports_;  // episode -> per served agent
  int next_ = 1;
  DropCounters drops_;
};

}  // namespace tdswitch::deploy
