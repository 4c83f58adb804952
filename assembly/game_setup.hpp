#pragma once
// What differs between the games, built from the configuration: the game itself, the LLP's input
// partition and hyper-parameters, the nominal environment, the ranges of random changes and the
// named schedules. Everything else (agents, switches, the episode driver, outputs) is shared.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "assembly/config.hpp"
#include "controllers/llp_agent.hpp"
#include "plant/environment.hpp"
#include "plant/game.hpp"

namespace tdswitch::assembly {

struct GameSetup {
  std::string name;  // "hallway" or "territory"
  std::unique_ptr<plant::Game> game;
  std::vector<facl::FuzzyPartition> llp_inputs;
  controllers::LlpParams llp;
  plant::Environment nominal;
  std::vector<plant::ParameterRange> random_ranges;
  std::string deploy_schedule;  // the schedule deployment uses by default
  bool cooperative = true;  // the hallway's agents succeed together; the territory's compete
  std::vector<plant::EnvChange> own_changes;  // a game from outside: its deploy schedule ("own")

  std::string llp_kind() const { return "llp/" + name; }
  std::string hlp_kind() const { return "hlp/" + name; }
  std::vector<std::string> env_names() const;
};

// Where the LLP will learn: in pretraining and switch training it explores with llp.sigma; deployed
// (*-deploy runs, their calibration and the deployed controllers) with llp.deploy_sigma; and
// llp.review_fallback_in says in which phases its span review falls back to the deployed weights.
enum class LearningPhase { kTraining, kDeployment };

// Throws ConfigError for values that are valid alone but not together.
GameSetup make_game_setup(const std::string& game, const Config& config,
                          LearningPhase phase = LearningPhase::kTraining);

// A game from outside the project (a user's game in the Python package): the game, its name (the
// policy files' kind), the ranges of its observations (one fuzzy partition of `mfs` sets each), the
// action bound, the nominal environment, the ranges of random changes and the changes of its own
// deploy schedule. The LLP's hyper-parameters come from the configuration (llp.*), as for the others.
struct OwnGame {
  std::string name;
  std::unique_ptr<plant::Game> game;
  std::vector<std::pair<double, double>> observation_ranges;
  int mfs = 5;
  double action_max = 1.0;
  plant::Environment nominal;
  std::vector<plant::ParameterRange> random_ranges;
  std::vector<plant::EnvChange> deploy_changes;
};

// Throws ConfigError for ranges that do not fit the game.
GameSetup own_game_setup(OwnGame own, const Config& config, LearningPhase phase = LearningPhase::kTraining);

// env.schedule resolved for `game`: `experiment_default` when it is "default"; throws ConfigError
// for a schedule of the other game.
plant::EnvironmentSchedule make_schedule(const GameSetup& setup, const Config& config,
                                         const std::string& experiment_default, int episodes, int change_every);

}  // namespace tdswitch::assembly
