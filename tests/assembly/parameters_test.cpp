// The one description of the configuration (assembly/parameters): the schema it builds, the fields
// it fills from a Config, and the descriptions it refuses.
#include "assembly/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "assembly/key_visitors.hpp"

namespace tdswitch::assembly {
namespace {

using learning_switch::DecisionRule;
using learning_switch::SwitchInputKind;
using learning_switch::SwitchRewardKind;
using learning_switch::TeamCombine;

TEST(Parameters, SchemaHasEveryKeyOnceInConfigOrder) {
  std::set<std::string> names;
  for (const auto& s : config_schema()) EXPECT_TRUE(names.insert(s.name).second) << s.name << " twice";
  EXPECT_EQ(config_schema().front().name, "seed");
  EXPECT_EQ(config_schema().back().name, "auto.switch_train_episodes");
  // Reading asks the Config for every described key: one missing from the schema would throw.
  EXPECT_NO_THROW(read_parameters(Config("hallway")));
  EXPECT_NO_THROW(read_parameters(Config("territory")));
}

// A value of `s` other than its default, different for each `index` (so that two keys of one range
// get different values and a field wired to the wrong key shows).
std::string other_value(const KeySpec& s, size_t index, size_t count) {
  const double f = static_cast<double>(index + 1) / static_cast<double>(count + 2);
  switch (s.type) {
    case KeyType::kReal: {
      const double v = s.lo + (s.hi - s.lo) * f;
      return fmt::format("{}", v == std::stod(s.default_value) ? s.lo + (s.hi - s.lo) * (1 - f) : v);
    }
    case KeyType::kInt: {
      auto v = static_cast<std::int64_t>(std::round(s.lo + (s.hi - s.lo) * f));
      if (v == std::stoll(s.default_value)) v += v < s.hi ? 1 : -1;
      return std::to_string(v);
    }
    case KeyType::kBool: return s.default_value == "true" ? "false" : "true";
    case KeyType::kChoice: {
      const auto it = std::find(s.choices.begin(), s.choices.end(), s.default_value);
      return std::next(it) == s.choices.end() ? s.choices.front() : *std::next(it);
    }
  }
  return "";
}

Config every_key_changed() {
  Config c("hallway");
  const auto& schema = config_schema();
  for (size_t i = 0; i < schema.size(); ++i) c.set(schema[i].name, other_value(schema[i], i, schema.size()));
  return c;
}

TEST(Parameters, ReadFillsEachFieldFromItsOwnKey) {
  const Config c = every_key_changed();
  const Parameters p = read_parameters(c);
  const auto& e = p.experiment;
  const auto& sw = p.switch_.params;
  const auto& det = p.switch_.detectors;
  const auto& review = p.llp.params.review;
  const auto& val = e.switch_train.validation;
  // An independent second statement of the wiring: key -> field.
  const std::vector<std::pair<std::string, double>> reals = {
      {"hallway.length", p.hallway.game.length}, {"hallway.dt", p.hallway.game.dt},
      {"hallway.horizon", p.hallway.horizon}, {"hallway.force_max", p.hallway.game.force_max},
      {"hallway.start_max", p.hallway.game.start_max}, {"hallway.tolerance", p.hallway.game.tolerance},
      {"hallway.w", p.hallway.game.w}, {"hallway.reward_success", p.hallway.game.reward_success},
      {"hallway.reward_alone", p.hallway.game.reward_alone}, {"hallway.mass", p.hallway.mass},
      {"hallway.friction", p.hallway.friction}, {"hallway.velocity_min", p.hallway.velocity_min},
      {"hallway.velocity_max", p.hallway.velocity_max}, {"hallway.partner_range", p.hallway.partner_range},
      {"llp.alpha", p.llp.params.learning.alpha}, {"llp.beta", p.llp.params.learning.beta},
      {"llp.sigma", p.llp.params.sigma}, {"llp.deploy_sigma", p.llp.deploy_sigma},
      {"llp.gamma", p.llp.params.learning.gamma}, {"llp.review_margin", review.margin},
      {"territory.field", p.territory.game.field_size}, {"territory.dt", p.territory.game.dt},
      {"territory.horizon", p.territory.horizon}, {"territory.steer_max", p.territory.game.steer_max},
      {"territory.capture_radius", p.territory.game.capture_radius},
      {"territory.goal_radius", p.territory.game.goal_radius},
      {"territory.min_separation", p.territory.game.min_separation},
      {"territory.w_invader", p.territory.game.w_invader}, {"territory.w_defender", p.territory.game.w_defender},
      {"territory.v_invader", p.territory.v_invader}, {"territory.v_defender", p.territory.v_defender},
      {"territory.l_invader", p.territory.l_invader}, {"territory.l_defender", p.territory.l_defender},
      {"env.mass_min", p.env.mass_min}, {"env.mass_max", p.env.mass_max},
      {"env.friction_min", p.env.friction_min}, {"env.friction_max", p.env.friction_max},
      {"env.speed_min", p.env.speed_min}, {"env.speed_max", p.env.speed_max},
      {"env.l_min", p.env.l_min}, {"env.l_max", p.env.l_max},
      {"switch.threshold", e.switch_.threshold}, {"switch.success_margin", e.switch_.success_margin},
      {"switch.scaled_threshold", det.scaled_threshold}, {"switch.cusum_k", det.cusum_k},
      {"switch.cusum_h", det.cusum_h}, {"switch.ph_delta", det.ph_delta}, {"switch.ph_lambda", det.ph_lambda},
      {"switch.adwin_delta", det.adwin_delta}, {"switch.mu_range", e.switch_.mu_range},
      {"switch.sigma_max", e.switch_.sigma_max}, {"switch.a", sw.a}, {"switch.d", sw.d},
      {"switch.cost_on", sw.cost_on}, {"switch.filter", sw.filter}, {"switch.failure_cost", sw.failure_cost},
      {"switch.baseline", sw.baseline},
      {"switch.change_range", p.switch_.change_range}, {"switch.gamma", sw.learning.gamma},
      {"switch.alpha", sw.learning.alpha}, {"switch.beta", sw.learning.beta}, {"switch.sigma", sw.sigma},
      {"switch.weight_clip", p.switch_.weight_clip},
      {"switch.calibration_sigma_range", e.switch_.calibration.sigma_range},
      {"switch.calibration_mu_range", e.switch_.calibration.mu_range},
      {"switch.calibration_a", e.switch_.calibration.a}, {"switch.calibration_d", e.switch_.calibration.d},
      {"switch_train.validation_learning_cost", val.learning_cost},
      {"switch_train.validation_reaction_weight", val.reaction_weight},
  };
  const std::vector<std::pair<std::string, std::int64_t>> integers = {
      {"seed", static_cast<std::int64_t>(e.seed)}, {"hallway.mfs", p.hallway.mfs},
      {"llp.review_after", review.after}, {"llp.review_before", review.before},
      {"territory.mfs", p.territory.mfs},
      {"env.change_every", e.env_change_every}, {"env.seed", static_cast<std::int64_t>(p.env.seed)},
      {"switch.success_window", e.switch_.success_window}, {"switch.detector_span", det.span}, {"switch.mfs", p.switch_.mfs},
      {"switch.min_on", sw.min_on}, {"switch.oracle_span", e.switch_.oracle_span},
      {"switch.outcome_window", sw.outcome_window},
      {"switch.calibration_episodes", p.switch_.calibration_episodes}, {"pretrain.episodes", p.episodes.pretrain},
      {"pretrain.eval_episodes", e.pretrain.eval_episodes}, {"pretrain.checkpoint_every", e.pretrain.checkpoint_every},
      {"pretrain.checkpoint_episodes", e.pretrain.checkpoint_episodes},
      {"switch_train.episodes", p.episodes.switch_train}, {"switch_train.change_every", e.switch_train.change_every},
      {"switch_train.validate_every", val.every}, {"switch_train.validation_episodes", val.episodes},
      {"switch_train.validation_change_every", val.change_every}, {"switch_train.candidates", e.switch_train.candidates},
      {"switch_train.screen_episodes", val.screen_episodes}, {"deploy.episodes", p.episodes.deploy},
      {"auto.pretrain_episodes", e.auto_pretrain_episodes},
      {"auto.switch_train_episodes", e.auto_switch_train_episodes},
  };
  const std::vector<std::pair<std::string, bool>> flags = {
      {"llp.review_during", review.during},
      {"switch.calibrate", e.switch_.calibration.calibrate}, {"switch_train.reset_llp", e.switch_train.reset_llp},
      {"switch_train.validation_screen", val.screen}, {"deploy.deadline_qos", p.deploy.deadline_qos},
  };
  std::set<std::string> checked;
  for (const auto& [key, field] : reals) {
    EXPECT_EQ(field, c.real(key)) << key;
    checked.insert(key);
  }
  for (const auto& [key, field] : integers) {
    EXPECT_EQ(field, c.integer(key)) << key;
    checked.insert(key);
  }
  for (const auto& [key, field] : flags) {
    EXPECT_EQ(field, c.flag(key)) << key;
    checked.insert(key);
  }

  // The choices: each one after its default in the list (every_key_changed).
  EXPECT_EQ(p.env.schedule, "fixed");
  EXPECT_EQ(e.switch_.mode, SwitchMode::kOff);
  EXPECT_EQ(p.switch_.scope, SwitchScope::kAgent);
  EXPECT_EQ(p.switch_.team_combine, TeamCombine::kWorst);
  EXPECT_EQ(sw.rule, DecisionRule::kPaper);
  EXPECT_EQ(sw.input, SwitchInputKind::kLevel);
  EXPECT_EQ(sw.reward, SwitchRewardKind::kTd);
  EXPECT_EQ(p.llp.review_fallback_in, FallbackPhases::kTrainingAndDeployment);
  EXPECT_EQ(p.deploy.plant_delivery, "waitset");
  for (const char* key : {"env.schedule", "switch.mode", "switch.scope", "switch.team_combine", "switch.rule",
                          "switch.input", "switch.reward", "llp.review_fallback_in", "deploy.plant_delivery"})
    checked.insert(key);

  std::set<std::string> described;
  for (const auto& s : config_schema()) described.insert(s.name);
  EXPECT_EQ(checked, described) << "a key without its field check here, or a check of no key";
}

TEST(Parameters, ChoicesReadIntoTheirEnums) {
  Config c("hallway");
  const std::pair<const char*, SwitchMode> modes[] = {
      {"learned", SwitchMode::kLearned}, {"on", SwitchMode::kOn}, {"threshold", SwitchMode::kThreshold},
      {"oracle", SwitchMode::kOracle}, {"cusum", SwitchMode::kCusum}, {"adwin", SwitchMode::kAdwin},
      {"success-threshold", SwitchMode::kSuccessThreshold}};
  for (const auto& [name, mode] : modes) {
    c.set("switch.mode", name);
    EXPECT_EQ(read_parameters(c).experiment.switch_.mode, mode) << name;
  }
  c.set("switch.input", "change");
  c.set("switch.reward", "td");
  c.set("llp.review_fallback_in", "none");
  const Parameters p = read_parameters(c);
  EXPECT_EQ(p.switch_.params.input, SwitchInputKind::kChange);
  EXPECT_EQ(p.switch_.params.reward, SwitchRewardKind::kTd);
  EXPECT_EQ(p.llp.review_fallback_in, FallbackPhases::kNone);
}

TEST(Parameters, TerritoryDefaultsComeFromTheDescription) {
  const Parameters p = read_parameters(Config("territory"));
  EXPECT_DOUBLE_EQ(p.llp.params.learning.alpha, 0.1);
  EXPECT_EQ(p.switch_.scope, SwitchScope::kAgent);
  EXPECT_EQ(p.switch_.params.input, SwitchInputKind::kChange);
  EXPECT_DOUBLE_EQ(p.llp.deploy_sigma, 0.5);  // llp.sigma's territory value, as "-1" gave before
  EXPECT_EQ(p.experiment.switch_.oracle_span, 100);  // switch.min_on's, which the oracle used before
  EXPECT_FALSE(p.experiment.switch_train.reset_llp);
  EXPECT_EQ(p.episodes.deploy, 2500);
  const Parameters h = read_parameters(Config("hallway"));
  EXPECT_DOUBLE_EQ(h.llp.params.learning.alpha, 0.5);
  EXPECT_EQ(h.switch_.scope, SwitchScope::kTeam);
  EXPECT_EQ(h.episodes.deploy, 2000);
}

TEST(Parameters, BrokenDescriptionsAreRefused) {
  double real = 0;
  int integer = 0;
  bool flag = false;
  std::string name;
  DecisionRule rule{};
  EXPECT_THROW(SchemaBuilder().real("k", real, {.def = 11, .lo = 0, .hi = 10}, "doc"), std::logic_error);
  EXPECT_THROW(SchemaBuilder().real("k", real, {.def = 0, .lo = 0, .hi = 10, .lo_open = true}, "doc"),
               std::logic_error);
  EXPECT_THROW(SchemaBuilder().real("k", real, {.def = 1, .lo = 0, .hi = 10, .territory = -1}, "doc"),
               std::logic_error);
  EXPECT_THROW(SchemaBuilder().integer("k", integer, {.def = 0, .lo = 1, .hi = 10}, "doc"), std::logic_error);
  EXPECT_THROW(SchemaBuilder().integer("k", integer, {.def = 1, .lo = 1, .hi = 10, .territory = 11}, "doc"),
               std::logic_error);
  EXPECT_THROW(SchemaBuilder().choice("k", name, {.def = "c", .names = {"a", "b"}}, "doc"), std::logic_error);
  EXPECT_THROW(SchemaBuilder().choice("k", rule, ChoiceKey<DecisionRule>{.def = "paper", .names = {{"bernoulli",
                   DecisionRule::kBernoulli}}}, "doc"), std::logic_error);
  std::uint64_t count = 0;  // a negative value would wrap
  EXPECT_THROW(SchemaBuilder().integer("k", count, {.def = 0, .lo = -1, .hi = 10}, "doc"), std::logic_error);
  EXPECT_THROW(SchemaBuilder().integer("k", integer, {.def = 0, .lo = 0, .hi = 1e10}, "doc"), std::logic_error);
  SchemaBuilder twice;
  twice.real("k", real, {.def = 1, .lo = 0, .hi = 10}, "doc");
  EXPECT_THROW(twice.flag("k", flag, {.def = true}, "doc"), std::logic_error);
  // The edges themselves are allowed.
  SchemaBuilder edges;
  EXPECT_NO_THROW(edges.real("a", real, {.def = 10, .lo = 0, .hi = 10, .territory = 0}, "doc"));
  EXPECT_NO_THROW(edges.integer("b", integer, {.def = 1, .lo = 1, .hi = 10}, "doc"));
  EXPECT_EQ(edges.take().size(), 2u);
}

}  // namespace
}  // namespace tdswitch::assembly
