#include "experiments/experiment_context.hpp"

#include <algorithm>

#include "assembly/components.hpp"
#include "experiments/episode_loop.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/run_output.hpp"
#include "facl/random.hpp"

namespace tdswitch::experiments {

using assembly::LearningPhase;
using assembly::Stage;
using assembly::game_name;
using assembly::make_game_setup;
using assembly::make_schedule;

namespace {

assembly::GameSetup game_setup(const RunRequest& r, const assembly::Experiment& kind, const assembly::Config& config) {
  const auto phase = kind.stage == Stage::kDeploy ? LearningPhase::kDeployment : LearningPhase::kTraining;
  return r.game_setup ? r.game_setup(config, phase) : make_game_setup(game_name(kind.game), config, phase);
}

}  // namespace

ExperimentContext::ExperimentContext(const RunRequest& r)
    : request(r),
      kind(assembly::parse_experiment(r.experiment)),
      config(r.config),
      settings(assembly::experiment_settings(config, kind)),
      seed(settings.seed),
      setup(game_setup(r, kind, config)),
      game(*setup.game),
      names(game.agent_names()),
      env_names(setup.env_names()) {}

bool ExperimentContext::checkpointed() const {
  return !request.checkpoint_role.empty() && kind.stage != Stage::kSwitchTrain;
}

CheckpointStore ExperimentContext::checkpoint_store() const {
  return CheckpointStore(request.out, {request.experiment, config_hash(config.to_yaml()), request.checkpoint_role});
}

plant::EnvironmentSchedule ExperimentContext::main_schedule() const {
  if (kind.stage == Stage::kPretrain)
    return make_schedule(setup, config, "fixed", episodes(), settings.env_change_every);
  if (kind.stage == Stage::kSwitchTrain)
    return make_schedule(setup, config, "random", episodes(), settings.switch_train.change_every);
  return make_schedule(setup, config, setup.deploy_schedule, episodes(), settings.env_change_every);
}

double ExperimentContext::greedy_success(const std::vector<controllers::LlpAgent>& agents,
                                         const plant::Environment& env, int episodes, const std::string& stream) const {
  std::vector<controllers::LlpAgent> copies = agents;
  InProcessAgents port(copies, game.observation_size());
  InProcessSwitches off = fixed_switches(agent_count(), false, assembly::switch_params_from(config));
  const auto fixed = plant::EnvironmentSchedule::fixed(env, {});
  plant::EpisodeDriver driver(game, fixed, port, off, facl::stream_seed(seed, stream));
  History history(names.size());
  play(driver, request.stop, episodes, nullptr, &history, nullptr);
  const auto& s = history.success[0];
  return static_cast<double>(std::count(s.begin(), s.end(), 1)) / episodes;
}

}  // namespace tdswitch::experiments
