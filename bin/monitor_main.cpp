// tdswitch-monitor [--domain N] [--run ID] COMMAND: watch a running deployment from the console,
// as `ros2 topic` does for ROS 2 (monitor/commands.hpp; docs/monitor.md).
#include <CLI/CLI.hpp>

#include "assembly/cli.hpp"
#include "monitor/commands.hpp"

using namespace tdswitch::monitor;

int main(int argc, char** argv) {
  CLI::App cli{"tdswitch-monitor: watch a running tdswitch deployment (readers only; never disturbs the run)"};
  cli.require_subcommand(1);
  CommonOptions common;
  cli.add_option("--domain", common.domain, "DDS domain id")->check(CLI::Range(0, 230));
  cli.add_option("--run", common.run, "run id to watch (default: the one run visible)");
  cli.add_option("--timeout", common.timeout_s, "seconds to wait for a run to be visible")->check(CLI::Range(0.1, 3600.0));
  cli.add_option("--dds-config", common.dds_config, "Cyclone DDS XML config file (default: embedded loopback)");

  cli.add_option("--secure", common.secure,
                 "DDS Security: the folder tdswitch-certs made (the monitor's identity, read-only permissions)");

  auto* list = cli.add_subcommand("list", "the runs seen: participants (process, pid, host), topics, readers, writers and their matches");

  EchoOptions echo;
  auto* echo_cmd = cli.add_subcommand("echo", "print the samples of a topic, one per line");
  echo_cmd->add_option("topic", echo.topic, "topic, e.g. AgentObservation (or tdswitch_AgentObservation)")->required();
  echo_cmd->add_option("--agent", echo.agent, "only this instance (the agent; LoopStats: the role, e.g. plant)");
  echo_cmd->add_option("--count", echo.count, "stop after N samples");
  echo_cmd->add_flag("--json", echo.json, "JSON lines instead of text");

  HzOptions hz;
  auto* hz_cmd = cli.add_subcommand(
      "hz",
      "the rate of a topic, about once a second: average rate and min/max/std dev of the periods.\n"
      "An event is a new (episode, step) for AgentObservation and AgentCommand (a new episode for the\n"
      "per-episode topics, every sample for LoopStats), so the observation topic's rate is the plant's\n"
      "tick rate (100 Hz hallway, 10 Hz territory in real time) whatever the number of agents; with\n"
      "--agent, only that agent's samples. Periods are between the writer's source timestamps.");
  hz_cmd->add_option("topic", hz.topic, "topic, e.g. AgentObservation")->required();
  hz_cmd->add_option("--agent", hz.agent, "only this instance (the agent; LoopStats: the role)");
  hz_cmd->add_option("--window", hz.window, "periods in the statistics window (default 100)")->check(CLI::PositiveNumber);

  auto* dash = cli.add_subcommand(
      "dash", "live full-screen view of the run (q or Ctrl-C quits); plain lines when stdout is not a terminal");

  RecordOptions record;
  auto* record_cmd = cli.add_subcommand("record", "write the samples of one or more topics to a CSV file");
  record_cmd->add_option("topics", record.topics, "topics")->required();
  record_cmd->add_option("--out", record.out, "CSV file")->required();
  record_cmd->add_option("--count", record.count, "stop after N samples in all");

  return tdswitch::app::run_tool("tdswitch-monitor", cli, argc, argv, [&] {
    if (*list) return list_command(common);
    if (*echo_cmd) return echo_command(common, echo);
    if (*hz_cmd) return hz_command(common, hz);
    if (*dash) return dash_command(common);
    return record_command(common, record);  // require_subcommand(1): the one left
  });
}
