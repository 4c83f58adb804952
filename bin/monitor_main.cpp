// tdswitch-monitor [--domain N] [--run ID] COMMAND: watch a running deployment from the console,
// as `ros2 topic` does for ROS 2 (monitor/monitor_cli.hpp, monitor/commands.hpp; docs/monitor.md).
#include <CLI/CLI.hpp>

#include "assembly/cli.hpp"
#include "monitor/monitor_cli.hpp"
#include "runtime/stop_signal.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  CLI::App cli{"tdswitch-monitor: watch a running tdswitch deployment (readers only; never disturbs the run)"};
  monitor::MonitorCli commands(cli);
  return assembly::run_tool("tdswitch-monitor", cli, argc, argv, [&] {
    runtime::StopSignal stop;  // Ctrl-C: the command's waits end
    return commands.run(stop.token());
  });
}
