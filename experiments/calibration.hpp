#pragma once
// What the TD statistics of a pretrained LLP look like in the environment it was trained for
// (docs/design.md 4.5): the median per-episode TD std, which scales reward (18) and the
// HLP's level inputs, and the robust centre and spread of the statistics a switch unit sees, with
// learning off and with learning on, which make the change detectors independent of the LLP's TD
// scale (and travel with the HLP, learning_switch::TdCalibration).
//
// It is a function of the LLP and the configuration alone: the episodes are played on copies of
// the agents (neither their weights nor their random streams move), from a fixed stream. So a
// switch trained with one LLP and deployed with another (or in another process) sees the same
// calibration of the LLP it actually runs with.
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "controllers/llp_agent.hpp"
#include "switch/learning_switch.hpp"

namespace tdswitch::experiments {

struct LlpCalibration {
  int episodes = 0;
  double median_td_std = 0.0;  // over every agent's episodes, learning off
  learning_switch::TdCalibration off, on;  // of what each switch unit sees (switch.scope, switch.team_combine)
  double greedy_success = 0.0;  // the share of greedy episodes each switch unit saw succeed (team: every agent)
};

// Plays switch.calibration_episodes episodes greedily and as many learning, in setup.nominal.
// Throws RunError when the median TD std is 0 (nothing to scale by).
LlpCalibration calibrate_llp(const assembly::GameSetup& setup, const std::vector<controllers::LlpAgent>& agents,
                             const assembly::Config& config);

// The calibration as summary.json's "calibration" section shows it.
nlohmann::json calibration_json(const LlpCalibration& cal);

}  // namespace tdswitch::experiments
