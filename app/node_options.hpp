#pragma once
// The flags every deployed node (tdswitch-plant, -controller, -switch, -launch) shares, so that a
// node started by hand takes exactly what the launcher passes down:
//   NAME (a *-deploy experiment) --run ID --domain N --dds-config FILE --config FILE --set k=v
//   --seed N --episodes N --pace lockstep|realtime --startup-timeout S --cpus LIST
// Header-only: only the *_main.cpp files include it (it needs CLI11 and app/config).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "app/experiments.hpp"
#include "runtime/config.hpp"
#include "runtime/cpu_affinity.hpp"
#include "runtime/qos.hpp"

namespace tdswitch::app {

struct NodeOptions {
  std::string experiment;
  std::string run = "default";
  int domain = 0;
  std::string dds_config;
  std::string config_file;
  std::vector<std::string> sets;
  std::optional<std::int64_t> seed;
  std::optional<std::int64_t> episodes;
  std::string pace = "lockstep";
  double startup_timeout_s = 10.0;
  std::string cpus;  // empty: not pinned

  void add_to(CLI::App& cli) {
    cli.add_option("name", experiment, "experiment: hallway-deploy or territory-deploy")->required();
    cli.add_option("--run", run, "run id (partition tdswitch.<run>): 1-64 of [A-Za-z0-9._-]");
    cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
    cli.add_option("--dds-config", dds_config, "Cyclone DDS XML config file (default: embedded loopback)");
    cli.add_option("--config", config_file, "YAML file overriding the embedded defaults");
    cli.add_option("--set", sets, "override one key: --set key=value (repeatable; after --config)");
    cli.add_option("--seed", seed, "run seed (same as --set seed=N)");
    cli.add_option("--episodes", episodes, "deploy episodes");
    cli.add_option("--pace", pace, "lockstep or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
    cli.add_option("--startup-timeout", startup_timeout_s, "seconds to wait for the peers at start-up")
        ->check(CLI::Range(0.1, 3600.0));
    cli.add_option("--cpus", cpus, "pin this node to these CPUs, e.g. 1 or 0,2-3 (default: not pinned)");
  }

  // Validates the experiment, run id and config; applies --dds-config. Throws with a clear message.
  Config make_config() const {
    if (!experiment.ends_with("-deploy"))
      throw std::invalid_argument("experiment '" + experiment + "': a deployed node runs a *-deploy experiment");
    const std::string key = episodes_key(experiment);
    Config c(game_of_experiment(experiment));
    if (!config_file.empty()) c.load_yaml_file(config_file);
    for (const auto& s : sets) c.set_assignment(s);
    if (seed) c.set("seed", std::to_string(*seed), "--seed");
    if (episodes) c.set(key, std::to_string(*episodes), "--episodes");
    runtime::validate_run_id(run);
    // Before the first participant: Cyclone's threads inherit the affinity.
    if (!cpus.empty()) runtime::pin_process_to(runtime::parse_cpu_list(cpus));
    runtime::set_default_domain_config(runtime::resolve_domain_config(dds_config));
    return c;
  }

  runtime::Pacing pacing() const { return pace == "realtime" ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep; }
  std::chrono::nanoseconds startup_timeout() const {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(startup_timeout_s * 1e9));
  }
};

inline int node_fail(const char* tool, const std::string& message, int code = 2) {
  std::fprintf(stderr, "%s: error: %s\n", tool, message.c_str());
  return code;
}

// CLI11 parse with the project's one-line errors; returns -1 to go on, else the exit code.
inline int node_parse(CLI::App& cli, const char* tool, int argc, char** argv) {
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    return node_fail(tool, std::string(e.what()) + " (see '" + tool + " --help')");
  }
  return -1;
}

}  // namespace tdswitch::app
