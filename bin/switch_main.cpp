// tdswitch-switch --agent NAME|team: the switch of one agent (or, with switch.scope=team, of the
// team) behind DDS (launch/switch_app, deploy/switch_node). A learned switch saves
// OUT/policies/hlp_<unit>.tdp after the last episode.
#include "assembly/cli.hpp"
#include "deploy/switch_node.hpp"
#include "launch/node_options.hpp"
#include "launch/process_setup.hpp"
#include "launch/switch_app.hpp"
#include "runtime/stop_signal.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  launch::NodeCommand command("tdswitch-switch",
                              "tdswitch-switch: the learning switch (HLP) of one agent, or of the team, in a deployed run");
  const launch::NodeOptions& node = command.node;
  launch::AgentNodeOptions served{.agent = {}, .out = {}, .idle_timeout_s = 60.0};
  served.add_to(command.cli, "the agent, or 'team' with switch.scope=team",
                "output folder: a learned switch saves OUT/policies/hlp_<unit>.tdp", "a report");
  std::string hlp, llp;
  command.cli.add_option("--hlp", hlp, "trained HLP policy file (switch.mode=learned)");
  command.cli.add_option("--llp", llp, "the run's pretrained LLP file: the modes calibrated on the LLP (the change "
                                       "detectors, success-threshold) calibrate on it as the in-process run does");

  return command.run(argc, argv, [&] {
    runtime::StopSignal stop;  // SIGINT, SIGTERM: the node's waits end, the run stops
    const assembly::Config config = node.make_config();
    launch::pin_cpus(node.cpus);
    launch::apply_scheduling(node.sched, node.realtime());
    runtime::set_default_domain_config(node.domain_config(msg::Role::switch_unit(served.agent)));
    launch::SwitchApp app(node, served, hlp, llp, config);
    return app.run([&](const launch::SwitchNodeSpec& spec) {
      return std::make_unique<launch::NodeAdapter<deploy::SwitchNode>>(
          deploy::SwitchNodeOptions{.run = node.run,
                                    .domain = node.domain,
                                    .unit = served.agent,
                                    .served = spec.served,
                                    .agents = spec.agents,
                                    .process = command.tool,
                                    .startup_timeout = node.startup_timeout(),
                                    .idle_timeout_s = served.idle_timeout_s,
                                    .episodes = spec.episodes,
                                    .combine = spec.combine,
                                    .resume_after = spec.resume_after,
                                    .stop = stop.token()},
          spec.policy, spec.schedule);
    });
  });
}
