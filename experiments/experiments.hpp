#pragma once
// The in-process experiments of docs/design.md 5: hallway-pretrain, hallway-switch-train,
// hallway-deploy. Each writes OUT/episodes.csv, OUT/summary.json, OUT/config.yaml, OUT/policies/.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <stop_token>
#include <string>
#include <vector>

#include "experiments/checkpoints.hpp"
#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "plant/episode_driver.hpp"
#include "plant/ports.hpp"

namespace tdswitch::experiments {

struct RunRequest {
  std::string experiment;
  std::filesystem::path out;
  assembly::Config config;
  std::optional<std::filesystem::path> llp;  // pretrained LLP file
  std::optional<std::filesystem::path> hlp;  // trained HLP file
  // *-switch-train only: further pretrained LLPs; the switch is trained over all of them, the
  // agents taking the next one's weights (and the switch its calibration) at every change.
  std::vector<std::filesystem::path> more_llps;
  bool plot = false;
  bool quiet = false;  // no progress lines
  // A command's own run (not a part of another one): claim `out` with OUT/run.json (RunRecord:
  // refused when it holds another run, unless `force`, and when a --llp/--hlp lies inside it).
  bool claim_output = false;
  bool force = false;
  // Deployed: the agents and switches live in other processes behind these ports (a DDS transport).
  // Only for *-deploy; the run then builds no components of its own and saves no policies (each node
  // saves its own), but writes the same episodes.csv and summary.json.
  plant::AgentPort* remote_agents = nullptr;
  plant::SwitchPort* remote_switches = nullptr;
  // Checkpoints of the main run (experiments/checkpoints): saved into OUT/checkpoints/<checkpoint_role>/
  // after episode 0, at the cadence, after the last episode and when the run is stopped; none
  // with an empty role (the default: evaluate and reproduce have completion markers of their own,
  // and a prerequisite is a part of another run). `tdswitch run` sets "run", the plant "plant".
  // Only *-pretrain and *-deploy are checkpointed and resume.
  std::string checkpoint_role;
  CheckpointCadence checkpoint_cadence;
  // Continue the run in `out` from a checkpoint: the newest that loads, or `resume_episode`
  // (a deployed plant: the episode the launcher chose for every node).
  bool resume = false;
  std::optional<int> resume_episode;
  // The process's stop request (SIGINT, SIGTERM: runtime::StopToken::stop_token() of the main's
  // StopSignal): the run stops after the episode in play, checkpointed, run.json "interrupted", and
  // throws facl::Interrupted. A default token never stops.
  std::stop_token stop;
  // Called after each episode of the main run with its records (the deployed plant publishes them
  // for tdswitch-monitor); empty: nothing.
  std::function<void(std::span<const plant::EpisodeRecord>)> on_episode;
  // A game from outside (own_game_setup: a user's game in the Python package) in place of the
  // experiment's: called once with the run's configuration; empty: the experiment's own game.
  std::function<assembly::GameSetup(const assembly::Config&, assembly::LearningPhase)> game_setup;
};

// Throws ConfigError (bad values), RunError (output, policy files) or std::invalid_argument.
void run_experiment(const RunRequest& request);

}  // namespace tdswitch::experiments
