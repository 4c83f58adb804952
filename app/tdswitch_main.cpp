// tdswitch: the in-process experiments. `tdswitch run NAME --out DIR [options]`,
// `tdswitch config` prints every configuration key with its default and what it allows.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>

#include "app/config.hpp"
#include "app/experiments.hpp"
#include "facl/policy_file.hpp"

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "tdswitch: error: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tdswitch::app;
  CLI::App cli{"tdswitch: hierarchical reinforcement learning with a learning switch (in-process experiments)"};
  cli.require_subcommand(1);

  std::string experiment, out, config_file, llp, hlp;
  std::vector<std::string> sets;
  std::optional<std::int64_t> seed, episodes;
  bool plot = false, quiet = false;
  std::string names;
  for (const auto& n : experiment_names()) names += (names.empty() ? "" : ", ") + n;

  auto* run = cli.add_subcommand("run", "run an experiment: " + names);
  run->add_option("name", experiment, "experiment: " + names)->required();
  run->add_option("--out", out, "output folder (created if missing)")->required();
  run->add_option("--config", config_file, "YAML file overriding the embedded defaults");
  run->add_option("--set", sets, "override one key: --set key=value (repeatable; after --config)");
  run->add_option("--seed", seed, "run seed (same as --set seed=N)");
  run->add_option("--episodes", episodes, "episodes of this experiment (e.g. pretrain.episodes)");
  run->add_option("--llp", llp, "pretrained LLP policy file");
  run->add_option("--hlp", hlp, "trained HLP (learning switch) policy file");
  run->add_flag("--plot", plot, "also draw OUT/plot.png (TD std, TD mean, success and switch state)");
  run->add_flag("--quiet", quiet, "no progress lines");

  auto* config_cmd = cli.add_subcommand("config", "print every configuration key, its default and what it allows");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see 'tdswitch --help')");
  }

  try {
    if (config_cmd->parsed()) {
      std::fputs(Config().to_yaml(true).c_str(), stdout);
      return 0;
    }
    RunRequest request;
    request.experiment = experiment;
    request.out = out;
    request.plot = plot;
    request.quiet = quiet;
    const std::string episodes_key_name = episodes_key(experiment);  // unknown experiment: refused here
    if (!config_file.empty()) request.config.load_yaml_file(config_file);
    for (const auto& s : sets) request.config.set_assignment(s);
    if (seed) request.config.set("seed", std::to_string(*seed), "--seed");
    if (episodes) request.config.set(episodes_key_name, std::to_string(*episodes), "--episodes");
    if (!llp.empty()) request.llp = llp;
    if (!hlp.empty()) request.hlp = hlp;
    run_experiment(request);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
