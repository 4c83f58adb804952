#pragma once
// What a tdswitch-launch request resolves to (a Deployment, checked by launch/launcher.cpp), and
// from it the plan of one attempt: which processes, with which argv, logs and status files. The
// children are the binaries next to tdswitch-launch: one tdswitch-controller per agent (or the
// executable --controller-exe names), one tdswitch-switch per unit, one tdswitch-plant. No DDS.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "switch/switch_modes.hpp"
#include "launch/launch_supervisor.hpp"

namespace tdswitch::launch {

struct Deployment {
  assembly::Config config;  // the effective configuration, written to OUT/config.yaml
  std::string experiment;
  std::string game;  // "hallway" or "territory"
  std::string pace;  // "lockstep" or "realtime"
  int domain = 0;
  double startup_timeout_s = 10.0;
  int checkpoint_every = 20;
  std::string sched;  // the nodes' --sched
  std::filesystem::path out_dir;  // absolute
  std::filesystem::path bin;      // the folder of tdswitch-launch and the nodes' binaries
  bool resuming = false;
  bool force = false;
  bool quiet = false;
  bool respawn = false;
  int max_respawns = 3;
  std::string run;
  std::string cpus;  // a CPU list, or "none" (not pinned)
  std::vector<int> trial_cpus;  // --cpus auto in lockstep: the CPUs of the trial's "not pinned" side
  std::string dds_config;  // absolute, or empty
  std::string secure;      // absolute, or empty
  std::string llp, hlp;    // as given until the prerequisites exist, then absolute
  learning_switch::SwitchMode mode = learning_switch::SwitchMode::kLearned;  // switch.mode
  bool switch_calibrates = false;  // the switch nodes calibrate on the LLP: they get --llp too
  std::vector<std::string> names;  // the game's agents
  std::vector<std::string> units;  // the switch units: the agents, or "team"
  std::map<std::string, std::string> controller_exe;  // --controller-exe: agent -> absolute path
};

// The deployed roles in the order their processes start: the controllers and switches first, the
// plant last (it starts the clock once they are there).
std::vector<std::string> node_roles(const Deployment& d);

// The flags every node gets in one attempt: its run id, and `resume_from` (-1: the start).
std::vector<std::string> common_node_args(const Deployment& d, const std::string& run, int resume_from);

// OUT/logs/<role>[suffix].log, "/" as "-": "controller/diana", ".respawn-1" ->
// controller-diana.respawn-1.log (a respawned attempt's logs beside the first attempt's).
std::filesystem::path node_log_path(const std::filesystem::path& out, const std::string& role,
                                    const std::string& suffix);
// Where a node says how it ended: the plant OUT/summary.failed.json, the others OUT/nodes/<role>.json.
std::filesystem::path node_status_path(const std::filesystem::path& out, const std::string& role);

// One attempt's children, in node_roles' order, each with the `common` flags first.
std::vector<ChildSpec> plan_nodes(const Deployment& d, const std::vector<std::string>& common,
                                  const std::string& log_suffix);

}  // namespace tdswitch::launch
