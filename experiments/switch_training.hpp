#pragma once
// *-switch-train (docs/design.md 5): the HLP learns over random changes with the pretrained LLP
// (or several, taking turns), its checkpoints validated and the best one kept.
#include "experiments/experiment_context.hpp"
#include "experiments/run_summary.hpp"

namespace tdswitch::experiments {

void switch_train(const ExperimentContext& x, RunSummary& summary);

}  // namespace tdswitch::experiments
