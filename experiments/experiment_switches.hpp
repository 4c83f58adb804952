#pragma once
// The switches of a run, built by the one factory of switch/switch_modes: the scales they read the
// LLP's statistics in (calibrated on the LLP, docs/design.md 4.5), and the policies of switch.mode
// for a run's switch units, in process or in a deployed switch node (the same function, so that a
// node decides as its in-process twin does).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly/game_setup.hpp"
#include "assembly/settings.hpp"
#include "controllers/llp_agent.hpp"
#include "experiments/calibration.hpp"
#include "switch/learning_switch.hpp"
#include "switch/switch_modes.hpp"

namespace tdswitch::experiments {

struct SwitchScales {
  double mu_range = 0, sigma_max = 0;  // the HLP's input ranges
  learning_switch::SwitchInputs inputs;  // what switch.mode's policies are built from
};

// The scales from the configuration and, when given, the LLP's calibration: the detectors'
// TdCalibration and the success-threshold's level; with switch.calibrate, also the HLP's input
// ranges and the reward's a, d, scales and normal failure (in `params`), each a configured multiple
// of the median TD std seen. (The threshold baseline keeps its absolute switch.threshold.)
// `summary`: summary.json's "calibration" when calibrated, else null.
SwitchScales switch_scales(const assembly::Config& config, const assembly::ExperimentSettings& settings,
                           const std::optional<LlpCalibration>& calibration, learning_switch::SwitchParams& params,
                           nlohmann::json& summary);

// The switches of a deployment for `units`: switch.mode's policies, built from an HLP file (`hlp`,
// learned mode) or the scales; calibrated on `llp` (the LLP the run deploys) when the mode needs it
// or a scaled switch reads the statistics in its units.
struct RunSwitches {
  std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> policies;  // per unit
  std::vector<learning_switch::LearningSwitch*> learned;  // learned mode: the policies, to be saved
  learning_switch::SwitchParams params;  // as the switches report their reward (and save their HLP)
  nlohmann::json calibration;  // summary.json's "calibration"; null when not calibrated
};
RunSwitches deployed_switches(const assembly::GameSetup& setup, const assembly::Config& config,
                              const std::vector<std::string>& units, const std::vector<controllers::LlpAgent>& llp,
                              const std::optional<std::filesystem::path>& hlp, std::uint64_t seed);

// Whether a deployment's switches calibrate on the LLP (deployed_switches uses `llp`): the modes
// that need the calibration, and a learned switch that reads scaled statistics.
bool switch_calibrates_on_llp(const assembly::Config& config);
// What a deployed switch node would refuse for want of a file: switch.mode=learned without `hlp`,
// a calibrated mode without `llp` (empty: not given). Throws std::invalid_argument.
void require_switch_policy_files(const assembly::Config& config, const std::string& hlp, const std::string& llp);

// Switch training's switches: `hlps` (fresh, learning) when switch.mode=learned, else the mode's.
RunSwitches training_switches(const assembly::Config& config,
                              std::vector<std::unique_ptr<learning_switch::LearningSwitch>> hlps,
                              const learning_switch::SwitchParams& params, const SwitchScales& scales, size_t units);

}  // namespace tdswitch::experiments
