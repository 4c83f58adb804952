#include "switch_factory.hpp"

#include "assembly/components.hpp"
#include "experiments/experiment_switches.hpp"
#include "switch/switch_modes.hpp"

namespace tdswitch::python {

bool needs_calibration(const assembly::Config& config) { return experiments::switch_calibrates_on_llp(config); }

// As experiments' deployed_switches, with the calibration given (tdswitch.calibrate) instead of made.
BuiltSwitches build_switches(const assembly::Config& config, const assembly::GameSetup& setup, std::uint64_t seed,
                             const std::optional<std::string>& hlp,
                             const std::optional<experiments::LlpCalibration>& calibration) {
  const auto settings = deploy_settings(config);
  const auto mode = settings.switch_.mode;
  const auto& info = learning_switch::switch_mode_info(mode);
  const std::string name(info.name);
  if (needs_calibration(config) && !calibration)
    throw py::value_error("switch.mode=" + name + " needs the LLP's calibration: pass calibration=tdswitch.calibrate(llp)");
  BuiltSwitches out;
  out.units = assembly::switch_units(config, setup.game->agent_names());
  out.combine = assembly::team_combine_from(config);
  learning_switch::SwitchParams params = assembly::switch_params_from(config);
  std::vector<std::unique_ptr<learning_switch::LearningSwitch>> hlps;
  experiments::SwitchScales scales;
  if (info.needs_hlp) {
    if (!hlp) throw py::value_error("switch.mode=" + name + " needs an HLP file: pass hlp=PATH");
    hlps = assembly::load_hlp(*hlp, out.units, params, seed, false, setup.hlp_kind());
    scales.inputs.params = params;
  } else {
    nlohmann::json summary;
    const auto given = info.needs_calibration ? calibration : std::nullopt;
    scales = experiments::switch_scales(config, settings, given, params, summary);
  }
  for (size_t u = 0; u < out.units.size(); ++u)
    out.policies.push_back(
        learning_switch::make_switch_policy(mode, scales.inputs, info.needs_hlp ? std::move(hlps[u]) : nullptr));
  return out;
}

}  // namespace tdswitch::python
