#pragma once
// The flags of a deployed run, without DDS. DeployFlags are what tdswitch-launch and each node it
// starts take alike; NodeFlags add what a node started by hand needs, so that it takes exactly what
// the launcher passes down:
//   NAME (a *-deploy experiment) --run ID --domain N --dds-config FILE --config FILE --set k=v
//   --seed N --episodes N --pace lockstep|realtime --startup-timeout S --cpus LIST --secure DIR
// What applies them to Cyclone DDS (make_config) is in launch/node_options.hpp; the Fast DDS
// controller (bin/controller_fastdds_main.cpp) parses these same flags and applies its own.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "assembly/cli.hpp"
#include "assembly/config.hpp"

namespace tdswitch::launch {

struct DeployFlags {
  std::string experiment;
  int domain = 0;
  std::string dds_config;
  assembly::ConfigOptions config;
  std::string pace = "lockstep";
  double startup_timeout_s = 10.0;
  std::string secure;  // empty: no DDS Security; else the folder tdswitch-certs made

  void add_to(CLI::App& cli) {
    cli.add_option("name", experiment, "experiment: hallway-deploy or territory-deploy")->required();
    cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
    cli.add_option("--dds-config", dds_config, "Cyclone DDS XML config file (default: embedded loopback)");
    config.add_to(cli, "deploy episodes");
    cli.add_option("--pace", pace, "lockstep or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
    cli.add_option("--startup-timeout", startup_timeout_s, "seconds to wait for the peers at start-up")
        ->check(CLI::Range(0.1, 3600.0));
    cli.add_option("--secure", secure,
                   "DDS Security (authentication, encryption, access control) with the identities in this folder, "
                   "made by tdswitch-certs; each process uses its role's (plant, controller-<agent>, ...)");
  }

  // The experiment's config; `who` says in the error what refuses another experiment.
  assembly::Config assemble(const std::string& who) const {
    if (assembly::parse_experiment(experiment).stage != assembly::Stage::kDeploy)
      throw std::invalid_argument("experiment '" + experiment + "': " + who + " runs a *-deploy experiment");
    return config.assemble(experiment);
  }

  bool realtime() const { return pace == "realtime"; }
  std::chrono::nanoseconds startup_timeout() const {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(startup_timeout_s * 1e9));
  }
};

struct NodeFlags : DeployFlags {
  std::string run = "default";
  std::string cpus;  // empty: not pinned
  // Checkpoints in OUT/checkpoints/<role>/ (experiments/checkpoints): every node of a run must be given
  // the same --checkpoint-every, so that their checkpoints fall on the same episodes.
  int checkpoint_every = 20;
  int resume_from = -1;  // >= 0: start from this episode's checkpoint (tdswitch-launch --resume)
  std::string sched = "auto";

  void add_to(CLI::App& cli) {
    DeployFlags::add_to(cli);
    cli.add_option("--run", run, "run id (partition tdswitch.<run>): 1-64 of [A-Za-z0-9._-]");
    cli.add_option("--cpus", cpus, "pin this node to these CPUs, e.g. 1 or 0,2-3 (default: not pinned)");
    cli.add_option("--checkpoint-every", checkpoint_every,
                   "save a checkpoint after every N-th episode (the same N for every node of a run)")
        ->check(CLI::Range(1, 1000000));
    cli.add_option("--resume-from", resume_from,
                   "start from the checkpoint of this episode in OUT/checkpoints/<role>/ (the launcher's --resume)")
        ->check(CLI::Range(0, 100000000));
    cli.add_option("--sched", sched, "batch, normal, or auto (default): SCHED_BATCH in lockstep, normal in realtime")
        ->check(CLI::IsMember({"auto", "batch", "normal"}));
  }
};

// The flags of a node that serves one agent, or the team: tdswitch-controller and -switch.
struct AgentNodeOptions {
  std::string agent;  // --agent: the agent, or "team"
  std::string out;
  double idle_timeout_s = 30.0;

  // `idle_what`: what the node waits for ("an observation", "a report").
  void add_to(CLI::App& cli, const std::string& agent_help, const std::string& out_help, const std::string& idle_what) {
    cli.add_option("--agent", agent, agent_help)->required();
    cli.add_option("--out", out, out_help);
    cli.add_option("--idle-timeout", idle_timeout_s, "seconds without " + idle_what + " before giving up")
        ->check(CLI::Range(0.1, 86400.0));
  }
};

// A deployed node's command line: its options (NodeOptions, or the Fast DDS controller's own) in a
// CLI11 app, then run_tool.
template <class Options>
struct BasicNodeCommand {
  const char* tool;
  CLI::App cli;
  Options node;

  BasicNodeCommand(const char* tool_name, const std::string& description) : tool(tool_name), cli(description) {
    node.add_to(cli);
  }
  int run(int argc, char** argv, const std::function<int()>& body) { return assembly::run_tool(tool, cli, argc, argv, body); }
};

}  // namespace tdswitch::launch
