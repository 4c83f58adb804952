#pragma once
// What a deployed switch waits for before it decides: the EpisodeReport of every agent it serves
// (one, or the whole team), episode by episode, whatever order they arrive in. Without DDS
// (SwitchNode carries the reports).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "facl/td_stats.hpp"

namespace tdswitch::deploy {

class ReportAggregator final {
 public:
  explicit ReportAggregator(std::vector<std::string> served);

  // A report of `agent` for `episode`; false (ignored) when the agent is not served or the episode
  // was already decided. A repeated report replaces the earlier one.
  bool add(const std::string& agent, int episode, const facl::TdSummary& td);
  // The served agents' summaries of next(), in their order, once all are in; next() moves on.
  std::optional<std::vector<facl::TdSummary>> take_complete();
  int next() const { return next_; }  // the episode whose reports are awaited

 private:
  std::vector<std::string> served_;
  std::map<int, std::vector<std::optional<facl::TdSummary>>> reports_;  // episode -> per served agent
  int next_ = 1;
};

}  // namespace tdswitch::deploy
