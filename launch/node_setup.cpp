#include "launch/node_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "assembly/parameters.hpp"
#include "assembly/components.hpp"
#include "switch/baseline_switches.hpp"

namespace tdswitch::app {

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

}  // namespace

void require_agent(const GameSetup& setup, const std::string& agent) {
  const auto& names = setup.game->agent_names();
  if (std::find(names.begin(), names.end(), agent) == names.end())
    throw std::invalid_argument("--agent " + agent + ": not an agent of the " + setup.name + " (" + joined(names) + ")");
}

void require_switch_unit(const Config& config, const std::vector<std::string>& agents, const std::string& unit) {
  const auto units = switch_units(config, agents);
  if (std::find(units.begin(), units.end(), unit) == units.end())
    throw std::invalid_argument("--agent " + unit + ": not a switch unit of this run (" + joined(units) + ")");
}

std::chrono::nanoseconds game_period(const GameSetup& setup, const Config& config) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(config.real(setup.name + ".dt") * 1e9));
}

SwitchPolicyFor make_switch_policy(const Config& config, const GameSetup& setup, const std::string& unit,
                                   const std::string& hlp) {
  SwitchPolicyFor out;
  out.params = switch_params_from(config);
  const std::string& mode = config.choice("switch.mode");
  if (mode == "learned") {
    if (hlp.empty()) throw std::invalid_argument("switch.mode=learned needs --hlp");
    auto hlps = load_hlp(hlp, {unit}, out.params, read_parameters(config).experiment.seed, false,
                         setup.hlp_kind());
    out.learned = hlps[0].get();
    out.policy = std::move(hlps[0]);
  } else if (mode == "threshold") {
    out.policy = std::make_unique<learning_switch::ThresholdSwitch>(read_parameters(config).experiment.switch_.threshold, out.params);
  } else if (mode == "on" || mode == "off") {
    out.policy = std::make_unique<learning_switch::FixedSwitch>(mode == "on", out.params);
  } else {  // the detectors and the oracle need the LLP's calibration or the schedule
    throw std::invalid_argument("switch.mode=" + mode + ": not supported deployed yet (in-process runs only)");
  }
  return out;
}

}  // namespace tdswitch::app
