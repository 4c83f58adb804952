#pragma once
// tdswitch-launch's work: a deployed run's nodes as child processes, supervised (launch/launcher.cpp
// says how). Needs the DDS runtime: built as tdswitch_launcher, with TDSWITCH_WITH_DDS only.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "launch/node_options.hpp"
#include "runtime/stop_signal.hpp"

namespace tdswitch::launch {

struct LaunchOptions {
  DeployOptions deploy;
  std::string out;
  std::string llp;   // empty: pretrain one first
  std::string hlp;   // empty: train one first (switch.mode=learned)
  std::string run;   // empty: made from the pid and the clock
  std::string cpus = "auto";
  std::string sched = "auto";  // the nodes' --sched
  bool quiet = false;
  bool force = false;  // an --out holding another run: remove its results first (else refused)
  std::string resume;  // --resume OUT: continue the run in OUT from the newest episode every node has a checkpoint of
  bool respawn = false;  // a node that dies: stop the others (they checkpoint), start all again from the checkpoint
  int max_respawns = 3;
  int checkpoint_every = 20;  // episodes, passed to every node
  // --controller-exe AGENT=PATH: start this executable instead of tdswitch-controller for AGENT
  // (e.g. tdswitch-controller-fastdds: a mixed-vendor run). It gets the same flags.
  std::vector<std::string> controller_exe;

  void add_to(CLI::App& cli);
};

// Trains what is missing in-process, starts the nodes, waits for them. A stop (`stop`, from the
// main's StopSignal) is forwarded to every child as SIGTERM, then Interrupted is thrown. Throws
// std::invalid_argument for bad options, std::runtime_error naming the child that failed with what
// it said in its status file (or how it died, when it wrote none) and its log.
void launch(LaunchOptions options, const runtime::StopToken& stop);

}  // namespace tdswitch::launch
