// tdswitch-controller --agent NAME: one agent's LLP behind DDS (launch/controller_app,
// deploy/controller_node). After the last episode it saves its policy (OUT/policies/llp_<agent>.tdp
// or --policy-out), atomically.
#include "assembly/cli.hpp"
#include "deploy/controller_node.hpp"
#include "launch/controller_app.hpp"
#include "launch/node_options.hpp"
#include "launch/process_setup.hpp"
#include "runtime/stop_signal.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  launch::NodeCommand command("tdswitch-controller", "tdswitch-controller: one agent's LLP in a deployed run");
  const launch::NodeOptions& node = command.node;
  launch::AgentNodeOptions served;
  served.add_to(command.cli, "the agent (as the game names it)",
                "output folder: the policy goes to OUT/policies/llp_<agent>.tdp", "an observation");
  launch::ControllerFiles files;
  command.cli.add_option("--llp", files.llp, "pretrained LLP policy file")->required();
  command.cli.add_option("--policy-out", files.policy_out, "where to save the policy (instead of OUT/policies/...)");

  return command.run(argc, argv, [&] {
    runtime::StopSignal stop;  // SIGINT, SIGTERM: the node's waits end, the run stops
    const assembly::Config config = node.make_config();
    launch::pin_cpus(node.cpus);
    launch::apply_scheduling(node.sched, node.realtime());
    runtime::set_default_domain_config(node.domain_config(msg::Role::controller(served.agent)));
    launch::ControllerApp controller(command.tool, node, served, files, config);
    return controller.run([&](const launch::ControllerNodeSpec& spec) {
      return launch::make_controller_node<deploy::ControllerNode>(
          deploy::ControllerNodeOptions{.run = node.run,
                                        .domain = node.domain,
                                        .agent = served.agent,
                                        .process = command.tool,
                                        .pacing = node.pacing(),
                                        .period = spec.period,
                                        .startup_timeout = node.startup_timeout(),
                                        .idle_timeout_s = served.idle_timeout_s,
                                        .episodes = spec.episodes,
                                        .observation_size = spec.observation_size,
                                        .deadline_qos = spec.deadline_qos,
                                        .stop = stop.token()},
          spec);
    });
  });
}
