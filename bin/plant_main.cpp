// tdswitch-plant: the plant of a *-deploy experiment with DDS ports (launch/plant_app,
// deploy/plant_node). Waits for controller/<agent> and switch/<unit> of its run.
#include "assembly/cli.hpp"
#include "launch/node_options.hpp"
#include "launch/plant_app.hpp"
#include "launch/process_setup.hpp"
#include "runtime/stop_signal.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  launch::NodeCommand command("tdswitch-plant",
                              "tdswitch-plant: the plant of a deployed run (game, schedule, episode driver over DDS)");
  const launch::NodeOptions& node = command.node;
  launch::PlantFlags flags;
  command.cli.add_option("--out", flags.out, "output folder")->required();
  command.cli.add_option("--step-timeout", flags.step_timeout_s, "lockstep: seconds to wait for a step's commands")
      ->check(CLI::Range(0.01, 3600.0));
  command.cli.add_option("--episode-timeout", flags.episode_timeout_s, "seconds to wait for reports and decisions")
      ->check(CLI::Range(0.01, 3600.0));
  command.cli.add_flag("--quiet", flags.quiet, "no progress lines");

  return command.run(argc, argv, [&] {
    runtime::StopSignal stop;  // SIGINT, SIGTERM: the node's waits end, the run stops
    const assembly::Config config = node.make_config();
    launch::pin_cpus(node.cpus);
    launch::apply_scheduling(node.sched, node.realtime());
    runtime::set_default_domain_config(node.domain_config(msg::Role::plant()));
    launch::PlantApp plant(node, flags, config);
    return plant.run([&](const launch::PlantPeersSpec& spec) {
      return std::make_unique<launch::CyclonePlant>(deploy::PlantNodeOptions{.link = spec.link,
                                                                           .domain = node.domain,
                                                                           .process = command.tool,
                                                                           .startup_timeout_s = node.startup_timeout_s,
                                                                           .stop = stop.token()});
    });
  });
}
