#pragma once
// The flags of a deployed run. DeployOptions are what tdswitch-launch and each node it starts take
// alike; NodeOptions add what a node started by hand needs, so that it takes exactly what the
// launcher passes down:
//   NAME (a *-deploy experiment) --run ID --domain N --dds-config FILE --config FILE --set k=v
//   --seed N --episodes N --pace lockstep|realtime --startup-timeout S --cpus LIST --secure DIR
// Header-only, for the executables of a deployed run (it needs the DDS runtime, which app/ does
// not link: `tdswitch` builds without DDS).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "app/cli.hpp"
#include "app/config.hpp"
#include "runtime/config.hpp"
#include "runtime/cpu_affinity.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace tdswitch::app {

struct DeployOptions {
  std::string experiment;
  int domain = 0;
  std::string dds_config;
  ConfigOptions config;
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
  Config assemble(const std::string& who) const {
    if (parse_experiment(experiment).stage != Stage::kDeploy)
      throw std::invalid_argument("experiment '" + experiment + "': " + who + " runs a *-deploy experiment");
    return config.assemble(experiment);
  }

  runtime::Pacing pacing() const { return pace == "realtime" ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep; }
  std::chrono::nanoseconds startup_timeout() const {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(startup_timeout_s * 1e9));
  }
};

struct NodeOptions final : DeployOptions {
  std::string run = "default";
  std::string cpus;  // empty: not pinned
  // Checkpoints in OUT/checkpoints/<role>/ (app/checkpoints): every node of a run must be given
  // the same --checkpoint-every, so that their checkpoints fall on the same episodes.
  int checkpoint_every = 20;
  int resume_from = -1;  // >= 0: start from this episode's checkpoint (tdswitch-launch --resume)
  std::string sched = "auto";

  void add_to(CLI::App& cli) {
    DeployOptions::add_to(cli);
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

  // Validates the experiment, run id and config; pins the CPUs and applies --dds-config and, with
  // --secure, the identity of `role` ("plant", "controller/diana", "switch/team"). Throws with a
  // clear message.
  Config make_config(const std::string& role) const {
    Config c = assemble("a deployed node");
    runtime::validate_run_id(run);
    // Before the first participant: Cyclone's threads inherit the affinity.
    if (!cpus.empty()) runtime::pin_process_to(runtime::parse_cpu_list(cpus));
    if (sched == "batch" || (sched == "auto" && pacing() == runtime::Pacing::kLockstep)) runtime::use_batch_scheduling();
    runtime::DomainConfig dds = runtime::resolve_domain_config(dds_config);
    if (!secure.empty()) dds = runtime::with_security(std::move(dds), secure, runtime::identity_name(role));
    runtime::set_default_domain_config(std::move(dds));
    return c;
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

// A deployed node's command line: NodeOptions in a CLI11 app, then run_tool.
struct NodeCommand {
  const char* tool;
  CLI::App cli;
  NodeOptions node;

  NodeCommand(const char* tool_name, const std::string& description) : tool(tool_name), cli(description) {
    node.add_to(cli);
  }
  int run(int argc, char** argv, const std::function<int()>& body) { return run_tool(tool, cli, argc, argv, body); }
};

}  // namespace tdswitch::app
