#pragma once
// The switches of an in-process run: the scales they read the LLP's statistics in (calibrated on
// the LLP, docs/design.md 4.5) and the switch port switch.mode asks for.
#include <memory>
#include <string>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "experiments/experiment_context.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/run_summary.hpp"
#include "switch/learning_switch.hpp"

namespace tdswitch::app {

struct SwitchScales {
  double mu_range, sigma_max, threshold;
  learning_switch::TdCalibration td{};
  double success_level = 0;  // success-threshold: the calibrated greedy success minus the margin
};

// The switch's scales from greedy episodes of the LLP in the nominal environment: the HLP's input
// ranges and the reward scales a and d (set in `params`), each a configured multiple of the median
// TD std seen. (The threshold baseline keeps its absolute switch.threshold.) The same episodes give
// the change detectors' TdCalibration, from the statistic each switch unit sees (with scope team,
// the team-combined one); with switch.calibrate=false they are played for the detectors only.
// Writes summary.json's "calibration".
SwitchScales switch_scales(const ExperimentContext& x, std::vector<controllers::LlpAgent>& agents,
                           learning_switch::SwitchParams& params, RunSummary& summary);

// The switch port for switch.mode, one policy per switch unit; `learned` receives the learned
// switches `hlps` (to be saved).
InProcessSwitches make_switches(const ExperimentContext& x, const std::string& mode,
                                std::vector<std::unique_ptr<learning_switch::LearningSwitch>> hlps,
                                const learning_switch::SwitchParams& params, const SwitchScales& scales,
                                std::vector<learning_switch::LearningSwitch*>& learned);

}  // namespace tdswitch::app
