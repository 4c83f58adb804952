#include "switch_factory.hpp"

#include <nlohmann/json.hpp>

#include "assembly/components.hpp"
#include "experiments/experiment_switches.hpp"
#include "switch/learning_switch.hpp"
#include "switch/switch_modes.hpp"

namespace tdswitch::python {
namespace {

using learning_switch::SwitchParams;

const app::LlpCalibration& need(const std::optional<app::LlpCalibration>& c, std::string_view mode) {
  if (!c)
    throw py::value_error("switch.mode=" + std::string(mode) +
                          " needs the LLP's calibration: pass calibration=tdswitch.calibrate(llp)");
  return *c;
}

}  // namespace

bool needs_calibration(const app::Config& config) { return app::switch_calibrates_on_llp(config); }

// As experiments' deployed_switches, from a calibration given by the caller; every policy from the
// mode table's factory.
BuiltSwitches build_switches(const app::Config& config, const app::GameSetup& setup, std::uint64_t seed,
                             const std::optional<std::string>& hlp, const std::optional<app::LlpCalibration>& calibration) {
  const auto settings = deploy_settings(config);
  const auto& info = learning_switch::switch_mode_info(settings.switch_.mode);
  BuiltSwitches out;
  out.units = app::switch_units(config, setup.game->agent_names());
  out.combine = app::team_combine_from(config);
  SwitchParams params = app::switch_params_from(config);
  std::vector<std::unique_ptr<learning_switch::LearningSwitch>> hlps;
  app::SwitchScales scales;
  if (info.needs_hlp) {
    if (!hlp) throw py::value_error("switch.mode=" + std::string(info.name) + " needs an HLP file: pass hlp=PATH");
    hlps = app::load_hlp(*hlp, out.units, params, seed, false, setup.hlp_kind());
    if (settings.switch_.scaled) {
      const auto& cal = need(calibration, info.name);
      for (auto& h : hlps) h->set_calibration(params.a, params.d, cal.off, cal.on);
      params.scale_off = cal.off;
      params.scale_on = cal.on;
    }
    scales.inputs.params = params;
  } else {
    if (info.needs_calibration) need(calibration, info.name);
    nlohmann::json summary;  // the in-process run's summary.json section; not kept here
    scales = app::switch_scales(config, settings, info.needs_calibration ? calibration : std::nullopt, params, summary);
  }
  for (size_t u = 0; u < out.units.size(); ++u)
    out.policies.push_back(
        learning_switch::make_switch_policy(info.mode, scales.inputs, info.needs_hlp ? std::move(hlps[u]) : nullptr));
  return out;
}

}  // namespace tdswitch::python
