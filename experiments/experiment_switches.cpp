#include "experiments/experiment_switches.hpp"

#include "assembly/components.hpp"
#include "assembly/config.hpp"
#include "assembly/parameters.hpp"

namespace tdswitch::experiments {

using assembly::Config;
using assembly::ExperimentSettings;
using assembly::GameSetup;
using assembly::experiment_settings;
using assembly::parse_experiment;
using assembly::read_parameters;

using learning_switch::LearningSwitch;
using learning_switch::SwitchMode;
using learning_switch::SwitchParams;

SwitchScales switch_scales(const Config& config, const ExperimentSettings& settings,
                           const std::optional<LlpCalibration>& calibration, SwitchParams& params,
                           nlohmann::json& summary) {
  const auto& sw = settings.switch_;
  SwitchScales scales{sw.mu_range, sw.sigma_max, {}};
  scales.inputs.threshold = sw.threshold;
  scales.inputs.detector = assembly::detector_params_from(config);
  scales.inputs.success_window = sw.success_window;
  scales.inputs.oracle_span = sw.oracle_span;
  summary = nullptr;
  if (calibration) {
    const LlpCalibration& cal = *calibration;
    scales.inputs.td = cal.off;
    scales.inputs.success_level = cal.greedy_success - sw.success_margin;
    summary = calibration_json(cal);
    if (sw.calibration.calibrate) {
      const double median = cal.median_td_std;
      params.a = sw.calibration.a * median;
      params.d = sw.calibration.d * median;
      params.scale_off = cal.off;
      params.scale_on = cal.on;
      params.normal_failure = 1.0 - cal.greedy_success;
      scales.mu_range = sw.calibration.mu_range * median;
      scales.sigma_max = sw.calibration.sigma_range * median;
      summary.update({{"a", params.a}, {"d", params.d}, {"mu_range", scales.mu_range}, {"sigma_max", scales.sigma_max}});
    }
  }
  scales.inputs.params = params;
  return scales;
}

bool switch_calibrates_on_llp(const Config& config) {
  const ExperimentSettings settings = experiment_settings(config, parse_experiment(config.game() + "-deploy"));
  const auto& info = learning_switch::switch_mode_info(settings.switch_.mode);
  return info.needs_calibration;
}

void require_switch_policy_files(const Config& config, const std::string& hlp, const std::string& llp) {
  const SwitchMode mode = read_parameters(config).experiment.switch_.mode;
  const std::string name(learning_switch::switch_mode_name(mode));
  if (learning_switch::switch_mode_info(mode).needs_hlp && hlp.empty())
    throw std::invalid_argument("switch.mode=" + name + " needs --hlp (a trained HLP file)");
  if (switch_calibrates_on_llp(config) && llp.empty())
    throw std::invalid_argument("switch.mode=" + name + " calibrates on the LLP: it needs --llp (the pretrained LLP file)");
}

RunSwitches deployed_switches(const GameSetup& setup, const Config& config, const std::vector<std::string>& units,
                              const std::vector<controllers::LlpAgent>& llp, const std::optional<std::filesystem::path>& hlp,
                              std::uint64_t seed) {
  const ExperimentSettings settings = experiment_settings(config, parse_experiment(config.game() + "-deploy"));
  const SwitchMode mode = settings.switch_.mode;
  const auto& info = learning_switch::switch_mode_info(mode);
  RunSwitches out;
  out.params = assembly::switch_params_from(config);
  std::vector<std::unique_ptr<LearningSwitch>> hlps;
  SwitchScales scales;
  if (info.needs_hlp) {
    if (!hlp) throw std::invalid_argument("switch.mode=learned needs --hlp (a trained HLP file)");
    hlps = assembly::load_hlp(*hlp, units, out.params, seed, false, setup.hlp_kind());
    scales.inputs.params = out.params;
  } else {
    std::optional<LlpCalibration> cal;
    if (info.needs_calibration) cal = calibrate_llp(setup, llp, config);
    scales = switch_scales(config, settings, cal, out.params, out.calibration);
  }
  for (size_t u = 0; u < units.size(); ++u) {
    if (info.needs_hlp) out.learned.push_back(hlps[u].get());
    out.policies.push_back(learning_switch::make_switch_policy(mode, scales.inputs, info.needs_hlp ? std::move(hlps[u]) : nullptr));
  }
  return out;
}

RunSwitches training_switches(const Config& config, std::vector<std::unique_ptr<LearningSwitch>> hlps,
                              const SwitchParams& params, const SwitchScales& scales, size_t units) {
  const SwitchMode mode = read_parameters(config).experiment.switch_.mode;
  const bool learned = learning_switch::switch_mode_info(mode).needs_hlp;
  RunSwitches out;
  out.params = params;
  learning_switch::SwitchInputs inputs = scales.inputs;
  inputs.params = params;
  for (size_t u = 0; u < units; ++u) {
    if (learned) out.learned.push_back(hlps[u].get());
    out.policies.push_back(learning_switch::make_switch_policy(mode, inputs, learned ? std::move(hlps[u]) : nullptr));
  }
  return out;
}

}  // namespace tdswitch::experiments
