#include "assembly/cli.hpp"

#include <cstdio>
#include <exception>


#include "assembly/source_commit.hpp"
#include "facl/checkpoint.hpp"
#include "facl/policy_file.hpp"

namespace tdswitch::assembly {

void ConfigOptions::add_to(CLI::App& cli, const std::string& episodes_help) {
  cli.add_option("--config", config_file, "YAML file overriding the embedded defaults");
  cli.add_option("--set", sets, "override one key: --set key=value (repeatable; after --config)");
  cli.add_option("--seed", seed, "run seed (same as --set seed=N)");
  cli.add_option("--episodes", episodes, episodes_help);
}

Config ConfigOptions::assemble(const std::string& experiment) const {
  const std::string key = episodes_key(experiment);  // an unknown experiment is refused here
  Config config(game_of_experiment(experiment));
  if (!config_file.empty()) config.load_yaml_file(config_file);
  for (const auto& s : sets) config.set_assignment(s);
  if (seed) config.set("seed", std::to_string(*seed), "--seed");
  if (episodes) config.set(key, std::to_string(*episodes), "--episodes");
  return config;
}

void print_error(const char* tool, const std::string& message) {
  std::fprintf(stderr, "%s: error: %s\n", tool, message.c_str());
}

std::string version_line(const char* tool) {
  return std::string(tool) + " " + project_version() + " (commit " + source_commit() + ")";
}

int run_tool(const char* tool, CLI::App& cli, int argc, char** argv, const std::function<int()>& body) {
  cli.set_version_flag("--version", version_line(tool), "print the version and the commit, and exit");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --help-all are "errors" with exit code 0: CLI11 prints them.
    if (e.get_exit_code() == 0) return cli.exit(e);
    // A command that does not exist: say so, with the ones that do (CLI11 says "A subcommand is required").
    const auto commands = cli.get_subcommands([](const CLI::App*) { return true; });
    std::string known;
    bool exists = false;
    for (const auto* c : commands) {
      known += (known.empty() ? "" : ", ") + c->get_name();
      exists = exists || (argc > 1 && c->check_name(argv[1]));
    }
    if (!commands.empty() && argc > 1 && argv[1][0] != '-' && !exists) {
      print_error(tool, "unknown command '" + std::string(argv[1]) + "' (known: " + known + ")");
      return kExitBadInput;
    }
    print_error(tool, std::string(e.what()) + " (see '" + tool + " --help')");
    return kExitBadInput;
  }
  try {
    return body();
  } catch (const facl::Interrupted& e) {
    print_error(tool, e.what());
    return kExitSignal;
  } catch (const std::invalid_argument& e) {  // bad flags or values
    print_error(tool, e.what());
    return kExitBadInput;
  } catch (const ConfigError& e) {
    print_error(tool, e.what());
    return kExitBadInput;
  } catch (const facl::PolicyFileError& e) {
    print_error(tool, e.what());
    return kExitBadInput;
  } catch (const facl::CheckpointError& e) {  // --resume of a folder whose checkpoints do not load
    print_error(tool, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    print_error(tool, e.what());
    return kExitFailure;
  }
}

}  // namespace tdswitch::assembly
