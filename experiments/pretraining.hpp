#pragma once
// *-pretrain (docs/design.md 5): the LLP learns in a fixed environment; the best validated greedy
// policy is kept and evaluated (the hallway: greedy episodes; the territory: each side against a
// scripted opponent).
#include "experiments/experiment_context.hpp"
#include "experiments/run_summary.hpp"

namespace tdswitch::experiments {

void pretrain(const ExperimentContext& x, RunSummary& summary);

}  // namespace tdswitch::experiments
