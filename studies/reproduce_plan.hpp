#pragma once
// The plan of `tdswitch reproduce`: every run of both games, with its seeds, budget, schedules and
// switch variants, built from the request without running or writing anything; and the record of
// executing it (studies/reproduce.cpp), which the report's timing section reads.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/cross_evaluation.hpp"
#include "studies/reproduce.hpp"

namespace tdswitch::studies {

// Territory Fig. 7: the fixed oracle learns in the first this many episodes after each change.
inline constexpr int kFig7OracleSpan = 600;

// The territory Fig. 7 oracle at the learned run's own learning budget. Its budget is read from the
// learned run, so its job is made once that run is complete (matched_oracle_job).
struct MatchedOracle {
  std::size_t learned = 0;  // index in ReproducePlan::territory_runs.train
  std::filesystem::path out;
};

struct ReproducePlan {
  std::filesystem::path out;
  bool quick = false;
  bool multi_llp = false;  // the hallway switch trained over LLPs 1-3
  int jobs = 2;  // threads
  std::string command;  // the command line that makes this plan, for the report
  std::vector<std::int64_t> pretrain_seeds, switch_seeds, deploy_seeds;
  std::vector<std::string> hallway_modes, hallway_schedules;
  // Per game: the cross-LLP request (config with the budget, seeds, schedules, modes, variants)
  // and its runs.
  CrossEvaluationRequest hallway, territory;
  CrossEvaluationPlan hallway_runs, territory_runs;
  // Territory Fig. 7: switch training with learning off, always on and the fixed oracle, beside the
  // learned switch's training of the same LLP and seed; then the budget-matched oracles.
  std::vector<CrossEvaluationJob> fig7;
  std::vector<MatchedOracle> fig7_matched;
  // (LLP, switch seed) -> mode (learned, off, on, oracle, oracle-matched) -> run folder.
  std::map<std::pair<std::int64_t, std::int64_t>, std::map<std::string, std::filesystem::path>> fig7_runs;
};

// Checks the request (ConfigError: --seeds or --jobs below 1, or a bad cross-LLP request), makes
// the output folder and its game folders OUT/hallway and OUT/territory (RunError when it cannot),
// and lists the runs; runs nothing.
ReproducePlan plan_reproduce(const ReproduceRequest& request);

// The --quick budget as the report's text lists it, and per game as `--set` arguments (empty lists
// without --quick).
std::string quick_sets_text();
nlohmann::json quick_sets_json(bool quick);

// The Fig. 7 oracle matched to `learned` (complete): learning in the first round(P x f) episodes of
// every period P after a change, f the learned run's defender learning fraction; off for 0 episodes.
CrossEvaluationJob matched_oracle_job(const CrossEvaluationJob& learned, const std::filesystem::path& out);

// What executing a plan took, phase by phase.
struct PhaseRecord {
  std::string name;
  std::size_t runs = 0;  // done in this invocation
  int reused = 0;        // complete before it
  double seconds = 0;
};
struct ExecutionRecord {
  std::vector<PhaseRecord> phases;  // pretraining, switch training, deployment
  nlohmann::json history;  // OUT/timing_history.json: every invocation's phases on this folder
  double run_seconds = 0;
};

}  // namespace tdswitch::studies
