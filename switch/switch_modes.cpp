#include "switch/switch_modes.hpp"

#include <array>
#include <stdexcept>

#include "switch/baseline_switches.hpp"

namespace tdswitch::learning_switch {
namespace {

using M = SwitchMode;
constexpr std::array<SwitchModeInfo, 10> kModes{{
    //  mode                  name                 hlp    calib  sched  detector
    {M::kLearned, "learned", true, false, false, false},
    {M::kOff, "off", false, false, false, false},
    {M::kOn, "on", false, false, false, false},
    {M::kThreshold, "threshold", false, false, false, false},
    {M::kOracle, "oracle", false, false, true, false},
    {M::kScaledThreshold, "scaled-threshold", false, true, false, true},
    {M::kCusum, "cusum", false, true, false, true},
    {M::kPageHinkley, "page-hinkley", false, true, false, true},
    {M::kAdwin, "adwin", false, true, false, true},
    {M::kSuccessThreshold, "success-threshold", false, true, false, false},
}};

std::unique_ptr<SwitchPolicy> detector_switch(SwitchMode mode, const SwitchInputs& in) {
  const TdCalibration& c = in.td;
  const DetectorParams& p = in.detector;
  std::unique_ptr<DriftDetector> d;
  double offset = 0.0, scale = 1.0;  // raw sigma_e
  switch (mode) {
    case M::kScaledThreshold: d = std::make_unique<ScaledThresholdDetector>(p.scaled_threshold, c.std_median, p.filter); break;
    case M::kCusum:
    case M::kPageHinkley:
      offset = c.std_median;
      scale = c.std_spread;
      if (mode == M::kCusum) d = std::make_unique<CusumDetector>(p.cusum_k, p.cusum_h);
      else d = std::make_unique<PageHinkleyDetector>(p.ph_delta, p.ph_lambda);
      break;
    case M::kAdwin:
      d = std::make_unique<AdwinDetector>(p.adwin_delta);
      if (p.adwin_scaled) scale = c.std_median;
      break;
    default: throw std::invalid_argument("not a detector mode: " + std::string(switch_mode_name(mode)));
  }
  return std::make_unique<DetectorSwitch>(std::move(d), offset, scale, p.span, in.params);
}

}  // namespace

std::span<const SwitchModeInfo> switch_modes() { return kModes; }

const SwitchModeInfo& switch_mode_info(SwitchMode mode) {
  for (const auto& m : kModes)
    if (m.mode == mode) return m;
  throw std::invalid_argument("not a switch mode: " + std::to_string(static_cast<int>(mode)));
}

std::string_view switch_mode_name(SwitchMode mode) { return switch_mode_info(mode).name; }

std::optional<SwitchMode> find_switch_mode(std::string_view name) {
  for (const auto& m : kModes)
    if (m.name == name) return m.mode;
  return std::nullopt;
}

bool is_learned_mode(std::string_view name) { return find_switch_mode(name) == M::kLearned; }

std::string switch_mode_list() {
  std::string all;
  for (const auto& m : kModes) all += (all.empty() ? "" : ", ") + std::string(m.name);
  return all;
}

SwitchMode parse_switch_mode(std::string_view name) {
  if (const auto mode = find_switch_mode(name)) return *mode;
  throw std::invalid_argument("switch.mode=" + std::string(name) + ": not a switch mode (" + switch_mode_list() + ")");
}

std::unique_ptr<SwitchPolicy> make_switch_policy(SwitchMode mode, const SwitchInputs& in,
                                                 std::unique_ptr<LearningSwitch> hlp) {
  const SwitchModeInfo& info = switch_mode_info(mode);
  if (info.needs_hlp && !hlp) throw std::invalid_argument("switch.mode=" + std::string(info.name) + " needs a trained HLP");
  if (!info.needs_hlp && hlp)
    throw std::invalid_argument("switch.mode=" + std::string(info.name) + " is not the learned switch; no HLP is used");
  if (info.detector) return detector_switch(mode, in);
  switch (mode) {
    case M::kLearned: return hlp;
    case M::kOff:
    case M::kOn: return std::make_unique<FixedSwitch>(mode == M::kOn, in.params);
    case M::kThreshold: return std::make_unique<ThresholdSwitch>(in.threshold, in.params);
    case M::kSuccessThreshold:
      return std::make_unique<SuccessThresholdSwitch>(in.success_level, in.success_window, in.params);
    case M::kOracle: return std::make_unique<OracleSwitch>(in.params);
    default: break;
  }
  throw std::invalid_argument("switch.mode=" + std::string(info.name) + ": no factory");  // unreachable
}

}  // namespace tdswitch::learning_switch
