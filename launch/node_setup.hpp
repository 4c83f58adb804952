#pragma once
// What a deployed node builds from the run's config, besides the components of assembly/components:
// the checks of its --agent, the game's period. Written once for tdswitch-plant, -controller and -switch.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"

namespace tdswitch::launch {

// Throws std::invalid_argument naming the game's agents when `agent` is not one of them.
void require_agent(const assembly::GameSetup& setup, const std::string& agent);
// Throws std::invalid_argument naming the run's switch units when `unit` is not one of them.
void require_switch_unit(const assembly::Config& config, const std::vector<std::string>& agents, const std::string& unit);

// The game's step period (<game>.dt): the plant's tick in real time, the topics' deadline.
std::chrono::nanoseconds game_period(const assembly::GameSetup& setup, const assembly::Config& config);

}  // namespace tdswitch::launch
