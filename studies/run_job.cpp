#include "studies/run_job.hpp"

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <sstream>

#include "switch/switch_modes.hpp"
#include "assembly/parameters.hpp"
#include "experiments/run_output.hpp"
#include "studies/reproduce_metrics.hpp"

namespace tdswitch::studies {

using assembly::Config;
using assembly::ConfigError;
using experiments::RunRequest;

namespace {

namespace fs = std::filesystem;

std::string experiment_list() {
  std::string names;
  for (const auto& n : assembly::experiment_names()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

// Config::to_yaml's text (groups of "key: value" lines) as dotted keys and their values.
std::vector<std::pair<std::string, std::string>> flat_values(const std::string& yaml) {
  std::vector<std::pair<std::string, std::string>> values;
  std::istringstream in(yaml);
  std::string line, group;
  while (std::getline(in, line)) {
    const bool nested = line.rfind("  ", 0) == 0;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(nested ? 2 : 0, colon - (nested ? 2 : 0));
    const std::string value = colon + 2 <= line.size() ? line.substr(colon + 2) : "";
    if (!nested && value.empty()) {
      group = key;
      continue;
    }
    values.emplace_back(nested ? group + "." + key : key, value);
  }
  return values;
}

}  // namespace

void RunJobOptions::add_to(CLI::App& c) {
  const std::string names = experiment_list();
  c.add_option("name", experiment, "experiment: " + names)->required();
  c.add_option("--out", out, "output folder (created if missing)");
  c.add_option("--resume", resume,
               "continue the interrupted run in this folder from its last checkpoint (*-pretrain, *-deploy; "
               "give the original run's options)");
  c.add_option("--checkpoint-seconds", checkpoint_seconds,
               "save a checkpoint at the first episode end this many seconds after the last (default 1)")
      ->check(CLI::Range(0.0, 86400.0));
  config.add_to(c, "episodes of this experiment (e.g. pretrain.episodes)");
  c.add_option("--llp", llps, "pretrained LLP policy file (*-switch-train: repeat to train one switch over several)");
  c.add_option("--hlp", hlp, "trained HLP (learning switch) policy file");
  c.add_option("--oracle-budget-of", oracle_budget_of,
               "territory-switch-train: the oracle at the learning budget of the complete run in this folder "
               "(read when the run starts)");
  c.add_flag("--plot", plot, "also draw OUT/plot.png (TD std, TD mean, success and switch state)");
  c.add_flag("--quiet", quiet, "no progress lines");
  c.add_flag("--force", force, "run into an --out that holds another run: its results are removed first");
  c.add_flag("--unless-complete", unless_complete,
             "do nothing when --out holds this run complete (its marker records the same configuration and input "
             "hashes); else resume a stopped run of it from its checkpoint, or run it from scratch");
}

RunRequest RunJobOptions::request() const {
  if (out.empty() && resume.empty()) throw ConfigError("run: give --out DIR (or --resume DIR)");
  if (!out.empty() && !resume.empty() && out != resume)
    throw ConfigError("run: --out " + out + " and --resume " + resume + " name different folders; give one");
  if (!resume.empty() && force) throw ConfigError("run: --resume keeps what the run wrote; --force would remove it");
  if (unless_complete && (!resume.empty() || force))
    throw ConfigError("run: --unless-complete chooses between resuming and starting again itself; drop --resume/--force");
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
  request.config = config.assemble(experiment);
  if (llps.size() > 1 && assembly::parse_experiment(experiment).stage != assembly::Stage::kSwitchTrain)
    throw ConfigError("--llp: several are accepted by *-switch-train only");
  for (const auto& l : llps)
    if (l.empty()) throw ConfigError("--llp: an empty path");
  if (!llps.empty()) request.llp = llps[0];
  for (size_t i = 1; i < llps.size(); ++i) request.more_llps.emplace_back(llps[i]);
  if (!hlp.empty()) request.hlp = hlp;
  if (!oracle_budget_of.empty()) {
    if (experiment != "territory-switch-train")
      throw ConfigError("--oracle-budget-of: for territory-switch-train only, not " + experiment);
    match_oracle_budget(request.config, oracle_budget_of);
  }
  return request;
}

RunJobOptions parse_run_job(const std::vector<std::string>& argv, const std::string& what) {
  if (argv.size() < 2 || argv[1] != "run")
    throw ConfigError(what + ": not a `tdswitch run` command line (its second word must be 'run')");
  CLI::App cli{"tdswitch"};
  CLI::App* run = cli.add_subcommand("run");
  RunJobOptions options;
  options.add_to(*run);
  std::vector<std::string> reversed(argv.rbegin(), argv.rend() - 1);  // CLI11 parses a reversed vector
  try {
    cli.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw ConfigError(fmt::format("{}: the command line does not parse: {}", what, e.what()));
  }
  return options;
}

std::vector<std::string> config_differences(const Config& config) {
  const auto defaults = flat_values(Config(config.game()).to_yaml());
  const auto values = flat_values(config.to_yaml());
  std::map<std::string, std::string> by_key(defaults.begin(), defaults.end());
  std::vector<std::string> sets;
  for (const auto& [key, value] : values)
    if (by_key[key] != value) sets.push_back(key + "=" + value);
  return sets;
}

std::vector<std::string> run_job_argv(const std::string& executable, const RunRequest& r,
                                      const std::vector<std::string>& extra) {
  std::vector<std::string> argv{executable, "run", r.experiment, "--out", r.out.string()};
  if (r.llp) argv.insert(argv.end(), {"--llp", r.llp->string()});
  for (const auto& p : r.more_llps) argv.insert(argv.end(), {"--llp", p.string()});
  if (r.hlp) argv.insert(argv.end(), {"--hlp", r.hlp->string()});
  for (const auto& s : config_differences(r.config)) argv.insert(argv.end(), {"--set", s});
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.insert(argv.end(), {"--checkpoint-seconds", "60", "--quiet", "--unless-complete"});
  return argv;
}

void match_oracle_budget(Config& config, const fs::path& learned_out) {
  if (!fs::is_regular_file(learned_out / "complete"))
    throw experiments::RunError(fmt::format("--oracle-budget-of {}: that run is not complete", learned_out.string()));
  const double fraction = territory_metrics(learned_out)["learning_fraction"].get<double>();
  const auto period = assembly::read_parameters(config).experiment.switch_train.change_every;
  const auto span = static_cast<std::int64_t>(std::lround(static_cast<double>(period) * fraction));
  config.set("switch.mode", learning_switch::mode_name(span > 0 ? learning_switch::SwitchMode::kOracle : learning_switch::SwitchMode::kOff), "reproduce");
  if (span > 0) config.set("switch.oracle_span", std::to_string(span), "reproduce");
}

}  // namespace tdswitch::studies
