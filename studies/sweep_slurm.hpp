#pragma once
// A sweep (studies/sweep_plan) on a Slurm cluster: one job array per stage (chunks of at most 1,000
// tasks), each stage's arrays waiting for the previous stage's with --dependency=afterok; each
// array task runs one job of the plan by its index (`tdswitch sweep task DIR STAGE INDEX`). The
// submissions are kept in DIR/plan/slurm.json, so that a later submit knows its own jobs:
//   - it first cancels those of its earlier submission that wait on a dependency that can no
//     longer be met (DependencyNeverSatisfied: a task before them failed or was cancelled);
//   - it refuses while any of them is still queued or running, unless `force`;
//   - it submits only the jobs that are not done; a stopped one resumes from its checkpoint.
// Tasks get `--signal=B:TERM@120`: at its time limit a task stops after its current episode and
// writes its checkpoint, as a stopped `tdswitch run` does.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep_plan.hpp"

namespace tdswitch::studies {

struct SlurmOptions {
  std::string partition;
  int max_running = 0;  // > 0: at most this many tasks of an array at once (--array=...%K)
  std::vector<std::string> sbatch_args;
  bool force = false;
  double timeout_seconds = 60;  // for each sbatch, squeue or scancel call
};

// Submits what is not done; returns the lines to print (one per array). RunError naming sbatch's
// own message when sbatch fails or does not answer within the timeout.
std::vector<std::string> submit_to_slurm(const SweepPlan& plan, const SlurmOptions& options);

// The plan's Slurm tasks that squeue knows, "<array job>_<task>" -> "<state> <reason>"; nullopt
// when the plan was never submitted or squeue does not answer.
std::optional<std::map<std::string, std::string>> slurm_task_states(const SweepPlan& plan, double timeout_seconds);

// The output of a command run with a time limit (stdout and stderr together).
struct CommandOutput {
  int exit_code = -1;  // -1: did not finish in time (killed) or could not start
  std::string text;
};
CommandOutput run_command(const std::vector<std::string>& argv, double timeout_seconds);

}  // namespace tdswitch::studies
