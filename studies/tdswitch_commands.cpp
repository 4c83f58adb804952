#include "studies/tdswitch_commands.hpp"

#include <cstdio>
#include <stdexcept>

#include "assembly/cli.hpp"
#include "experiments/experiments.hpp"
#include "experiments/run_output.hpp"
#include "facl/fll_export.hpp"
#include "facl/policy_file.hpp"
#include "studies/parallel_runs.hpp"
#include "studies/sweep_studies.hpp"

namespace tdswitch::studies {

using assembly::Config;
using assembly::ConfigError;
using assembly::kExitOk;

namespace {

std::string experiment_list() {
  std::string names;
  for (const auto& n : assembly::experiment_names()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

}  // namespace

// ---- run ------------------------------------------------------------------------------------------

RunCommand::RunCommand(CLI::App& cli) {
  command_ = cli.add_subcommand("run", "run an experiment: " + experiment_list());
  options_.add_to(*command_);
}

int RunCommand::execute(const std::stop_token& stop) const {
  experiments::RunRequest request = options_.request();
  request.stop = stop;
  if (options_.unless_complete) run_unless_complete(request);
  else experiments::run_experiment(request);  // a stop throws facl::Interrupted: exit 130
  return kExitOk;
}

// ---- evaluate -------------------------------------------------------------------------------------

EvaluateCommand::EvaluateCommand(CLI::App& cli) {
  command_ = cli.add_subcommand("evaluate", "hallway-deploy for several seeds and switch modes, one table");
  CLI::App& c = *command_;
  c.add_option("--out", out_, "output folder: evaluation.md, evaluation.json, runs/ (or give --plan)");
  c.add_option("--plan", plan_,
               "run nothing; write the plan of every run into this folder (its output folder) for "
               "`tdswitch sweep` (docs/cluster.md)");
  c.add_option("--llp", llp_, "pretrained LLP policy file (one LLP; or give --pretrain-seeds)");
  c.add_option("--pretrain-seeds", cross_.pretrain_seeds,
               "cross-LLP protocol: pretrain an LLP per seed, train switches, deploy every mode")
      ->delimiter(',');
  c.add_option("--switch-seeds", cross_.switch_seeds, "cross-LLP: switch-training seeds")->delimiter(',')
      ->default_str("1,2,3");
  c.add_option("--schedules", cross_.schedules, "cross-LLP: deployment schedules (hard, fig6, random500, "
               "every300, random1000; territory: shifts, random500)")->delimiter(',');
  c.add_option("--train-llps", cross_.train_llps,
               "cross-LLP: also train one switch over the LLPs of these pretraining seeds")->delimiter(',');
  c.add_option("--variant", variants_,
               "cross-LLP: also train and deploy a learned switch with FILE on top of the config, labelled "
               "'learned, NAME': --variant NAME=FILE (repeatable)");
  c.add_option("--game", cross_.game, "cross-LLP: hallway or territory")->check(CLI::IsMember({"hallway", "territory"}));
  c.add_option("--hlp", hlps_, "trained HLP file; repeat for several switch-training seeds");
  c.add_option("--seeds", eval_.seeds, "deployment seeds, e.g. 1,2,3")->delimiter(',')->default_str("1,2,3");
  c.add_option("--modes", eval_.modes, "switch modes, e.g. learned,off,on,threshold,cusum")->delimiter(',');
  c.add_option("--config", config_file_, "YAML file overriding the embedded defaults");
  c.add_option("--set", sets_, "override one key for every run (repeatable)");
  c.add_option("--episodes", episodes_, "deploy episodes per run");
  c.add_option("--jobs", eval_.jobs, "runs in parallel")->default_val(2);
  c.add_flag("--quiet", eval_.quiet, "no progress bar or table on stderr");
}

namespace {

// --plan DIR names the output folder too; --out, when also given, must name the same.
std::string plan_output(const std::string& command, const std::string& out, const std::string& plan) {
  if (out.empty() && plan.empty()) throw ConfigError(command + ": give --out DIR (or --plan DIR)");
  if (!out.empty() && !plan.empty() && std::filesystem::path(out) != std::filesystem::path(plan))
    throw ConfigError(command + ": --out " + out + " and --plan " + plan + " name different folders; give one");
  return plan.empty() ? out : plan;
}

void print_plan(const SweepPlan& plan) {
  write_sweep_plan(plan);
  std::size_t jobs = 0;
  for (const auto& s : plan.stages) jobs += s.jobs.size();
  std::fprintf(stdout, "wrote the plan of %zu jobs in %zu stages to %s\n", jobs, plan.stages.size(),
               (plan.dir / "plan" / "plan.json").c_str());
}

}  // namespace

int EvaluateCommand::execute() {
  out_ = plan_output("evaluate", out_, plan_);
  return cross_.pretrain_seeds.empty() ? one_llp() : cross_llp();
}

int EvaluateCommand::cross_llp() {
  if (!llp_.empty() || !hlps_.empty())
    throw ConfigError("evaluate: --pretrain-seeds trains its own LLPs and switches; drop --llp and --hlp");
  if (episodes_) throw ConfigError("evaluate: --episodes: each --schedules entry has its own length");
  cross_.out = out_;
  cross_.config = Config(cross_.game);
  if (!config_file_.empty()) cross_.config.load_yaml_file(config_file_);
  for (const auto& s : sets_) cross_.config.set_assignment(s);
  cross_.variants = read_switch_variants(variants_, cross_.config);
  if (!eval_.seeds.empty()) cross_.seeds = eval_.seeds;
  cross_.modes = eval_.modes.empty() ? std::vector<std::string>{"learned", "off", "on", "threshold"} : eval_.modes;
  if (cross_.schedules.empty())
    cross_.schedules = cross_.game == "hallway" ? std::vector<std::string>{"hard", "random500", "every300"}
                                                : std::vector<std::string>{"shifts"};
  cross_.jobs = eval_.jobs;
  cross_.quiet = eval_.quiet;
  if (!plan_.empty()) print_plan(cross_evaluation_sweep(cross_, this_executable()));
  else run_cross_evaluation(cross_);
  return kExitOk;
}

int EvaluateCommand::one_llp() {
  if (llp_.empty()) throw ConfigError("evaluate: --llp is required (or --pretrain-seeds for the cross-LLP protocol)");
  if (!variants_.empty()) throw ConfigError("evaluate: --variant trains its own switches: give --pretrain-seeds");
  eval_.out = out_;
  eval_.llp = llp_;
  for (const auto& h : hlps_) eval_.hlps.emplace_back(h);
  if (eval_.seeds.empty()) eval_.seeds = {1, 2, 3};
  if (eval_.modes.empty()) eval_.modes = {"learned", "off", "on", "threshold"};
  if (!config_file_.empty()) eval_.config.load_yaml_file(config_file_);
  for (const auto& s : sets_) eval_.config.set_assignment(s);
  if (episodes_) eval_.config.set("deploy.episodes", std::to_string(*episodes_), "--episodes");
  if (!plan_.empty()) print_plan(evaluation_sweep(eval_, this_executable()));
  else run_evaluation(eval_);
  return kExitOk;
}

// ---- reproduce, config, export --------------------------------------------------------------------

ReproduceCommand::ReproduceCommand(CLI::App& cli) {
  command_ = cli.add_subcommand("reproduce", "every experiment of docs/design.md 5 for both games, one report");
  CLI::App& c = *command_;
  c.add_option("--out", out_, "output folder: report.md, report.json, figures/, the runs (or give --plan)");
  c.add_option("--plan", plan_,
               "run nothing; write the plan of every run into this folder (its output folder) for `tdswitch sweep`");
  c.add_option("--seeds", request_.seeds, "pretraining seeds per game (6 .. 5+N)")->default_val(5);
  c.add_option("--jobs", request_.jobs, "runs in parallel")->default_val(2);
  c.add_flag("--quick", request_.quick, "a reduced budget (1 seed of each kind, short training), for CI");
  c.add_flag("!--no-multi-llp", request_.multi_llp, "leave out the hallway switch trained over LLPs 1-3");
  c.add_flag("--no-figures", [this](std::int64_t) { request_.figures = false; }, "do not draw the figures");
  c.add_flag("--quiet", request_.quiet, "no progress bar");
}

int ReproduceCommand::execute() {
  request_.out = plan_output("reproduce", out_, plan_);
  if (!plan_.empty()) print_plan(reproduce_sweep(request_, this_executable()));
  else run_reproduce(request_);
  return kExitOk;
}

ConfigCommand::ConfigCommand(CLI::App& cli) {
  command_ = cli.add_subcommand("config", "print every configuration key, its default and what it allows");
  command_->add_option("--game", game_, "defaults of this game: hallway or territory")
      ->check(CLI::IsMember({"hallway", "territory"}));
}

int ConfigCommand::execute() const {
  std::fputs(Config(game_).to_yaml(true).c_str(), stdout);
  return kExitOk;
}

ExportCommand::ExportCommand(CLI::App& cli) {
  command_ = cli.add_subcommand("export", "write one fuzzy system of a policy file to stdout in fuzzylite's FLL");
  command_->add_option("--fll", file_, "policy file (.tdp)")->required();
  command_->add_option("--entry", entry_, "entry to write, e.g. diana/actor (needed when the file has several)");
}

int ExportCommand::execute() const {
  const auto file = facl::read_policy_file(file_);
  const auto& entry = facl::select_entry(file, entry_, file_);
  const std::string fll = facl::to_fll(entry, "tdswitch policy " + file.kind + ", entry " + entry.name);
  if (std::fwrite(fll.data(), 1, fll.size(), stdout) != fll.size() || std::fflush(stdout) != 0)
    throw std::runtime_error("cannot write the FLL to stdout");
  return kExitOk;
}

}  // namespace tdswitch::studies
