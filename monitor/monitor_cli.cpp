#include "monitor/monitor_cli.hpp"

namespace tdswitch::monitor {

MonitorCli::MonitorCli(CLI::App& cli) {
  cli.require_subcommand(1);
  cli.add_option("--domain", common_.domain, "DDS domain id")->check(CLI::Range(0, 230));
  cli.add_option("--run", common_.run, "run id to watch (default: the one run visible)");
  cli.add_option("--timeout", common_.timeout_s, "seconds to wait for a run to be visible")->check(CLI::Range(0.1, 3600.0));
  cli.add_option("--dds-config", common_.dds_config, "Cyclone DDS XML config file (default: embedded loopback)");
  cli.add_option("--secure", common_.secure,
                 "DDS Security: the folder tdswitch-certs made (the monitor's identity, read-only permissions)");
  list_ = cli.add_subcommand("list", "the runs seen: participants (process, pid, host), topics, readers, writers and their matches");
  add_echo(cli);
  add_hz(cli);
  dash_ = cli.add_subcommand(
      "dash", "live full-screen view of the run (q or Ctrl-C quits); plain lines when stdout is not a terminal");
  add_record(cli);
  add_serve(cli);
}

void MonitorCli::add_serve(CLI::App& cli) {
  serve_command_ = cli.add_subcommand(
      "serve",
      "a live view in the browser: one page with the runs on the domain (participants, the paper's\n"
      "per-episode panes, loop timing) and, with --runs, recorded runs; read-only (docs/monitor.md)");
  serve_command_->add_option("--port", serve_.port, "TCP port (default 8080; 0: any free one)")->check(CLI::Range(0, 65535));
  serve_command_->add_option("--bind", serve_.bind, "address to listen on (default 127.0.0.1; another needs --token)");
  serve_command_->add_option("--token", serve_.token, "every request must carry it (?token=T or Authorization: Bearer T)");
  serve_command_->add_option("--run", common_.run, "only this live run (as the global --run)");
  serve_command_->add_option("--runs", serve_.runs, "folder of recorded runs (run folders, evaluation folders) to serve too");
  serve_command_->add_option("--max-streams", serve_.max_streams, "live streams at once (default 8); more get 503")
      ->check(CLI::Range(1, 256));
}

void MonitorCli::add_echo(CLI::App& cli) {
  echo_command_ = cli.add_subcommand("echo", "print the samples of a topic, one per line");
  echo_command_->add_option("topic", echo_.topic, "topic, e.g. AgentObservation (or tdswitch_AgentObservation)")->required();
  echo_command_->add_option("--agent", echo_.agent, "only this instance (the agent; LoopStats: the role, e.g. plant)");
  echo_command_->add_option("--count", echo_.count, "stop after N samples");
  echo_command_->add_flag("--json", echo_.json, "JSON lines instead of text");
}

void MonitorCli::add_hz(CLI::App& cli) {
  hz_command_ = cli.add_subcommand(
      "hz",
      "the rate of a topic, about once a second: average rate and min/max/std dev of the periods.\n"
      "An event is a new (episode, step) for AgentObservation and AgentCommand (a new episode for the\n"
      "per-episode topics, every sample for LoopStats), so the observation topic's rate is the plant's\n"
      "tick rate (100 Hz hallway, 10 Hz territory in real time) whatever the number of agents; with\n"
      "--agent, only that agent's samples. Periods are between the writer's source timestamps.");
  hz_command_->add_option("topic", hz_.topic, "topic, e.g. AgentObservation")->required();
  hz_command_->add_option("--agent", hz_.agent, "only this instance (the agent; LoopStats: the role)");
  hz_command_->add_option("--window", hz_.window, "periods in the statistics window (default 100)")->check(CLI::PositiveNumber);
}

void MonitorCli::add_record(CLI::App& cli) {
  CLI::App* record = cli.add_subcommand("record", "write the samples of one or more topics to a CSV file");
  record->add_option("topics", record_.topics, "topics")->required();
  record->add_option("--out", record_.out, "CSV file")->required();
  record->add_option("--count", record_.count, "stop after N samples in all");
}

int MonitorCli::run(const runtime::StopToken& stop) {
  common_.stop = stop;
  if (*list_) return list_command(common_);
  if (*echo_command_) return echo_command(common_, echo_);
  if (*hz_command_) return hz_command(common_, hz_);
  if (*dash_) return dash_command(common_);
  if (*serve_command_) return serve_command(common_, serve_);
  return record_command(common_, record_);  // require_subcommand(1): the one left
}

}  // namespace tdswitch::monitor
