#include "assembly/settings.hpp"


namespace tdswitch::app {
namespace {

SwitchMode mode_of(const std::string& mode) {
  if (mode == "learned") return SwitchMode::kLearned;
  if (mode == "off") return SwitchMode::kOff;
  if (mode == "on") return SwitchMode::kOn;
  if (mode == "threshold") return SwitchMode::kThreshold;
  if (mode == "oracle") return SwitchMode::kOracle;
  if (mode == "success-threshold") return SwitchMode::kSuccessThreshold;
  return SwitchMode::kDetector;  // the config allows nothing else (learning_switch::is_detector_mode)
}

}  // namespace

ExperimentSettings experiment_settings(const Config& c, const Experiment& experiment) {
  auto integer = [&](const char* key) { return static_cast<int>(c.integer(key)); };
  ExperimentSettings s;
  s.seed = static_cast<std::uint64_t>(c.integer("seed"));
  s.episodes = integer(experiment.stage == Stage::kPretrain      ? "pretrain.episodes"
                       : experiment.stage == Stage::kSwitchTrain ? "switch_train.episodes"
                                                                 : "deploy.episodes");
  s.env_change_every = integer("env.change_every");
  s.auto_pretrain_episodes = integer("auto.pretrain_episodes");
  s.auto_switch_train_episodes = integer("auto.switch_train_episodes");
  s.pretrain = {integer("pretrain.checkpoint_every"), integer("pretrain.checkpoint_episodes"),
                integer("pretrain.eval_episodes")};
  s.switch_train.change_every = integer("switch_train.change_every");
  s.switch_train.reset_llp = c.flag("switch_train.reset_llp");
  s.switch_train.candidates = integer("switch_train.candidates");
  s.switch_train.validation = {integer("switch_train.validate_every"),
                               integer("switch_train.validation_episodes"),
                               integer("switch_train.validation_change_every"),
                               c.flag("switch_train.validation_screen"),
                               integer("switch_train.screen_episodes"),
                               c.real("switch_train.validation_learning_cost"),
                               c.real("switch_train.validation_reaction_weight"),
                               c.real("switch_train.validation_shortfall_weight")};
  s.switch_.mode = mode_of(c.choice("switch.mode"));
  s.switch_.scaled = c.choice("switch.input") == "scaled" || c.choice("switch.reward") == "scaled" ||
                     c.choice("switch.reward") == "anomaly";
  s.switch_.success_window = static_cast<int>(c.integer("switch.success_window"));
  s.switch_.success_margin = c.real("switch.success_margin");
  s.switch_.mu_range = c.real("switch.mu_range");
  s.switch_.sigma_max = c.real("switch.sigma_max");
  s.switch_.threshold = c.real("switch.threshold");
  s.switch_.calibration = {c.flag("switch.calibrate"), c.real("switch.calibration_a"), c.real("switch.calibration_d"),
                           c.real("switch.calibration_mu_range"), c.real("switch.calibration_sigma_range")};
  if (s.switch_.scaled && !s.switch_.calibration.calibrate)
    throw ConfigError("config: switch.input or switch.reward 'scaled' needs switch.calibrate=true");
  s.territory_steer_max = c.real("territory.steer_max");
  return s;
}

}  // namespace tdswitch::app
