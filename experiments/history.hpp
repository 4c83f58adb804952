#pragma once
// What a run keeps of every episode, per agent, and the summaries made of it: per agent, per team
// and per scheduled change (summary.json's "agents", "team" and "changes").
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "experiments/run_summary.hpp"
#include "facl/checkpoint.hpp"
#include "plant/episode_driver.hpp"

namespace tdswitch::experiments {

struct History {
  std::vector<std::vector<std::uint8_t>> learning, success;
  std::vector<std::vector<float>> success_ratio;
  explicit History(size_t agents) : learning(agents), success(agents), success_ratio(agents) {}
  void save_state(facl::StateWriter& out) const;
  void load_state(facl::StateReader& in, size_t episodes);  // a checkpoint of `episodes` episodes
  void add(std::span<const plant::EpisodeRecord> records);
};

// Per scheduled change (up to `episodes`): the environment and every agent's view of its segment.
std::vector<ChangeSummary> change_summary(const plant::EnvironmentSchedule& schedule, const History& h,
                                          const std::vector<std::string>& names, int episodes);
std::map<std::string, AgentSummary> agents_summary(const History& h, const std::vector<std::string>& names);
// The team's view: a success when every agent succeeded, a learning episode when any agent learned.
TeamSummary team_summary(const History& h);

}  // namespace tdswitch::experiments
