#pragma once
// `tdswitch evaluate`: hallway-deploy for several seeds and switch modes on one schedule, as a
// plan run in parallel (or written by --plan for `tdswitch sweep`), summarised in one table (OUT/evaluation.md, OUT/evaluation.json): per mode and seed the
// overall success and learning episodes, and per change the first failure, the first learning
// episode, the learning episodes and the episode the success ratio was back at the recovered level
// (EvaluationCriteria, experiments/segment_judgement.hpp); means and spread over seeds. The
// learned mode runs once per given HLP (one per switch-training seed).
#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "experiments/experiments.hpp"

namespace tdswitch::studies {

struct EvaluationRequest {
  std::filesystem::path out;
  assembly::Config config;  // applies to every run; switch.mode is set per mode
  std::filesystem::path llp;
  std::vector<std::filesystem::path> hlps;  // the learned mode is evaluated for each
  std::vector<std::int64_t> seeds;  // deployment seeds
  std::vector<std::string> modes;  // learned, off, on, threshold
  int jobs = 2;
  bool quiet = false;
  std::stop_token stop;  // the process's stop request: every run stops after an episode (facl::Interrupted)
};

// Refuses a request without seeds or modes, with a bad mode, or with `learned` and no HLP.
void check_evaluation_request(const EvaluationRequest& request);
// Every run the evaluation makes, in the report's order: each mode asked for and `off` and `on`
// (which every segment is judged against), the learned mode once per HLP, each for every seed.
std::vector<experiments::RunRequest> evaluation_runs(const EvaluationRequest& request);
// OUT/evaluation.md and .json from the finished runs (printed unless quiet).
void write_evaluation_report(const EvaluationRequest& request);
// The plan of the runs (studies/sweep_studies.hpp), run on `jobs` threads, then the report.
void run_evaluation(const EvaluationRequest& request);

}  // namespace tdswitch::studies
