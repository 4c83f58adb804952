#include "launch/node_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "assembly/parameters.hpp"
#include "assembly/components.hpp"

namespace tdswitch::launch {

using assembly::Config;
using assembly::GameSetup;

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
  const auto units = assembly::switch_units(config, agents);
  if (std::find(units.begin(), units.end(), unit) == units.end())
    throw std::invalid_argument("--agent " + unit + ": not a switch unit of this run (" + joined(units) + ")");
}

std::chrono::nanoseconds game_period(const GameSetup& setup, const Config& config) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(config.real(setup.name + ".dt") * 1e9));
}

}  // namespace tdswitch::launch
