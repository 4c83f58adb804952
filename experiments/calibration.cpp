#include "experiments/calibration.hpp"

#include <algorithm>
#include <cmath>

#include "assembly/parameters.hpp"
#include "assembly/components.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/run_output.hpp"
#include "facl/random.hpp"
#include "plant/episode_driver.hpp"
#include "switch/change_detectors.hpp"
#include "switch/team.hpp"

namespace tdswitch::experiments {

using assembly::Config;
using assembly::GameSetup;

namespace {

// The calibration's own seed: it must not depend on the run seed (see the header).
constexpr std::uint64_t kCalibrationSeed = 0x7d5c;


// Plays `agents` (the calibration's own copies: learning moves them); appends every agent's TD std
// to `stds` and each switch unit's view of the statistics to `seen`.
void play(const GameSetup& setup, std::vector<controllers::LlpAgent>& agents, bool learning, int episodes,
          const Config& config, std::vector<double>& stds, std::vector<facl::TdSummary>& seen,
          std::vector<std::uint8_t>& success) {
  const auto names = setup.game->agent_names();
  const int n = static_cast<int>(names.size());
  InProcessAgents port(agents, setup.game->observation_size());
  InProcessSwitches fixed = fixed_switches(n, learning, assembly::switch_params_from(config));
  const auto schedule = plant::EnvironmentSchedule::fixed(setup.nominal, {});
  plant::EpisodeDriver driver(*setup.game, schedule, port, fixed,
                              facl::stream_seed(kCalibrationSeed, learning ? "calibration/on" : "calibration/off"));
  const bool team = assembly::switch_units(config, names).size() == 1 && n > 1;
  const auto combine = assembly::team_combine_from(config);
  std::vector<facl::TdSummary> td;
  for (int e = 0; e < episodes; ++e) {
    td.clear();
    bool all = true;
    for (const auto& r : driver.play_episode()) {
      stds.push_back(r.td.std);
      td.push_back(r.td);
      all = all && r.success;
      if (!team) success.push_back(r.success ? 1 : 0);
    }
    if (team) {
      seen.push_back(learning_switch::combine_td(td, combine));
      success.push_back(all ? 1 : 0);
    } else {
      seen.insert(seen.end(), td.begin(), td.end());
    }
  }
}

}  // namespace

LlpCalibration calibrate_llp(const GameSetup& setup, const std::vector<controllers::LlpAgent>& agents,
                             const Config& config) {
  LlpCalibration c;
  c.episodes = assembly::read_parameters(config).switch_.calibration_episodes;
  // Fresh agents with the LLP's weights and random streams of the calibration's own seed.
  auto copies = assembly::make_agents(setup, setup.game->agent_names(), kCalibrationSeed);
  for (size_t a = 0; a < copies.size(); ++a) {
    copies[a].policy().actor() = agents[a].policy().actor();
    copies[a].policy().critic() = agents[a].policy().critic();
  }
  std::vector<double> stds, ignored;
  std::vector<facl::TdSummary> seen;
  std::vector<std::uint8_t> success, ignored_success;
  play(setup, copies, false, c.episodes, config, stds, seen, success);
  c.greedy_success = static_cast<double>(std::count(success.begin(), success.end(), 1)) /
                     static_cast<double>(std::max<std::size_t>(1, success.size()));
  c.median_td_std = learning_switch::median_of(stds);
  if (!(c.median_td_std > 0)) throw RunError("switch calibration: the median TD std is 0; cannot scale the switch");
  c.off = learning_switch::calibrate_td(seen);
  seen.clear();
  play(setup, copies, true, c.episodes, config, ignored, seen, ignored_success);
  c.on = learning_switch::calibrate_td(seen);
  return c;
}

nlohmann::json calibration_json(const LlpCalibration& cal) {
  nlohmann::json j{{"episodes", cal.episodes}, {"median_td_std", cal.median_td_std}, {"greedy_success", cal.greedy_success}};
  for (const auto& [mode, t] : {std::pair{"off", &cal.off}, std::pair{"on", &cal.on}})
    j["td_scale_" + std::string(mode)] = {{"mean_median", t->mean_median}, {"mean_spread", t->mean_spread},
                                          {"std_median", t->std_median}, {"std_spread", t->std_spread}};
  return j;
}

}  // namespace tdswitch::experiments
