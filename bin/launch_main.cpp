// tdswitch-launch NAME [the options of tdswitch run] --pace lockstep|realtime [--run ID]
//   [--domain N] [--dds-config FILE]: a deployed run's nodes as child processes (launch/launcher).
#include "assembly/cli.hpp"
#include "launch/launcher.hpp"
#include "runtime/stop_signal.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"tdswitch-launch: a deployed run: one plant, one controller per agent and the switches, over DDS"};
  tdswitch::launch::LaunchOptions options;
  options.add_to(cli);
  return tdswitch::assembly::run_tool("tdswitch-launch", cli, argc, argv, [&] {
    // SIGINT/SIGTERM: the launcher stops its children (they checkpoint) and exits 130; the
    // prerequisites it trains in-process stop after an episode, as `tdswitch run` does.
    const tdswitch::runtime::StopSignal stop;
    tdswitch::launch::launch(options, stop.token());
    return tdswitch::assembly::kExitOk;
  });
}
