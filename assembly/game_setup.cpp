#include "assembly/game_setup.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "assembly/parameters.hpp"
#include "facl/random.hpp"
#include "plant/hallway.hpp"
#include "plant/territory.hpp"

namespace tdswitch::assembly {
namespace {

using plant::EnvChange;

void check_below(const std::string& low, double low_value, const std::string& high, double high_value) {
  if (low_value > high_value)
    throw ConfigError(fmt::format("config: {} ({}) exceeds {} ({})", low, low_value, high, high_value));
}

controllers::LlpParams llp_params(const Parameters& x, double action_max) {
  controllers::LlpParams p = x.llp.params;
  p.action_min = -action_max;
  p.action_max = action_max;
  return p;
}

// The horizon in steps; refused before it could overflow (or make one episode take days).
int episode_steps(double horizon, double dt, const std::string& game) {
  constexpr double kMaxSteps = 1e8;
  const double steps = std::round(horizon / dt);
  if (steps > kMaxSteps)
    throw ConfigError(fmt::format("config: keys '{0}.horizon' and '{0}.dt': {1} s at {2} s a step is {3:.0f} steps "
                                  "an episode; at most {4:.0f} are allowed", game, horizon, dt, steps, kMaxSteps));
  return static_cast<int>(steps);
}

GameSetup hallway(const Parameters& x) {
  const auto& h = x.hallway;
  const auto& env = x.env;
  plant::HallwayParams g = h.game;
  g.max_steps = episode_steps(h.horizon, g.dt, "hallway");
  if (g.start_max >= g.length)
    throw ConfigError(fmt::format("config: key 'hallway.start_max': value {} must be below hallway.length ({})",
                                  g.start_max, g.length));
  if (g.max_steps < 1) throw ConfigError("config: key 'hallway.horizon': shorter than one step of hallway.dt");
  check_below("env.mass_min", env.mass_min, "env.mass_max", env.mass_max);
  check_below("env.friction_min", env.friction_min, "env.friction_max", env.friction_max);

  GameSetup s;
  s.name = "hallway";
  s.game = std::make_unique<plant::HallwayGame>(g);
  const int k = h.mfs;
  s.llp_inputs = {facl::FuzzyPartition(0.0, g.length, k), facl::FuzzyPartition(h.velocity_min, h.velocity_max, k),
                  facl::FuzzyPartition(-h.partner_range, h.partner_range, k),
                  facl::FuzzyPartition(h.velocity_min, h.velocity_max, k)};
  s.llp = llp_params(x, g.force_max);
  s.nominal = plant::Environment({{"mass", h.mass}, {"friction", h.friction}});
  s.random_ranges = {{"mass", env.mass_min, env.mass_max}, {"friction", env.friction_min, env.friction_max}};
  s.deploy_schedule = "hard";
  s.cooperative = true;
  return s;
}

GameSetup territory(const Parameters& x) {
  const auto& t = x.territory;
  const auto& env = x.env;
  plant::TerritoryParams g = t.game;
  g.max_steps = episode_steps(t.horizon, g.dt, "territory");
  if (g.max_steps < 1) throw ConfigError("config: key 'territory.horizon': shorter than one step of territory.dt");
  // Three points pairwise min_separation apart must fit in the field.
  if (g.min_separation > 0.5 * g.field_size)
    throw ConfigError(fmt::format("config: key 'territory.min_separation': value {} leaves no room in a field of {}",
                                  g.min_separation, g.field_size));
  check_below("env.speed_min", env.speed_min, "env.speed_max", env.speed_max);
  check_below("env.l_min", env.l_min, "env.l_max", env.l_max);

  GameSetup s;
  s.name = "territory";
  try {
    s.game = std::make_unique<plant::TerritoryGame>(g);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  const int k = t.mfs;
  const double pi = std::numbers::pi;
  const double diagonal = g.field_size * std::numbers::sqrt2;
  s.llp_inputs = {facl::FuzzyPartition(-pi, pi, k), facl::FuzzyPartition(0.0, diagonal, k),
                  facl::FuzzyPartition(-pi, pi, k), facl::FuzzyPartition(0.0, diagonal, k)};
  s.llp = llp_params(x, g.steer_max);
  s.nominal = plant::Environment({{"v_invader", t.v_invader},
                                  {"v_defender", t.v_defender},
                                  {"l_invader", t.l_invader},
                                  {"l_defender", t.l_defender}});
  s.random_ranges = {{"v_invader", env.speed_min, env.speed_max}, {"v_defender", env.speed_min, env.speed_max},
                     {"l_invader", env.l_min, env.l_max}, {"l_defender", env.l_min, env.l_max}};
  s.deploy_schedule = "shifts";
  s.cooperative = false;
  return s;
}

}  // namespace

std::vector<std::string> GameSetup::env_names() const {
  std::vector<std::string> names;
  for (const auto& [k, v] : nominal.values()) names.push_back(k);
  return names;
}

namespace {

void apply_phase(const Parameters& x, GameSetup& s, LearningPhase phase) {
  if (phase == LearningPhase::kDeployment) {
    s.llp.sigma = x.llp.deploy_sigma;
  }
  s.llp.review.fallback = x.llp.review_fallback_in == FallbackPhases::kTrainingAndDeployment ||
                          (phase == LearningPhase::kDeployment && x.llp.review_fallback_in == FallbackPhases::kDeployment);
}

}  // namespace

GameSetup make_game_setup(const std::string& game, const Config& config, LearningPhase phase) {
  if (game != "hallway" && game != "territory") throw std::invalid_argument("unknown game '" + game + "'");
  const Parameters x = read_parameters(config);
  GameSetup s = game == "hallway" ? hallway(x) : territory(x);
  apply_phase(x, s, phase);
  return s;
}

GameSetup own_game_setup(OwnGame own, const Config& config, LearningPhase phase) {
  const int size = own.game->observation_size();
  if (static_cast<int>(own.observation_ranges.size()) != size)
    throw ConfigError(fmt::format("game '{}': {} observation ranges for observations of size {}", own.name,
                                  own.observation_ranges.size(), size));
  if (own.mfs < 2) throw ConfigError(fmt::format("game '{}': {} fuzzy sets per input; at least 2", own.name, own.mfs));
  if (!(own.action_max > 0.0) || !std::isfinite(own.action_max))
    throw ConfigError(fmt::format("game '{}': action bound {} must be positive and finite", own.name, own.action_max));
  GameSetup s;
  s.name = own.name;
  s.game = std::move(own.game);
  for (const auto& [lo, hi] : own.observation_ranges) {
    if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
      throw ConfigError(fmt::format("game '{}': observation range [{}, {}] is empty or not finite", s.name, lo, hi));
    s.llp_inputs.emplace_back(lo, hi, own.mfs);
  }
  const Parameters x = read_parameters(config);
  s.llp = llp_params(x, own.action_max);
  s.nominal = std::move(own.nominal);
  s.random_ranges = std::move(own.random_ranges);
  s.own_changes = std::move(own.deploy_changes);
  s.deploy_schedule = "own";
  s.cooperative = true;
  apply_phase(x, s, phase);
  return s;
}

plant::EnvironmentSchedule make_schedule(const GameSetup& setup, const Config& c,
                                         const std::string& experiment_default, int episodes, int change_every) {
  const Parameters x = read_parameters(c);
  std::string name = x.env.schedule;
  if (name == "default") name = experiment_default;
  const bool hallway_only = name == "fig6" || name == "hard";
  if ((hallway_only && setup.name != "hallway") || (name == "shifts" && setup.name != "territory"))
    throw ConfigError(fmt::format("config: key 'env.schedule': '{}' is a schedule of the {}, not of the {}", name,
                                  hallway_only ? "hallway" : "territory", setup.name));
  if (name == "fixed") return plant::EnvironmentSchedule::fixed(setup.nominal, {});
  if (name == "own") {
    if (setup.deploy_schedule != "own")
      throw ConfigError("config: key 'env.schedule': 'own' is the schedule of a game from outside, not of the " + setup.name);
    return plant::EnvironmentSchedule::fixed(setup.nominal, setup.own_changes);
  }
  // docs/design.md 5.2.
  if (name == "fig6")
    return plant::EnvironmentSchedule::fixed(
        setup.nominal, {EnvChange{501, {{"friction", 0.01}}}, EnvChange{1001, {{"mass", 0.5}, {"friction", 0.05}}},
                        EnvChange{1501, {{"mass", 1.4}}}});
  if (name == "hard")
    return plant::EnvironmentSchedule::fixed(
        setup.nominal, {EnvChange{501, {{"mass", 3.0}, {"friction", 0.5}}},
                        EnvChange{1001, {{"mass", 0.3}, {"friction", 0.4}}},
                        EnvChange{1501, {{"mass", 0.1}, {"friction", 0.01}}}});
  // Ours (docs/design.md 5.2): each change weakens or strengthens one side, the last two together.
  if (name == "shifts")
    return plant::EnvironmentSchedule::fixed(
        setup.nominal, {EnvChange{501, {{"v_defender", 0.7}}},
                        EnvChange{1001, {{"v_defender", 1.0}, {"l_invader", 0.4}}},
                        EnvChange{1501, {{"l_invader", 1.0}, {"v_invader", 1.3}}},
                        EnvChange{2001, {{"v_invader", 0.8}, {"l_defender", 0.4}}}});
  const std::uint64_t seed = x.env.seed != 0 ? x.env.seed : facl::stream_seed(x.experiment.seed, "schedule");
  return plant::EnvironmentSchedule::random(setup.nominal, change_every, setup.random_ranges, seed, episodes);
}

}  // namespace tdswitch::assembly
