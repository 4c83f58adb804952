#pragma once
// What a deployed node builds from the run's config, besides the components of assembly/components:
// the checks of its --agent, the game's period, the switch policy of switch.mode. Written once for
// tdswitch-plant, -controller and -switch.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "switch/learning_switch.hpp"
#include "switch/switch_policy.hpp"

namespace tdswitch::app {

// Throws std::invalid_argument naming the game's agents when `agent` is not one of them.
void require_agent(const GameSetup& setup, const std::string& agent);
// Throws std::invalid_argument naming the run's switch units when `unit` is not one of them.
void require_switch_unit(const Config& config, const std::vector<std::string>& agents, const std::string& unit);

// The game's step period (<game>.dt): the plant's tick in real time, the topics' deadline.
std::chrono::nanoseconds game_period(const GameSetup& setup, const Config& config);

struct SwitchPolicyFor {
  std::unique_ptr<learning_switch::SwitchPolicy> policy;
  learning_switch::LearningSwitch* learned = nullptr;  // the policy, when switch.mode=learned
  learning_switch::SwitchParams params;  // with a learned one, as its HLP file set them
};

// switch.mode's policy for `unit`: "learned" loads `hlp` (rng stream "hlp/<unit>"; required),
// "threshold" a ThresholdSwitch at switch.threshold, "on"/"off" a FixedSwitch.
SwitchPolicyFor make_switch_policy(const Config& config, const GameSetup& setup, const std::string& unit,
                                   const std::string& hlp);

}  // namespace tdswitch::app
