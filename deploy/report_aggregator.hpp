#pragma once
// What a deployed switch waits for before it decides: the EpisodeReport of every agent it serves
// (one, or the whole team) and, when asked for, the plant's EpisodeResult of each (the outcome),
// episode by episode, whatever order they arrive in. Without DDS (SwitchNode carries the samples).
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
  explicit ReportAggregator(std::vector<std::string> served, std::vector<std::string> known = {},
                            bool with_results = false);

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
  // The plant's outcome of `agent` in `episode`; the same refusals as add() (but for the statistics).
  bool add_result(const std::string& agent, int episode, bool success);
  // The served agents' summaries of next(), in their order, once all are in (and all outcomes, with
  // results); next() moves on.
  std::optional<std::vector<facl::TdSummary>> take_complete();
  // The served agents' outcomes (1 = success) of the episode take_complete last returned; all 1
  // without results.
  const std::vector<std::uint8_t>& success() const { return success_; }
  int next() const { return next_; }  // the episode whose reports are awaited
  // A switch resumed from its checkpoint of `episode`: the reports of episode + 1 come next.
  void resume_after(int episode) { next_ = episode + 1; }

 private:
  std::vector<std::string> served_;
  std::vector<std::string> known_;
  // Where `agent`'s slot of `episode` is, or nullptr (counted) when the episode is refused.
  template <class Slot>
  Slot* slot_of(std::map<int, std::vector<Slot>>& by_episode, const std::string& agent, int episode);
  std::map<int, std::vector<std::optional<facl::TdSummary>>> reports_;  // episode -> per served agent
  std::map<int, std::vector<std::optional<bool>>> results_;  // episode -> per served agent
  bool with_results_;
  std::vector<std::uint8_t> success_;
  int next_ = 1;
  DropCounters drops_;
};

}  // namespace tdswitch::deploy
