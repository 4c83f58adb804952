#pragma once
// tdswitch-monitor's command line (bin/monitor_main.cpp): the flags every command shares and one
// subcommand per command of monitor/commands.hpp.
#include <CLI/CLI.hpp>

#include "monitor/commands.hpp"
#include "monitor/web_server.hpp"
#include "runtime/stop_signal.hpp"

namespace tdswitch::monitor {

class MonitorCli final {
 public:
  explicit MonitorCli(CLI::App& cli);
  // Runs the parsed command; `stop` (Ctrl-C) ends its waits. Its exit code.
  int run(const runtime::StopToken& stop);

 private:
  void add_echo(CLI::App& cli);
  void add_hz(CLI::App& cli);
  void add_record(CLI::App& cli);
  void add_serve(CLI::App& cli);
  CommonOptions common_;
  EchoOptions echo_;
  HzOptions hz_;
  RecordOptions record_;
  ServeOptions serve_;
  CLI::App* serve_command_ = nullptr;
  CLI::App* list_ = nullptr;
  CLI::App* echo_command_ = nullptr;
  CLI::App* hz_command_ = nullptr;
  CLI::App* dash_ = nullptr;
};

}  // namespace tdswitch::monitor
