#include "switch_factory.hpp"

#include "assembly/components.hpp"
#include "switch/baseline_switches.hpp"
#include "switch/change_detectors.hpp"
#include "switch/learning_switch.hpp"

namespace tdswitch::python {
namespace {

using learning_switch::SwitchParams;

bool detector_like(const std::string& mode) { return learning_switch::is_detector_mode(mode) || mode == "success-threshold"; }

const app::LlpCalibration& need(const std::optional<app::LlpCalibration>& c, const std::string& mode) {
  if (!c) throw py::value_error("switch.mode=" + mode + " needs the LLP's calibration: pass calibration=tdswitch.calibrate(llp)");
  return *c;
}

}  // namespace

bool needs_calibration(const app::Config& config) {
  const std::string& mode = config.choice("switch.mode");
  return detector_like(mode);
}

BuiltSwitches build_switches(const app::Config& config, const app::GameSetup& setup, std::uint64_t seed,
                             const std::optional<std::string>& hlp, const std::optional<app::LlpCalibration>& calibration) {
  const auto settings = deploy_settings(config);
  const auto& sw = settings.switch_;
  const std::string& mode = config.choice("switch.mode");
  BuiltSwitches out;
  out.units = app::switch_units(config, setup.game->agent_names());
  out.combine = app::team_combine_from(config);
  SwitchParams params = app::switch_params_from(config);
  std::vector<std::unique_ptr<learning_switch::LearningSwitch>> hlps;
  if (mode == "learned") {
    if (!hlp) throw py::value_error("switch.mode=learned needs an HLP file: pass hlp=PATH");
    hlps = app::load_hlp(*hlp, out.units, params, seed, false, setup.hlp_kind());
  }
  learning_switch::TdCalibration td{};
  double success_level = 0;
  if (detector_like(mode)) {  // as experiments' switch_scales
    const auto& cal = need(calibration, mode);
    td = cal.off;
    success_level = cal.greedy_success - sw.success_margin;
    if (sw.calibration.calibrate) {
      params.a = sw.calibration.a * cal.median_td_std;
      params.d = sw.calibration.d * cal.median_td_std;
      params.scale_off = cal.off;
      params.scale_on = cal.on;
      params.normal_failure = 1.0 - cal.greedy_success;
    }
  }
  for (size_t u = 0; u < out.units.size(); ++u) {
    if (mode == "learned") out.policies.push_back(std::move(hlps[u]));
    else if (mode == "threshold") out.policies.push_back(std::make_unique<learning_switch::ThresholdSwitch>(sw.threshold, params));
    else if (mode == "oracle") out.policies.push_back(std::make_unique<learning_switch::OracleSwitch>(sw.oracle_span, params));
    else if (mode == "success-threshold")
      out.policies.push_back(std::make_unique<learning_switch::SuccessThresholdSwitch>(success_level, sw.success_window, params));
    else if (learning_switch::is_detector_mode(mode))
      out.policies.push_back(learning_switch::make_detector_switch(mode, td, app::detector_params_from(config), params));
    else out.policies.push_back(std::make_unique<learning_switch::FixedSwitch>(mode == "on", params));
  }
  return out;
}

}  // namespace tdswitch::python
