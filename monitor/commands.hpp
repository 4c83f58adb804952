#pragma once
// The commands of tdswitch-monitor (bin/monitor_main.cpp parses the flags into these and calls them).
// Each returns the process exit code: 0 done (also: the run ended while watching, Ctrl-C), 1 no run
// visible / DDS failure, 2 bad arguments. Diagnostics go to stderr, samples to stdout.
#include <cstddef>
#include <string>
#include <vector>

#include "runtime/stop_signal.hpp"

namespace tdswitch::monitor {

struct CommonOptions {
  runtime::StopToken stop;  // the process's stop request (Ctrl-C): ends every wait
  int domain = 0;
  std::string run;          // empty: the one run visible
  double timeout_s = 5.0;   // for a run to become visible
  std::string dds_config;   // empty: the embedded loopback config (or CYCLONEDDS_URI)
  std::string secure;       // empty: no DDS Security; else tdswitch-certs' folder (identity "monitor")
};

int list_command(const CommonOptions& common);

struct EchoOptions {
  std::string topic;
  std::string agent;  // empty: every instance
  std::size_t count = 0;  // 0: until the run ends or Ctrl-C
  bool json = false;
};
int echo_command(const CommonOptions& common, const EchoOptions& options);

struct HzOptions {
  std::string topic;
  std::string agent;
  std::size_t window = 100;
};
int hz_command(const CommonOptions& common, const HzOptions& options);

int dash_command(const CommonOptions& common);

struct RecordOptions {
  std::vector<std::string> topics;
  std::string out;
  std::size_t count = 0;  // 0: until the run ends or Ctrl-C
};
int record_command(const CommonOptions& common, const RecordOptions& options);

}  // namespace tdswitch::monitor
