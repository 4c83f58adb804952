#pragma once
// The experiments' own settings (docs/design.md 5 and the switch-training protocol), filled from the
// configuration by its one description of the keys (assembly/parameters): the experiments use these
// fields, not key strings. Every value was validated when it was set (assembly/config); what holds
// only between keys is checked here. The games' settings are plant::HallwayParams / TerritoryParams
// (assembly/game_setup), the switch's learning_switch::SwitchParams and DetectorParams
// (assembly/components), the nodes' DeployOptions.
#include <cstdint>

#include "assembly/config.hpp"
#include "switch/switch_modes.hpp"

namespace tdswitch::assembly {

using learning_switch::SwitchMode;  // one value per mode (switch/switch_modes)

struct CalibrationSettings {
  bool calibrate = true;
  // The HLP's scales, as multiples of the calibrated median TD std.
  double a = 1, d = 3, mu_range = 2, sigma_range = 10;
};

struct ValidationSettings {
  int every = 0;  // episodes between validations of a candidate; 0: once, at its end
  int episodes = 0, change_every = 0;
  bool screen = false;  // changes screened against the LLP
  int screen_episodes = 0;
  double learning_cost = 0, reaction_weight = 0;  // score = success - cost x learning + weight x reaction
};

struct ExperimentSettings {
  std::uint64_t seed = 0;
  int episodes = 0;  // of this experiment
  int env_change_every = 0;
  int auto_pretrain_episodes = 0, auto_switch_train_episodes = 0;  // prerequisites trained on the way
  struct {
    int checkpoint_every = 0, checkpoint_episodes = 0, eval_episodes = 0;
  } pretrain;
  struct {
    int change_every = 0;
    bool reset_llp = true;
    int candidates = 1;
    ValidationSettings validation;
  } switch_train;
  struct {
    SwitchMode mode = SwitchMode::kLearned;
    double mu_range = 0, sigma_max = 0, threshold = 0;  // uncalibrated input ranges; the threshold's level
    int success_window = 0;  // success-threshold: its window, and its level below the greedy success
    double success_margin = 0;
    int oracle_span = 0;  // oracle: learning episodes after each scheduled change
    CalibrationSettings calibration;
  } switch_;
  double territory_steer_max = 0;  // the scripted opponents' steering limit
};

// Throws ConfigError for values that are valid alone but not together.
ExperimentSettings experiment_settings(const Config& config, const Experiment& experiment);

}  // namespace tdswitch::assembly
