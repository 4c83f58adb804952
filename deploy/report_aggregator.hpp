#pragma once
// What a deployed switch waits for before it decides: the EpisodeReport of every agent it serves
// (one, or the whole team), episode by episode, whatever order they arrive in. Without DDS
// (SwitchNode carries the reports).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "facl/td_stats.hpp"

namespace tdswitch::deploy {

class ReportAggregator final {
 public:
  explicit ReportAggregator(std::vector<std::string> served);

  // Reports further ahead of next() than this are refused (the EpisodeReport history is 64 deep).
  static constexpr int kWindow = 64;

  // A report of `agent` for `episode`; false (ignored) when the agent is not served, the episode
  // was already decided, is kWindow or more ahead (counted in future()), or the statistics are not
  // finite, the std is negative or the count is (counted in invalid()). A repeated report replaces
  // the earlier one.
  bool add(const std::string& agent, int episode, const facl::TdSummary& td);
  std::uint64_t invalid() const { return invalid_; }
  std::uint64_t future() const { return future_; }
  // The served agents' summaries of next(), in their order, once all are in; next() moves on.
  std::optional<std::vector<facl::TdSummary>> take_complete();
  int next() const { return next_; }  // the episode whose reports are awaited

 private:
  std::vector<std::string> served_;
  std::map<int, std::vector<std::optional<facl::TdSummary>>> reports_;  // episode -> per served agent
  int next_ = 1;
  std::uint64_t invalid_ = 0, future_ = 0;
};

}  // namespace tdswitch::deploy
