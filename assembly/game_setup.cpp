#include "assembly/game_setup.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "facl/random.hpp"
#include "plant/hallway.hpp"
#include "plant/territory.hpp"

namespace tdswitch::app {
namespace {

using plant::EnvChange;

void check_below(const Config& c, const std::string& low, const std::string& high) {
  if (c.real(low) > c.real(high))
    throw ConfigError(fmt::format("config: {} ({}) exceeds {} ({})", low, c.real(low), high, c.real(high)));
}

controllers::LlpParams llp_params(const Config& c, double action_max) {
  controllers::LlpParams p;
  p.learning = {c.real("llp.alpha"), c.real("llp.beta"), c.real("llp.gamma")};
  p.sigma = c.real("llp.sigma");
  p.action_min = -action_max;
  p.action_max = action_max;
  p.review = {static_cast<int>(c.integer("llp.review_before")), static_cast<int>(c.integer("llp.review_after")),
              c.real("llp.review_margin"), c.flag("llp.review_during"), c.flag("llp.review_restart"),
              c.flag("llp.review_fallback"), static_cast<int>(c.integer("llp.review_probe_every")),
              static_cast<int>(c.integer("llp.review_probe_pairs"))};
  return p;
}

// The horizon in steps; refused before it could overflow (or make one episode take days).
int episode_steps(const Config& c, const std::string& game) {
  constexpr double kMaxSteps = 1e8;
  const double steps = std::round(c.real(game + ".horizon") / c.real(game + ".dt"));
  if (steps > kMaxSteps)
    throw ConfigError(fmt::format("config: keys '{0}.horizon' and '{0}.dt': {1} s at {2} s a step is {3:.0f} steps "
                                  "an episode; at most {4:.0f} are allowed", game, c.real(game + ".horizon"),
                                  c.real(game + ".dt"), steps, kMaxSteps));
  return static_cast<int>(steps);
}

GameSetup hallway(const Config& c) {
  plant::HallwayParams g;
  g.length = c.real("hallway.length");
  g.dt = c.real("hallway.dt");
  g.max_steps = episode_steps(c, "hallway");
  g.force_max = c.real("hallway.force_max");
  g.start_max = c.real("hallway.start_max");
  g.tolerance = c.real("hallway.tolerance");
  g.w = c.real("hallway.w");
  g.reward_success = c.real("hallway.reward_success");
  g.reward_alone = c.real("hallway.reward_alone");
  if (g.start_max >= g.length)
    throw ConfigError(fmt::format("config: key 'hallway.start_max': value {} must be below hallway.length ({})",
                                  g.start_max, g.length));
  if (g.max_steps < 1) throw ConfigError("config: key 'hallway.horizon': shorter than one step of hallway.dt");
  check_below(c, "env.mass_min", "env.mass_max");
  check_below(c, "env.friction_min", "env.friction_max");

  GameSetup s;
  s.name = "hallway";
  s.game = std::make_unique<plant::HallwayGame>(g);
  const int k = static_cast<int>(c.integer("hallway.mfs"));
  const double vmin = c.real("hallway.velocity_min"), vmax = c.real("hallway.velocity_max");
  const double partner = c.real("hallway.partner_range");
  s.llp_inputs = {facl::FuzzyPartition(0.0, g.length, k), facl::FuzzyPartition(vmin, vmax, k),
                  facl::FuzzyPartition(-partner, partner, k), facl::FuzzyPartition(vmin, vmax, k)};
  s.llp = llp_params(c, g.force_max);
  s.nominal = plant::Environment({{"mass", c.real("hallway.mass")}, {"friction", c.real("hallway.friction")}});
  s.random_ranges = {{"mass", c.real("env.mass_min"), c.real("env.mass_max")},
                     {"friction", c.real("env.friction_min"), c.real("env.friction_max")}};
  s.deploy_schedule = "hard";
  s.cooperative = true;
  return s;
}

GameSetup territory(const Config& c) {
  plant::TerritoryParams g;
  g.field_size = c.real("territory.field");
  g.dt = c.real("territory.dt");
  g.max_steps = episode_steps(c, "territory");
  g.steer_max = c.real("territory.steer_max");
  g.capture_radius = c.real("territory.capture_radius");
  g.goal_radius = c.real("territory.goal_radius");
  g.min_separation = c.real("territory.min_separation");
  g.w_invader = c.real("territory.w_invader");
  g.w_defender = c.real("territory.w_defender");
  if (g.max_steps < 1) throw ConfigError("config: key 'territory.horizon': shorter than one step of territory.dt");
  // Three points pairwise min_separation apart must fit in the field.
  if (g.min_separation > 0.5 * g.field_size)
    throw ConfigError(fmt::format("config: key 'territory.min_separation': value {} leaves no room in a field of {}",
                                  g.min_separation, g.field_size));
  check_below(c, "env.speed_min", "env.speed_max");
  check_below(c, "env.l_min", "env.l_max");

  GameSetup s;
  s.name = "territory";
  try {
    s.game = std::make_unique<plant::TerritoryGame>(g);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  const int k = static_cast<int>(c.integer("territory.mfs"));
  const double pi = std::numbers::pi;
  const double diagonal = g.field_size * std::numbers::sqrt2;
  s.llp_inputs = {facl::FuzzyPartition(-pi, pi, k), facl::FuzzyPartition(0.0, diagonal, k),
                  facl::FuzzyPartition(-pi, pi, k), facl::FuzzyPartition(0.0, diagonal, k)};
  s.llp = llp_params(c, g.steer_max);
  s.nominal = plant::Environment({{"v_invader", c.real("territory.v_invader")},
                                  {"v_defender", c.real("territory.v_defender")},
                                  {"l_invader", c.real("territory.l_invader")},
                                  {"l_defender", c.real("territory.l_defender")}});
  const double vlo = c.real("env.speed_min"), vhi = c.real("env.speed_max");
  const double llo = c.real("env.l_min"), lhi = c.real("env.l_max");
  s.random_ranges = {{"v_invader", vlo, vhi}, {"v_defender", vlo, vhi}, {"l_invader", llo, lhi}, {"l_defender", llo, lhi}};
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

GameSetup make_game_setup(const std::string& game, const Config& config, LearningPhase phase) {
  if (game != "hallway" && game != "territory") throw std::invalid_argument("unknown game '" + game + "'");
  GameSetup s = game == "hallway" ? hallway(config) : territory(config);
  if (phase == LearningPhase::kDeployment) {
    const double deployed = config.real("llp.deploy_sigma");
    if (deployed >= 0.0) s.llp.sigma = deployed;
    if (config.flag("llp.deploy_fallback")) s.llp.review.fallback = true;
    const auto probes = config.integer("llp.deploy_review_probe_every");
    if (probes >= 0) s.llp.review.probe_every = static_cast<int>(probes);
  }
  return s;
}

plant::EnvironmentSchedule make_schedule(const GameSetup& setup, const Config& c,
                                         const std::string& experiment_default, int episodes, int change_every) {
  std::string name = c.choice("env.schedule");
  if (name == "default") name = experiment_default;
  const bool hallway_only = name == "fig6" || name == "hard";
  if ((hallway_only && setup.name != "hallway") || (name == "shifts" && setup.name != "territory"))
    throw ConfigError(fmt::format("config: key 'env.schedule': '{}' is a schedule of the {}, not of the {}", name,
                                  hallway_only ? "hallway" : "territory", setup.name));
  if (name == "fixed") return plant::EnvironmentSchedule::fixed(setup.nominal, {});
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
  const auto env_seed = static_cast<std::uint64_t>(c.integer("env.seed"));
  const std::uint64_t seed =
      env_seed != 0 ? env_seed : facl::stream_seed(static_cast<std::uint64_t>(c.integer("seed")), "schedule");
  return plant::EnvironmentSchedule::random(setup.nominal, change_every, setup.random_ranges, seed, episodes);
}

}  // namespace tdswitch::app
