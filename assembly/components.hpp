#pragma once
// Building the components of a run from its configuration and policy files: the LLP agents, the
// learning switches and their files. Shared by the in-process experiments and the deployed nodes
// (plant, controller, switch processes), so that both build exactly the same components from the
// same seed and files: what makes a lockstep DDS run equal to an in-process one.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "controllers/llp_agent.hpp"
#include "facl/policy_file.hpp"
#include "switch/change_detectors.hpp"
#include "switch/learning_switch.hpp"
#include "switch/team.hpp"

namespace tdswitch::assembly {

learning_switch::SwitchParams switch_params_from(const Config& c);
// The change detectors' keys (switch.detector_span, switch.scaled_threshold, switch.cusum_*, ...).
learning_switch::DetectorParams detector_params_from(const Config& c);
std::vector<facl::FuzzyPartition> switch_inputs_from(const Config& c, double mu_range, double sigma_max);

// One LLP per agent, seeded from the run seed and the agent's name ("llp/<name>").
std::vector<controllers::LlpAgent> make_agents(const GameSetup& setup, const std::vector<std::string>& names,
                                               std::uint64_t seed);
// Loads every agent's actor and critic from an LLP file of `kind`; throws PolicyFileError.
void load_llp(std::vector<controllers::LlpAgent>& agents, const std::vector<std::string>& names,
              const std::filesystem::path& path, const std::string& kind);
facl::PolicyFile llp_file(const std::vector<controllers::LlpAgent>& agents, const std::vector<std::string>& names,
                          const std::string& kind);

// The switch units: the agents' names, or {"team"} with switch.scope=team.
std::vector<std::string> switch_units(const Config& c, const std::vector<std::string>& agents);
learning_switch::TeamCombine team_combine_from(const Config& c);
facl::PolicyFile hlp_file(const std::vector<learning_switch::LearningSwitch*>& switches,
                          const std::vector<std::string>& units, const learning_switch::SwitchParams& params,
                          const std::string& kind);
// One switch per unit from an HLP file (which carries its input ranges and reward scales a, d,
// written into `params`), seeded "hlp/<unit>".
std::vector<std::unique_ptr<learning_switch::LearningSwitch>> load_hlp(const std::filesystem::path& path,
                                                                       const std::vector<std::string>& units,
                                                                       learning_switch::SwitchParams& params,
                                                                       std::uint64_t seed, bool training,
                                                                       const std::string& kind);

}  // namespace tdswitch::assembly
