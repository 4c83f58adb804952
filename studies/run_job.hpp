#pragma once
// One run as a `tdswitch run` command line: its options (which RunCommand adds to the CLI), the
// RunRequest they make, and the command line that makes a given RunRequest. A sweep's jobs
// (studies/sweep_plan) are such command lines; the local pool parses them here, so that a job runs
// the same way in a thread of `tdswitch evaluate`, of `tdswitch sweep run` and in a Slurm task.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "assembly/cli.hpp"
#include "experiments/experiments.hpp"

namespace tdswitch::studies {

struct RunJobOptions {
  std::string experiment, out, resume, hlp, oracle_budget_of;
  std::vector<std::string> llps;
  double checkpoint_seconds = 1.0;
  assembly::ConfigOptions config;
  bool plot = false, quiet = false, force = false, unless_complete = false;

  void add_to(CLI::App& command);
  // The request the options ask for; ConfigError or std::invalid_argument naming a bad option.
  // --oracle-budget-of reads the learned run's files now (match_oracle_budget).
  experiments::RunRequest request() const;
};

// `argv` is [tdswitch, "run", options...]: ConfigError naming the job (`what`) when argv[1] is not
// "run" or the options do not parse.
RunJobOptions parse_run_job(const std::vector<std::string>& argv, const std::string& what);

// The command line that makes `request` (a run of a sweep, with --unless-complete): its
// configuration as --set for each key that differs from its game's default, in schema order.
// `extra` goes before --unless-complete (e.g. {"--oracle-budget-of", DIR}).
std::vector<std::string> run_job_argv(const std::string& executable, const experiments::RunRequest& request,
                                      const std::vector<std::string>& extra = {});

// The --set arguments that turn the game's defaults into `config`.
std::vector<std::string> config_differences(const assembly::Config& config);

// The territory Fig. 7 oracle at the learning budget of the complete run in `learned_out`: learning
// in the first round(P x f) episodes of every period P after a change, f that run's defender
// learning fraction; learning off when that is 0 episodes (studies/reproduce_plan).
void match_oracle_budget(assembly::Config& config, const std::filesystem::path& learned_out);

}  // namespace tdswitch::studies
