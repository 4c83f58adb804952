#include "assembly/settings.hpp"

#include "assembly/parameters.hpp"

namespace tdswitch::app {

ExperimentSettings experiment_settings(const Config& c, const Experiment& experiment) {
  const Parameters x = read_parameters(c);
  ExperimentSettings s = x.experiment;
  s.episodes = experiment.stage == Stage::kPretrain      ? x.episodes.pretrain
               : experiment.stage == Stage::kSwitchTrain ? x.episodes.switch_train
                                                         : x.episodes.deploy;
  const auto reward = x.switch_.params.reward;
  s.switch_.scaled = x.switch_.input == learning_switch::SwitchInputKind::kScaled ||
                     reward == learning_switch::SwitchRewardKind::kScaled ||
                     reward == learning_switch::SwitchRewardKind::kAnomaly;
  // The success-threshold rule shares the guard's window and margin (switch.success_*).
  s.switch_.success_window = x.switch_.params.guard_window;
  s.switch_.success_margin = x.switch_.params.guard_margin;
  if (s.switch_.scaled && !s.switch_.calibration.calibrate)
    throw ConfigError("config: switch.input or switch.reward 'scaled' needs switch.calibrate=true");
  s.territory_steer_max = x.territory.game.steer_max;
  return s;
}

}  // namespace tdswitch::app
