#pragma once
// A sweep's plan: every run of `tdswitch evaluate --pretrain-seeds ...` or `tdswitch reproduce` as
// a `tdswitch run` command line (studies/run_job), in stages that run in order, written as files
// into the sweep's folder so that another process, or a cluster, can run it (docs/cluster.md):
//
//   DIR/plan/plan.json        kind, the request (what the report is built from), the executable,
//                             the build's commit and config-schema hash, the stages with their
//                             resources and jobs file
//   DIR/plan/<stage>.jobs.json  the stage's jobs: command line, output folder, the files of earlier
//                             stages it reads, weight (episodes)
//   DIR/plan/state/<stage>/<index>.json  a job's timing record (studies/sweep_runs)
//
// Every output folder lies inside DIR and every path is absolute. A job whose configuration depends
// on an earlier result (the budget-matched oracle) reads it when it starts (--oracle-budget-of).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/experiments.hpp"

namespace tdswitch::studies {

struct SweepJob {
  std::vector<std::string> argv;  // [executable, "run", ...]
  std::filesystem::path out;
  std::vector<std::filesystem::path> needs;  // files of earlier stages it reads at its start
  double weight = 1;  // episodes (times a cost), for the progress bar and the time limits
};

struct SweepStage {
  std::string name;  // pretraining, switch-training, deployment
  int cpus_per_task = 1;
  int memory_mb = 1024;
  int time_limit_minutes = 60;
  std::vector<SweepJob> jobs;
};

struct SweepPlan {
  std::filesystem::path dir;  // absolute
  std::string kind;  // "cross-evaluation" or "reproduce"
  nlohmann::json request;  // the request, as studies/sweep_studies writes and reads it
  std::string executable, commit, schema_hash;
  std::vector<SweepStage> stages;
};

// The executable that is running (/proc/self/exe), this build's commit and config-schema hash.
std::string this_executable();
std::string config_schema_hash();

// A stage job for `request` (checked: its command line parses back into the same run).
SweepJob sweep_job(const std::string& executable, const experiments::RunRequest& request, double weight,
                   const std::vector<std::string>& extra = {}, std::vector<std::filesystem::path> needs = {});

// Writes the plan's files (atomically, plan.json last). RunError when DIR/plan cannot be written.
void write_sweep_plan(const SweepPlan& plan);
// Reads and checks DIR/plan: ConfigError naming the file and field for a missing file, a file that
// does not parse, a job that is not a `tdswitch run` of the plan's executable, an output folder
// outside DIR; and, unless `force`, a plan of another build (commit or config schema).
SweepPlan read_sweep_plan(const std::filesystem::path& dir, bool force);

// "<stage>/<index>", as messages, logs and timing records name a job.
std::string job_name(const SweepStage& stage, std::size_t index);

}  // namespace tdswitch::studies
