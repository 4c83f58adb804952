// tdswitch: the in-process experiments. `tdswitch run NAME --out DIR [options]`,
// `tdswitch config` prints every configuration key with its default and what it allows,
// `tdswitch export --fll FILE [--entry NAME]` writes one actor or critic in fuzzylite's FLL,
// `tdswitch reproduce --out DIR` runs every experiment of both games and writes one report.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>

#include <csignal>
#include <signal.h>

#include "assembly/cli.hpp"
#include "assembly/config.hpp"
#include "studies/cross_evaluation.hpp"
#include "studies/evaluation.hpp"
#include "experiments/experiments.hpp"
#include "facl/fll_export.hpp"
#include "studies/reproduce.hpp"
#include "experiments/run_output.hpp"
#include "facl/policy_file.hpp"

int main(int argc, char** argv) {
  using namespace tdswitch::app;
  CLI::App cli{"tdswitch: hierarchical reinforcement learning with a learning switch (in-process experiments)"};
  cli.require_subcommand(1);

  std::string experiment, out, hlp;
  std::vector<std::string> llps;
  ConfigOptions run_config;
  bool plot = false, quiet = false, force = false;
  std::string names;
  for (const auto& n : experiment_names()) names += (names.empty() ? "" : ", ") + n;

  auto* run = cli.add_subcommand("run", "run an experiment: " + names);
  run->add_option("name", experiment, "experiment: " + names)->required();
  std::string resume;
  double checkpoint_seconds = 1.0;
  run->add_option("--out", out, "output folder (created if missing)");
  run->add_option("--resume", resume,
                  "continue the interrupted run in this folder from its last checkpoint (*-pretrain, *-deploy; give "
                  "the original run's options)");
  run->add_option("--checkpoint-seconds", checkpoint_seconds,
                  "save a checkpoint at the first episode end this many seconds after the last (default 1)")
      ->check(CLI::Range(0.0, 86400.0));
  run_config.add_to(*run, "episodes of this experiment (e.g. pretrain.episodes)");
  run->add_option("--llp", llps, "pretrained LLP policy file (*-switch-train: repeat to train one switch over several)");
  run->add_option("--hlp", hlp, "trained HLP (learning switch) policy file");
  run->add_flag("--plot", plot, "also draw OUT/plot.png (TD std, TD mean, success and switch state)");
  run->add_flag("--quiet", quiet, "no progress lines");
  run->add_flag("--force", force, "run into an --out that holds another run: its results are removed first");

  EvaluationRequest eval;
  std::string eval_out, eval_llp, eval_config;
  std::vector<std::string> eval_sets, eval_hlps;
  std::optional<std::int64_t> eval_episodes;
  auto* evaluate = cli.add_subcommand("evaluate", "hallway-deploy for several seeds and switch modes, one table");
  evaluate->add_option("--out", eval_out, "output folder: evaluation.md, evaluation.json, runs/")->required();
  evaluate->add_option("--llp", eval_llp, "pretrained LLP policy file (one LLP; or give --pretrain-seeds)");
  CrossEvaluationRequest cross;
  evaluate->add_option("--pretrain-seeds", cross.pretrain_seeds,
                       "cross-LLP protocol: pretrain an LLP per seed, train switches, deploy every mode")
      ->delimiter(',');
  evaluate->add_option("--switch-seeds", cross.switch_seeds, "cross-LLP: switch-training seeds")->delimiter(',')
      ->default_str("1,2,3");
  evaluate->add_option("--schedules", cross.schedules, "cross-LLP: deployment schedules (hard, fig6, random500, "
                       "every300, random1000; territory: shifts, random500)")->delimiter(',');
  evaluate->add_option("--train-llps", cross.train_llps,
                       "cross-LLP: also train one switch over the LLPs of these pretraining seeds")->delimiter(',');
  std::vector<std::string> eval_variants;
  evaluate->add_option("--variant", eval_variants,
                       "cross-LLP: also train and deploy a learned switch with FILE on top of the config, labelled "
                       "'learned, NAME': --variant NAME=FILE (repeatable)");
  evaluate->add_option("--game", cross.game, "cross-LLP: hallway or territory")->check(CLI::IsMember({"hallway", "territory"}));
  evaluate->add_option("--hlp", eval_hlps, "trained HLP file; repeat for several switch-training seeds");
  evaluate->add_option("--seeds", eval.seeds, "deployment seeds, e.g. 1,2,3")->delimiter(',')->default_str("1,2,3");
  evaluate->add_option("--modes", eval.modes, "switch modes, e.g. learned,off,on,threshold,cusum")->delimiter(',');
  evaluate->add_option("--config", eval_config, "YAML file overriding the embedded defaults");
  evaluate->add_option("--set", eval_sets, "override one key for every run (repeatable)");
  evaluate->add_option("--episodes", eval_episodes, "deploy episodes per run");
  evaluate->add_option("--jobs", eval.jobs, "runs in parallel")->default_val(2);
  evaluate->add_flag("--quiet", eval.quiet, "no progress bar or table on stderr");

  ReproduceRequest repro;
  std::string repro_out;
  auto* reproduce = cli.add_subcommand("reproduce", "every experiment of docs/design.md 5 for both games, one report");
  reproduce->add_option("--out", repro_out, "output folder: report.md, report.json, figures/, the runs")->required();
  reproduce->add_option("--seeds", repro.seeds, "pretraining seeds per game (6 .. 5+N)")->default_val(5);
  reproduce->add_option("--jobs", repro.jobs, "runs in parallel")->default_val(2);
  reproduce->add_flag("--quick", repro.quick, "a reduced budget (1 seed of each kind, short training), for CI");
  reproduce->add_flag("!--no-multi-llp", repro.multi_llp, "leave out the hallway switch trained over LLPs 1-3");
  reproduce->add_flag("--no-figures", [&](std::int64_t) { repro.figures = false; }, "do not draw the figures");
  reproduce->add_flag("--quiet", repro.quiet, "no progress bar");

  std::string config_game = "hallway";
  auto* config_cmd = cli.add_subcommand("config", "print every configuration key, its default and what it allows");
  config_cmd->add_option("--game", config_game, "defaults of this game: hallway or territory")
      ->check(CLI::IsMember({"hallway", "territory"}));

  std::string export_file, export_entry;
  auto* export_cmd = cli.add_subcommand("export", "write one fuzzy system of a policy file to stdout in fuzzylite's FLL");
  export_cmd->add_option("--fll", export_file, "policy file (.tdp)")->required();
  export_cmd->add_option("--entry", export_entry, "entry to write, e.g. diana/actor (needed when the file has several)");

  return run_tool("tdswitch", cli, argc, argv, [&] {
    if (config_cmd->parsed()) {
      std::fputs(Config(config_game).to_yaml(true).c_str(), stdout);
      return 0;
    }
    if (export_cmd->parsed()) {
      const auto file = tdswitch::facl::read_policy_file(export_file);
      const auto& entry = select_entry(file, export_entry, export_file);
      const std::string fll = to_fll(entry, "tdswitch policy " + file.kind + ", entry " + entry.name);
      if (std::fwrite(fll.data(), 1, fll.size(), stdout) != fll.size() || std::fflush(stdout) != 0)
        throw std::runtime_error("cannot write the FLL to stdout");
      return 0;
    }
    if (reproduce->parsed()) {
      repro.out = repro_out;
      run_reproduce(repro);
      return 0;
    }
    if (evaluate->parsed() && !cross.pretrain_seeds.empty()) {
      if (!eval_llp.empty() || !eval_hlps.empty())
        throw ConfigError("evaluate: --pretrain-seeds trains its own LLPs and switches; drop --llp and --hlp");
      if (eval_episodes) throw ConfigError("evaluate: --episodes: each --schedules entry has its own length");
      cross.out = eval_out;
      cross.config = Config(cross.game);
      if (!eval_config.empty()) cross.config.load_yaml_file(eval_config);
      for (const auto& s : eval_sets) cross.config.set_assignment(s);
      cross.variants = read_switch_variants(eval_variants, cross.config);
      if (!eval.seeds.empty()) cross.seeds = eval.seeds;
      cross.modes = eval.modes.empty() ? std::vector<std::string>{"learned", "off", "on", "threshold"} : eval.modes;
      if (cross.schedules.empty())
        cross.schedules = cross.game == "hallway" ? std::vector<std::string>{"hard", "random500", "every300"}
                                                  : std::vector<std::string>{"shifts"};
      cross.jobs = eval.jobs;
      cross.quiet = eval.quiet;
      run_cross_evaluation(cross);
      return 0;
    }
    if (evaluate->parsed()) {
      if (eval_llp.empty()) throw ConfigError("evaluate: --llp is required (or --pretrain-seeds for the cross-LLP protocol)");
      if (!eval_variants.empty()) throw ConfigError("evaluate: --variant trains its own switches: give --pretrain-seeds");
      eval.out = eval_out;
      eval.llp = eval_llp;
      for (const auto& h : eval_hlps) eval.hlps.emplace_back(h);
      if (eval.seeds.empty()) eval.seeds = {1, 2, 3};
      if (eval.modes.empty()) eval.modes = {"learned", "off", "on", "threshold"};
      if (!eval_config.empty()) eval.config.load_yaml_file(eval_config);
      for (const auto& s : eval_sets) eval.config.set_assignment(s);
      if (eval_episodes) eval.config.set("deploy.episodes", std::to_string(*eval_episodes), "--episodes");
      run_evaluation(eval);
      return 0;
    }
    if (out.empty() && resume.empty()) throw ConfigError("run: give --out DIR (or --resume DIR)");
    if (!out.empty() && !resume.empty() && out != resume)
      throw ConfigError("run: --out " + out + " and --resume " + resume + " name different folders; give one");
    if (!resume.empty() && force) throw ConfigError("run: --resume keeps what the run wrote; --force would remove it");
    RunRequest request;
    request.experiment = experiment;
    request.out = resume.empty() ? out : resume;
    request.resume = !resume.empty();
    request.checkpoint_role = "run";
    request.checkpoint_cadence.every_seconds = checkpoint_seconds;
    request.plot = plot;
    request.quiet = quiet;
    request.claim_output = true;
    request.force = force;
    request.config = run_config.assemble(experiment);
    if (llps.size() > 1 && parse_experiment(experiment).stage != Stage::kSwitchTrain)
      throw ConfigError("--llp: several are accepted by *-switch-train only");
    for (const auto& l : llps)
      if (l.empty()) throw ConfigError("--llp: an empty path");
    if (!llps.empty()) request.llp = llps[0];
    for (size_t i = 1; i < llps.size(); ++i) request.more_llps.emplace_back(llps[i]);
    if (!hlp.empty()) request.hlp = hlp;
    // SIGINT/SIGTERM end the run after the current episode: what is finished stays, run.json says
    // "interrupted" (a second signal kills at once).
    struct sigaction sa {};
    sa.sa_handler = [](int sig) {
      stop_signal().store(sig);
      std::signal(sig, SIG_DFL);
    };
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    try {
      run_experiment(request);
    } catch (const RunInterrupted& e) {
      throw Interrupted(e.what());
    }
    return kExitOk;
  });
}
