#pragma once
// What `tdswitch reproduce` reads back from its finished runs: the columns of episodes.csv, the
// territory's Fig. 7 metrics and the hallway's per-change reaction and recovery.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/run_summary.hpp"

namespace tdswitch::studies {

// The TD-std spike: the largest td_std in this many episodes after a change (and the level before
// it: the mean over as many episodes before).
inline constexpr int kSpikeEpisodes = 20;

// RunError naming the file when it cannot be read.
nlohmann::json read_json(const std::filesystem::path& path);
// The summary of `agent` in a run's summary; RunError naming both when the run has no such agent.
const experiments::AgentSummary& agent_summary(const experiments::RunSummary& summary, const std::string& agent);

// The columns of episodes.csv the report reads, per agent (episode e at index e - 1).
struct Series {
  std::vector<std::string> agents;
  std::vector<std::vector<double>> td_mean, td_std, success_ratio;
  std::vector<std::vector<char>> learning, success;
  // The index of agent `name` (RunError when the file has no such agent).
  int agent(const std::string& name) const;
};
// RunError when the file cannot be read or lacks a column. A line cut short is skipped: only an
// interrupted run can have one, and the report reads finished runs.
Series read_series(const std::filesystem::path& episodes_csv);

// The defender's mean |TD mean|, TD std and learning fraction over the episodes from the first
// change on, the team's learning fraction and the invader's win ratio, of a territory run.
nlohmann::json territory_metrics(const std::filesystem::path& run);

// The learned switch's reaction and recovery at the changes of hallway deployments, summed over
// runs (one change of a schedule, or every change pooled).
struct ChangeStats {
  std::vector<double> spike, before, on_after_change, on_after_failure, learning_to_95, learning_to_100;
  int runs = 0, failed = 0, never_on = 0, not_95 = 0, not_100 = 0;
  void add(const ChangeStats& other);
};
// Adds one run's change (an entry of its summary's changes) with that run's episodes.
void add_change_stats(const experiments::ChangeSummary& change, const Series& series, ChangeStats& stats);
nlohmann::json change_stats_json(const ChangeStats& stats);

}  // namespace tdswitch::studies
