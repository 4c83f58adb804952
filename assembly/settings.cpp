#include "assembly/settings.hpp"

#include "assembly/parameters.hpp"

namespace tdswitch::assembly {

ExperimentSettings experiment_settings(const Config& c, const Experiment& experiment) {
  const Parameters x = read_parameters(c);
  ExperimentSettings s = x.experiment;
  s.episodes = experiment.stage == Stage::kPretrain      ? x.episodes.pretrain
               : experiment.stage == Stage::kSwitchTrain ? x.episodes.switch_train
                                                         : x.episodes.deploy;
  s.territory_steer_max = x.territory.game.steer_max;
  return s;
}

}  // namespace tdswitch::assembly
