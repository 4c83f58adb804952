#include "studies/sweep_command.hpp"

#include <chrono>

#include <fmt/format.h>

#include "assembly/cli.hpp"
#include "experiments/run_output.hpp"
#include "studies/sweep_studies.hpp"

namespace tdswitch::studies {

using assembly::ConfigError;
using assembly::kExitOk;

SweepCommand::SweepCommand(CLI::App& cli) {
  command_ = cli.add_subcommand("sweep", "run, submit, watch and collect a plan of evaluate --plan or reproduce --plan");
  command_->require_subcommand(1);
  auto dir = [this](CLI::App* c) { c->add_option("dir", dir_, "the plan folder (absolute path)")->required(); };
  run_ = command_->add_subcommand("run", "run the plan's jobs that are not done on this machine");
  dir(run_);
  run_->add_option("--jobs", jobs_, "runs in parallel")->default_val(2)->check(CLI::Range(1, 4096));
  run_->add_flag("--quiet", quiet_, "no progress bar");
  submit_ = command_->add_subcommand("submit", "submit the jobs that are not done to a cluster, one array per stage");
  dir(submit_);
  submit_->add_flag("--slurm", slurm_, "to Slurm (sbatch); the only engine so far")->required();
  submit_->add_option("--partition", slurm_options_.partition, "sbatch --partition");
  submit_->add_option("--max-running", slurm_options_.max_running, "at most this many tasks of an array at once")
      ->check(CLI::Range(1, 1000000));
  submit_->add_option("--sbatch-arg", slurm_options_.sbatch_args, "one more sbatch argument (repeatable)");
  submit_->add_option("--timeout", slurm_options_.timeout_seconds, "seconds to wait for each sbatch, squeue, scancel")
      ->default_val(60)->check(CLI::Range(1.0, 3600.0));
  status_ = command_->add_subcommand("status", "how many jobs are done, running, failed, missing");
  dir(status_);
  collect_ = command_->add_subcommand("collect", "write the report once every job is done");
  dir(collect_);
  collect_->add_flag("--quiet", quiet_, "do not print the tables");
  task_ = command_->add_subcommand("task", "run one job of the plan (what each Slurm array task runs)");
  dir(task_);
  task_->add_option("stage", stage_, "stage number (0, 1, 2)")->required();
  task_->add_option("offset", offset_, "the array's first job index")->required();
  task_->add_option("index", index_, "the array task id")->required();
  for (auto* c : {run_, submit_, status_, collect_, task_})
    c->add_flag("--force", force_, "use a plan made by another build (commit or config schema)");
}

int SweepCommand::status() const {
  const SweepPlan plan = read_sweep_plan(dir_, force_);
  // Slurm is asked first: a job that started after the answer is not judged by it.
  const double asked_at = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const auto states = slurm_task_states(plan, 30);
  std::optional<SchedulerView> scheduler;
  if (states) {
    scheduler.emplace().asked_at = asked_at;
    for (const auto& [id, state] : *states) scheduler->live_tasks.insert(id);
  }
  const SweepStatus st = sweep_status(plan, scheduler);
  fmt::print("{}: {} done, {} running, {} failed, {} missing (of {})\n", plan.dir.string(), st.done, st.running,
             st.failed, st.missing, st.done + st.running + st.failed + st.missing);
  for (const auto& f : st.failed_jobs) fmt::print("failed: {}\n", f);
  if (states) {
    fmt::print("slurm: {} tasks queued or running\n", states->size());
    for (const auto& [id, state] : *states) fmt::print("slurm: {} {}\n", id, state);
  }
  return kExitOk;
}

int SweepCommand::execute(const std::stop_token& stop) {
  if (status_->parsed()) return status();
  const SweepPlan plan = read_sweep_plan(dir_, force_);
  if (run_->parsed()) {
    run_sweep_locally(plan, jobs_, quiet_, "sweep");
  } else if (submit_->parsed()) {
    for (const auto& line : submit_to_slurm(plan, slurm_options_)) fmt::print("{}\n", line);
  } else if (collect_->parsed()) {
    collect_sweep(plan, std::nullopt, quiet_);
  } else {
    if (stage_ >= plan.stages.size() || offset_ + index_ >= plan.stages[stage_].jobs.size())
      throw ConfigError(fmt::format("sweep task: stage {} job {}: not in the plan", stage_, offset_ + index_));
    run_sweep_job(plan, stage_, offset_ + index_, stop);  // a stop throws facl::Interrupted: exit 130
  }
  return kExitOk;
}

}  // namespace tdswitch::studies
