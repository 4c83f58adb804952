#pragma once
// Switch training's validation: the frozen switch of a checkpoint deployed with the pretrained LLP
// on a validation schedule of its own, and the numbers its score is made of.
#include <functional>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "experiments/experiment_context.hpp"
#include "experiments/run_summary.hpp"
#include "plant/environment.hpp"
#include "switch/learning_switch.hpp"

namespace tdswitch::experiments {

struct ValidationSchedule {
  plant::EnvironmentSchedule schedule;
  std::vector<bool> breaking;  // per change of a screened schedule: does it break the LLP
};

// Random changes every switch_train.validation_change_every episodes, or with
// switch_train.validation_screen, changes screened against the pretrained LLP (summary.json's
// "validation_screen").
ValidationSchedule make_validation_schedule(const ExperimentContext& x,
                                            const std::vector<controllers::LlpAgent>& pretrained, RunSummary& summary);

struct Validation {
  double success, learning;  // the team's success and learning fraction
  double reaction;  // breaking changes (screened) reacted to within kCriteria.reaction_episodes; 1 with none
};

// Deploys frozen copies of `learned` (each first given to `prepare`) with fresh copies of the
// pretrained agents on the validation schedule.
Validation validation_run(const ExperimentContext& x, const std::vector<controllers::LlpAgent>& pretrained,
                          const std::vector<learning_switch::LearningSwitch*>& learned,
                          const ValidationSchedule& validation,
                          const std::function<void(learning_switch::LearningSwitch&)>& prepare);

}  // namespace tdswitch::experiments
