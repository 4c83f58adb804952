#pragma once
// Every configured value, typed, and the one description of the keys that fill them
// (parameters.cpp): config_schema() is that description visited by a SchemaBuilder, and
// read_parameters() the same description visited by a ConfigReader.
//
// The description lives here, in assembly/, and not next to the parameter structs of plant/,
// controllers/ and switch/: those floors know nothing of the configuration, their member
// initializers are the components' defaults outside a run (which differ from the run's defaults,
// and the run's differ per game), and one key group fills several structs (switch.* feeds the
// switch, its change detectors and the experiments' settings) in the schema's order.
#include <cstdint>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/settings.hpp"
#include "controllers/llp_agent.hpp"
#include "plant/hallway.hpp"
#include "plant/territory.hpp"
#include "switch/change_detectors.hpp"
#include "switch/learning_switch.hpp"
#include "switch/team.hpp"

namespace tdswitch::assembly {

enum class SwitchScope { kAgent, kTeam };
// Where the LLP's span review falls back to the deployed weights (llp.review_fallback_in).
enum class FallbackPhases { kNone, kDeployment, kTrainingAndDeployment };

// The parameter structs as the keys fill them, and beside each the values that are no field of
// one (a horizon in seconds becomes max_steps, masses become the nominal environment, ...).
struct Parameters {
  // seed, env.change_every, pretrain.*, switch_train.*, auto.*, and of switch.*: mode, the
  // uncalibrated ranges, threshold, success_*, oracle_span and calibration. experiment_settings()
  // sets the rest from other keys: episodes (the experiment's) and territory_steer_max.
  ExperimentSettings experiment;
  struct {
    int pretrain = 0, switch_train = 0, deploy = 0;
  } episodes;
  struct {
    plant::HallwayParams game;  // all but max_steps (from horizon / dt)
    double horizon = 0, mass = 0, friction = 0;
    int mfs = 0;
    double velocity_min = 0, velocity_max = 0, partner_range = 0;
  } hallway;
  struct {
    controllers::LlpParams params;  // all but the action range (the game's)
    double deploy_sigma = 0;
    FallbackPhases review_fallback_in = FallbackPhases::kDeployment;  // fills params.review.fallback per phase
  } llp;
  struct {
    plant::TerritoryParams game;  // all but max_steps and nominal_speed
    double horizon = 0;
    double v_invader = 0, v_defender = 0, l_invader = 0, l_defender = 0;
    int mfs = 0;
  } territory;
  struct {
    std::string schedule;
    double mass_min = 0, mass_max = 0, friction_min = 0, friction_max = 0;
    double speed_min = 0, speed_max = 0, l_min = 0, l_max = 0;
    std::uint64_t seed = 0;
  } env;
  struct {
    // All but the weight clip, which switch_params_from() derives, and what an HLP file or the
    // calibration brings.
    learning_switch::SwitchParams params;
    learning_switch::DetectorParams detectors;  // all but filter (switch.filter, in params)
    SwitchScope scope = SwitchScope::kAgent;
    learning_switch::TeamCombine team_combine = learning_switch::TeamCombine::kMean;
    int mfs = 0;
    double change_range = 0, weight_clip = 0;
    int calibration_episodes = 0;
  } switch_;
  struct {
    bool deadline_qos = false;
    std::string plant_delivery;
  } deploy;
};

// The keys in the order `tdswitch config` lists them; throws std::logic_error for a broken description.
std::vector<KeySpec> parameter_schema();
Parameters read_parameters(const Config& config);

}  // namespace tdswitch::assembly
