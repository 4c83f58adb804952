// tdswitch-controller-fastdds --agent NAME: tdswitch-controller's LLP (launch/controller_app) over
// eProsima Fast DDS 2.9 instead of Cyclone DDS (deploy/fastdds; no libddsc in it). The same flags as
// tdswitch-controller; --secure and --dds-config it refuses by name, exit 2. --wrong-qos POLICY (a
// test aid, hidden from --help): one setting wrong on purpose (tests/deploy/mismatch_test.sh).
#include "assembly/cli.hpp"
#include "deploy/fastdds/fastdds_controller_node.hpp"
#include "launch/controller_app.hpp"
#include "launch/node_flags.hpp"
#include "launch/process_setup.hpp"
#include "runtime/stop_signal.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  launch::BasicNodeCommand<launch::NodeFlags> command("tdswitch-controller-fastdds",
                                               "tdswitch-controller-fastdds: one agent's LLP in a deployed run, over Fast DDS");
  const launch::NodeFlags& node = command.node;
  launch::AgentNodeOptions served;
  served.add_to(command.cli, "the agent (as the game names it)",
                "output folder: the policy goes to OUT/policies/llp_<agent>.tdp", "an observation");
  launch::ControllerFiles files;
  std::string wrong_qos;
  command.cli.add_option("--llp", files.llp, "pretrained LLP policy file")->required();
  command.cli.add_option("--policy-out", files.policy_out, "where to save the policy (instead of OUT/policies/...)");
  // Test aid: empty group name hides it from --help (docs/protocol.md, "What does not match").
  command.cli.add_option("--wrong-qos", wrong_qos, "test aid: one of reliability, durability, partition, type")
      ->group("");

  return command.run(argc, argv, [&] {
    runtime::StopSignal stop;  // SIGINT, SIGTERM: the node's waits end, the run stops
    deploy::fastdds::refuse_cyclone_only_flags(node.secure, node.dds_config);
    const auto wrong = deploy::fastdds::parse_wrong_qos(wrong_qos);
    const assembly::Config config = node.assemble("a deployed node");
    deploy::fastdds::validate_name("run id", node.run);
    deploy::fastdds::validate_name("agent", served.agent);
    launch::pin_cpus(node.cpus);
    launch::apply_scheduling(node.sched, node.realtime());
    launch::ControllerApp controller(command.tool, node, served, files, config);
    return controller.run([&](const launch::ControllerNodeSpec& spec) {
      return launch::make_controller_node<deploy::fastdds::FastDdsControllerNode>(
          deploy::fastdds::FastDdsControllerOptions{
              .run = node.run, .domain = node.domain, .agent = served.agent, .process = command.tool,
              .realtime = node.realtime(), .period = spec.period, .startup_timeout = node.startup_timeout(),
              .idle_timeout_s = served.idle_timeout_s, .episodes = spec.episodes,
              .observation_size = spec.observation_size, .deadline_qos = spec.deadline_qos, .wrong = wrong,
              .stop = stop.token()},
          spec);
    });
  });
}
