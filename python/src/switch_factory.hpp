#pragma once
// The switches of a deployed run for switch.mode, built by the mode table's factory
// (switch/switch_modes: make_switch_policy) from the scales experiments/ computes
// (experiments::switch_scales), as `tdswitch run <game>-deploy` builds them; the LLP's calibration is given
// (tdswitch.calibrate) where the mode needs one.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "binding.hpp"
#include "experiments/calibration.hpp"
#include "switch/switch_policy.hpp"
#include "switch/team.hpp"

namespace tdswitch::python {

struct BuiltSwitches {
  std::vector<std::string> units;  // the agents' names, or {"team"}
  std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> policies;  // one per unit
  learning_switch::TeamCombine combine = learning_switch::TeamCombine::kMean;
};

// Whether switch.mode needs the LLP's calibration (experiments::calibrate_llp) in this configuration.
bool needs_calibration(const assembly::Config& config);
// Throws ValueError when the mode needs a file or a calibration that is not given.
BuiltSwitches build_switches(const assembly::Config& config, const assembly::GameSetup& setup, std::uint64_t seed,
                             const std::optional<std::string>& hlp,
                             const std::optional<experiments::LlpCalibration>& calibration);

}  // namespace tdswitch::python
