#pragma once
// What every step of one in-process experiment reads: the request, its configuration and settings,
// the game, and the helpers that depend only on them (the run's schedule, its checkpoint store,
// the greedy success of a policy).
#include <cstdint>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "assembly/settings.hpp"
#include "controllers/llp_agent.hpp"
#include "experiments/checkpoints.hpp"
#include "experiments/experiments.hpp"
#include "plant/environment.hpp"

namespace tdswitch::experiments {

struct ExperimentContext {
  explicit ExperimentContext(const RunRequest& r);
  ExperimentContext(const ExperimentContext&) = delete;
  ExperimentContext& operator=(const ExperimentContext&) = delete;

  const RunRequest& request;
  assembly::Experiment kind;
  assembly::Config config;
  assembly::ExperimentSettings settings;
  std::uint64_t seed;
  assembly::GameSetup setup;
  plant::Game& game;
  std::vector<std::string> names;  // the agents'
  std::vector<std::string> env_names;

  int episodes() const { return settings.episodes; }
  int agent_count() const { return static_cast<int>(names.size()); }
  // Only the main run of *-pretrain and *-deploy with a checkpoint role is checkpointed.
  bool checkpointed() const;
  CheckpointStore checkpoint_store() const;
  // The schedule of this run's own episodes.
  plant::EnvironmentSchedule main_schedule() const;
  // Greedy success ratio of the agents' current weights: learning off, `episodes` episodes in `env`,
  // start positions from their own stream, played by copies so that training is not disturbed (the
  // agents' span reviews never see these episodes).
  double greedy_success(const std::vector<controllers::LlpAgent>& agents, const plant::Environment& env, int episodes,
                        const std::string& stream) const;
};

}  // namespace tdswitch::experiments
