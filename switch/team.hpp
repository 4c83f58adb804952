#pragma once
// switch.scope=team: one switch decides for every agent of a team, from their TD statistics
// combined (docs/design.md 4.1). Per-agent switches can settle in an asymmetric equilibrium (one never
// learns while its partner does, and the team fails: docs/design.md 6.4); a shared one cannot.
#include <span>

#include "facl/td_stats.hpp"

namespace tdswitch::learning_switch {

enum class TeamCombine {
  kMean,   // the agents' means and stds averaged
  kWorst,  // the statistics of the agent with the largest TD std
};

inline facl::TdSummary combine_td(std::span<const facl::TdSummary> td, TeamCombine how) {
  facl::TdSummary out{0.0, 0.0, 0};
  if (td.empty()) return out;
  if (how == TeamCombine::kWorst) {
    out = td[0];
    for (const auto& t : td)
      if (t.std > out.std) out = t;
    return out;
  }
  for (const auto& t : td) {
    out.mean += t.mean;
    out.std += t.std;
    out.count += t.count;
  }
  out.mean /= static_cast<double>(td.size());
  out.std /= static_cast<double>(td.size());
  return out;
}

}  // namespace tdswitch::learning_switch
