#include "experiments/experiment_switches.hpp"

#include "assembly/components.hpp"
#include "experiments/calibration.hpp"
#include "switch/baseline_switches.hpp"
#include "switch/change_detectors.hpp"

namespace tdswitch::app {

using learning_switch::LearningSwitch;
using learning_switch::SwitchParams;

SwitchScales switch_scales(const ExperimentContext& x, std::vector<controllers::LlpAgent>& agents, SwitchParams& params,
                           RunSummary& summary) {
  const auto& sw = x.settings.switch_;
  SwitchScales scales{sw.mu_range, sw.sigma_max, sw.threshold};
  const bool detector = sw.mode == SwitchMode::kDetector || sw.mode == SwitchMode::kSuccessThreshold;
  if (!sw.calibration.calibrate && !detector) return scales;
  const LlpCalibration cal = calibrate_llp(x.setup, agents, x.config);
  scales.td = cal.off;
  scales.success_level = cal.greedy_success - sw.success_margin;
  summary.sections["calibration"] = calibration_json(cal);
  if (!sw.calibration.calibrate) return scales;  // the detectors' calibration only
  const double median = cal.median_td_std;
  params.a = sw.calibration.a * median;
  params.d = sw.calibration.d * median;
  params.scale_off = cal.off;
  params.scale_on = cal.on;
  params.normal_failure = 1.0 - cal.greedy_success;
  scales.mu_range = sw.calibration.mu_range * median;
  scales.sigma_max = sw.calibration.sigma_range * median;
  summary.sections["calibration"].update({{"a", params.a}, {"d", params.d}, {"mu_range", scales.mu_range},
                                 {"sigma_max", scales.sigma_max}});
  return scales;
}

// The switch port for switch.mode; `learned` receives the learned switches (to be saved).
InProcessSwitches make_switches(const ExperimentContext& x, const std::string& mode,
                                std::vector<std::unique_ptr<LearningSwitch>> hlps, const SwitchParams& params,
                                const SwitchScales& scales, std::vector<LearningSwitch*>& learned) {
  const auto units = switch_units(x.config, x.names);
  std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> policies;
  for (size_t u = 0; u < units.size(); ++u) {
    if (mode == "learned") {
      learned.push_back(hlps[u].get());
      policies.push_back(std::move(hlps[u]));
    } else if (mode == "threshold") {
      policies.push_back(std::make_unique<learning_switch::ThresholdSwitch>(scales.threshold, params));
    } else if (mode == "oracle") {
      policies.push_back(std::make_unique<learning_switch::OracleSwitch>(x.settings.switch_.oracle_span, params));
    } else if (mode == "success-threshold") {
      policies.push_back(std::make_unique<learning_switch::SuccessThresholdSwitch>(
          scales.success_level, x.settings.switch_.success_window, params));
    } else if (learning_switch::is_detector_mode(mode)) {
      policies.push_back(learning_switch::make_detector_switch(mode, scales.td, detector_params_from(x.config), params));
    } else {
      policies.push_back(std::make_unique<learning_switch::FixedSwitch>(mode == "on", params));
    }
  }
  return InProcessSwitches(std::move(policies), x.agent_count(), team_combine_from(x.config));
}

}  // namespace tdswitch::app
