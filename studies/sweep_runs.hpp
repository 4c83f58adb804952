#pragma once
// Running a sweep's jobs (studies/sweep_plan): one job by its stage and index, as a thread of the
// local pool or a Slurm array task does, with its timing record; the local pool over every stage;
// and what each job's state is.
//
// A job's timing record, DIR/plan/state/<stage>/<index>.json: status (running, done, failed,
// stopped), host, seconds, cpu_seconds (the job's thread), pid, started and finished (Unix time), the Slurm job and array task ids when
// SLURM_JOB_ID and SLURM_ARRAY_TASK_ID are set, and the error of a failed job. Whether a job is
// done is the completion rule's answer (studies/parallel_runs), never the record's.
#include <stop_token>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/sweep_plan.hpp"

namespace tdswitch::studies {

std::filesystem::path job_record_path(const SweepPlan& plan, std::size_t stage, std::size_t index);
std::optional<nlohmann::json> read_job_record(const SweepPlan& plan, std::size_t stage, std::size_t index);

// Runs job `index` of stage `stage` unless it is complete (resuming a stopped one), writing its
// timing record. Throws what the run throws (facl::Interrupted when stopped); ConfigError when a file
// it needs from an earlier stage is missing.
void run_sweep_job(const SweepPlan& plan, std::size_t stage, std::size_t index, const std::stop_token& stop = {});

// Whether the job's output is complete (its command line's request, by the completion rule).
bool sweep_job_done(const SweepPlan& plan, std::size_t stage, std::size_t index);

// The local pool: each stage's jobs that are not done on `threads` threads, longest first, stage
// after stage; the first failure stops the rest (RunError naming the job).
struct StageRecord {
  std::string name;
  std::size_t ran = 0;
  int reused = 0;
  double seconds = 0;
};
std::vector<StageRecord> run_sweep_locally(const SweepPlan& plan, int threads, bool quiet, const std::string& label);

// Per job: done, running, failed or missing, with the failed ones' errors and logs.
struct SweepStatus {
  int done = 0, running = 0, failed = 0, missing = 0;
  std::vector<std::string> failed_jobs, not_done;  // "<stage>/<index> (<out>)..." lines
};
// What a scheduler listed as queued or running ("<array job>_<task>"), and when it was asked (Unix
// seconds): a job recorded as running on another host whose task it no longer lists has ended.
struct SchedulerView {
  std::set<std::string> live_tasks;
  double asked_at = 0;
};
SweepStatus sweep_status(const SweepPlan& plan, const std::optional<SchedulerView>& scheduler = std::nullopt);

// The log file of a Slurm task of the job.
std::filesystem::path job_log_path(const SweepPlan& plan, std::size_t stage, std::size_t index);

// The sweep's total job seconds and CPU seconds (over the timing records of the done jobs), its
// wall time (first start to last finish) and its hosts, for the reports.
struct SweepTiming {
  double job_seconds = 0, cpu_seconds = 0, wall_seconds = 0;
  std::vector<std::string> hosts;
};
SweepTiming sweep_timing(const SweepPlan& plan);

}  // namespace tdswitch::studies
