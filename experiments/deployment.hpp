#pragma once
// *-deploy (docs/design.md 5): the pretrained LLP with the switch of switch.mode through the
// deployment schedule; in process, or with the agents and switches behind remote ports (the DDS
// stack's plant).
#include "experiments/experiment_context.hpp"
#include "experiments/run_summary.hpp"

namespace tdswitch::experiments {

void deploy(const ExperimentContext& x, RunSummary& summary);

}  // namespace tdswitch::experiments
