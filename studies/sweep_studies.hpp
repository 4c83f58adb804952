#pragma once
// The studies as sweeps (studies/sweep_plan): the plan of an evaluation of one LLP, of a cross-LLP
// evaluation or of a reproduction, its request as plan.json keeps it, and the report collected from
// its finished jobs. `tdswitch evaluate` and `tdswitch reproduce` without --plan write their plan into
// their output folder, run it on the local pool and collect it: one code path for every way of
// running.
#include <filesystem>
#include <optional>
#include <vector>

#include "studies/cross_evaluation.hpp"
#include "studies/evaluation.hpp"
#include "studies/reproduce.hpp"
#include "studies/sweep_runs.hpp"

namespace tdswitch::studies {

// The plans; the request's output folder is made absolute first. ConfigError for a bad request.
SweepPlan evaluation_sweep(const EvaluationRequest& request, const std::string& executable);
SweepPlan cross_evaluation_sweep(const CrossEvaluationRequest& request, const std::string& executable);
SweepPlan reproduce_sweep(const ReproduceRequest& request, const std::string& executable);

// How the local pool went, for a report made right after it (nullopt: from the timing records).
struct LocalExecution {
  std::vector<StageRecord> stages;
  double wall_seconds = 0;
  int threads = 0;
};

// Writes the report of `plan` (evaluation.md/.json, cross_evaluation.md/.json, or report.md/.json and
// the figures), each
// file through a temporary file and a rename, under a lock on DIR/plan/collect.lock (a second
// collect waits). Refuses (RunError) naming the jobs that are not done, and a plan whose request no
// longer gives its job lists (a hand-edited one).
void collect_sweep(const SweepPlan& plan, const std::optional<LocalExecution>& local, bool quiet);

// What `evaluate` and `reproduce` without --plan do: write the plan into its folder, run it on this
// machine's `threads` (a progress bar named `label` unless quiet), and collect it.
void run_and_collect_locally(const SweepPlan& plan, int threads, bool quiet, const std::string& label);

}  // namespace tdswitch::studies
