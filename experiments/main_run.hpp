#pragma once
// The main run of an experiment: its own episodes on its schedule, written to OUT/episodes.csv,
// summarised into the RunSummary, checkpointed and resumed (experiments/checkpointing), and the
// LLP saved to OUT/policies/llp.tdp when the agents are in this process.
#include <functional>
#include <string>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "experiments/experiment_context.hpp"
#include "experiments/run_summary.hpp"
#include "facl/checkpoint.hpp"
#include "plant/ports.hpp"

namespace tdswitch::experiments {

// What a step adds to the main run beyond the driver, the history and the agents.
struct MainRunSteps {
  std::function<void(int)> after_episode;  // with the 1-based episode just played
  std::function<void()> after_last_episode;  // before the summary is made and the policies saved
  // The step's own state in a checkpoint (the switches' state, pretraining's best policy so far).
  std::function<void(facl::Checkpoint&)> save;
  std::function<void(const facl::Checkpoint&, const std::string& source)> load;
};

// Plays the run's episodes in `schedule` with the given ports. `agents`: the in-process agents
// behind `agent_port` (checkpointed, summarised and saved), or null when they are remote. Resumed,
// first loads the driver, history, agents and the step's state from the checkpoint and cuts the
// CSV there.
void play_main(const ExperimentContext& x, std::vector<controllers::LlpAgent>* agents, plant::AgentPort& agent_port,
               plant::SwitchPort& switches, const plant::EnvironmentSchedule& schedule, RunSummary& summary,
               const MainRunSteps& steps = {});

}  // namespace tdswitch::experiments
