// The configuration: embedded defaults per game, validation of every value with an error naming the
// key, the value and what is allowed, YAML files, and the effective YAML round trip.
#include "assembly/config.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace tdswitch::assembly {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreSpecsPerGame) {
  const Config hallway("hallway");
  EXPECT_DOUBLE_EQ(hallway.real("llp.alpha"), 0.5);
  EXPECT_DOUBLE_EQ(hallway.real("llp.gamma"), 0.995);
  EXPECT_EQ(hallway.integer("switch.mfs"), 7);
  const Config territory("territory");
  EXPECT_DOUBLE_EQ(territory.real("llp.alpha"), 0.1);
  EXPECT_DOUBLE_EQ(territory.real("llp.gamma"), 0.7);
  EXPECT_DOUBLE_EQ(territory.real("switch.gamma"), 0.995);
  EXPECT_EQ(territory.integer("switch.mfs"), 11);
  EXPECT_EQ(territory.choice("switch.scope"), "agent");
  EXPECT_EQ(territory.choice("switch.input"), "change");
  EXPECT_EQ(territory.integer("switch.min_on"), 100);
  EXPECT_DOUBLE_EQ(territory.real("switch.cost_on"), 1.5);
  EXPECT_DOUBLE_EQ(territory.real("switch.filter"), 0.95);
  EXPECT_EQ(hallway.choice("switch.input"), "outcome");  // the switch sees the outcome (docs/switch.md)
  EXPECT_EQ(hallway.choice("switch.reward"), "outcome");
  EXPECT_EQ(territory.choice("switch.reward"), "td");
  EXPECT_EQ(hallway.integer("switch.min_on"), 1);
  EXPECT_DOUBLE_EQ(hallway.real("switch.cost_on"), 0.1);
  EXPECT_DOUBLE_EQ(hallway.real("switch.filter"), 0.5);
  EXPECT_THROW(Config("chess"), ConfigError);
}

TEST(Config, SetValidatesTypeAndRange) {
  Config c;
  c.set("llp.alpha", "0.25");
  EXPECT_DOUBLE_EQ(c.real("llp.alpha"), 0.25);
  c.set_assignment("seed=42");
  EXPECT_EQ(c.integer("seed"), 42);
  EXPECT_EQ(error_of([&] { c.set("llp.gamma", "1.5"); }),
            "config (--set): key 'llp.gamma': value '1.5' is not allowed; expected a number in [0, 1]");
  EXPECT_NE(error_of([&] { c.set("seed", "1.5"); }).find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("switch.calibrate", "yes"); }).find("true or false"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("hallway.dt", "0"); }).find("(0, 1]"), std::string::npos);  // open bound
  EXPECT_NE(error_of([&] { c.set("llp.alpha", "nan"); }).find("value 'nan'"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("llp.alpha", "0.1x"); }).find("value '0.1x'"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("llp.alpah", "0.1"); }).find("did you mean 'llp.alpha'"), std::string::npos);
  EXPECT_DOUBLE_EQ(c.real("llp.gamma"), 0.995);  // a refused value changes nothing
}

// Removed keys and values (CHANGES.md) are refused by name, with what replaces them, from --set
// and from a file alike; no removed key is still described.
TEST(Config, RemovedKeysAndValuesAreRefusedByNameWithWhatReplacesThem) {
  Config c;
  const std::string key = error_of([&] { c.set_assignment("llp.deploy_fallback=false"); });
  EXPECT_NE(key.find("config (--set): key 'llp.deploy_fallback' was removed"), std::string::npos) << key;
  EXPECT_NE(key.find("use llp.review_fallback_in"), std::string::npos) << key;
  const std::string file = error_of([&] { c.load_yaml_text("switch:\n  explore_floor: 0.1\n", "old.yaml"); });
  EXPECT_NE(file.find("config (old.yaml): key 'switch.explore_floor' was removed"), std::string::npos) << file;
  EXPECT_NE(file.find("nothing replaces it"), std::string::npos) << file;
  const std::string value = error_of([&] { c.set("switch.input", "outcome-span"); });
  EXPECT_NE(value.find("value 'outcome-span' of key 'switch.input' was removed"), std::string::npos) << value;
  EXPECT_NE(value.find("use switch.input=outcome"), std::string::npos) << value;
  const std::string reward = error_of([&] { c.load_yaml_text("switch:\n  reward: anomaly\n", "old.yaml"); });
  EXPECT_NE(reward.find("value 'anomaly' of key 'switch.reward' was removed"), std::string::npos) << reward;
  const std::string sigma = error_of([&] { c.set("llp.deploy_sigma", "-1"); });
  EXPECT_NE(sigma.find("value '-1' of key 'llp.deploy_sigma'"), std::string::npos) << sigma;
  EXPECT_NE(sigma.find("was removed"), std::string::npos) << sigma;
  // Each one, and a value still allowed is not caught by the table.
  for (const char* k : {"switch.scaled_a", "switch.scaled_d", "switch.scaled_range", "switch.explore_floor",
                        "switch.learning_failure_cost", "switch.outcome_prior", "switch.outcome_excess",
                        "switch.adwin_scaled", "switch.guard", "switch_train.validation_shortfall_weight", "llp.review_restart", "llp.review_probe_every",
                        "llp.deploy_review_probe_every", "llp.review_probe_pairs", "llp.review_fallback",
                        "llp.deploy_fallback"}) {
    const std::string m = error_of([&] { c.set(k, "1"); });
    EXPECT_NE(m.find(std::string("key '") + k + "' was removed"), std::string::npos) << m;
    for (const auto& s : config_schema()) EXPECT_NE(s.name, k);
  }
  for (const auto& [k, v] : {std::pair{"switch.input", "scaled"}, std::pair{"switch.reward", "scaled"}}) {
    const std::string m = error_of([&] { c.set(k, v); });
    EXPECT_NE(m.find(std::string("value '") + v + "' of key '" + k + "' was removed"), std::string::npos) << m;
  }
  EXPECT_NE(error_of([&] { c.set("llp.deploy_sigma", "101"); }).find("is not allowed"), std::string::npos);
  EXPECT_EQ(c.choice("switch.input"), "outcome");  // nothing refused changed anything
  EXPECT_DOUBLE_EQ(c.real("llp.deploy_sigma"), 0.6);
}

// Each message is one bounded line (docs/fuzzing.md; the config fuzz targets check it on every
// refusal): long values and keys are cut, control characters escaped.
TEST(Config, MessagesQuoteLongOrMultiLineTextOnOneShortLine) {
  Config c;
  const std::string no_equals = error_of([&] { c.set_assignment(std::string(700, 'x')); });
  EXPECT_NE(no_equals.find("(700 characters)"), std::string::npos) << no_equals;
  EXPECT_LT(no_equals.size(), 200u);
  const std::string block = error_of([&] { c.load_yaml_text("switch:\n  mode: |\n    learned\n    off\n", "f.yaml"); });
  EXPECT_NE(block.find("value 'learned\\noff\\n'"), std::string::npos) << block;
  const std::string not_a_name = error_of([&] { c.load_yaml_text(std::string(700, 'b') + ":\n  ? [x]\n  : 1\n", "f.yaml"); });
  EXPECT_NE(not_a_name.find("a key under 'bbb"), std::string::npos) << not_a_name;
  EXPECT_LT(not_a_name.size(), 200u);
  // An unknown key of a megabyte is named at once (no edit distance to keys of other lengths).
  const std::string huge = error_of([&] { c.set(std::string(1 << 20, 'k'), "1"); });
  EXPECT_NE(huge.find("(1048576 characters)"), std::string::npos);
}

TEST(Config, YamlFileAndEffectiveYamlRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / ("tdswitch-config-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "in.yaml");
    f << "seed: 7\nllp:\n  alpha: 0.2\nswitch:\n  mode: threshold\n  threshold: 0.15\n";
  }
  Config c;
  c.load_yaml_file(dir / "in.yaml");
  EXPECT_EQ(c.integer("seed"), 7);
  EXPECT_DOUBLE_EQ(c.real("llp.alpha"), 0.2);
  EXPECT_EQ(c.choice("switch.mode"), "threshold");
  {
    std::ofstream f(dir / "effective.yaml");
    f << c.to_yaml(true);  // with the comments
  }
  Config back;
  back.load_yaml_file(dir / "effective.yaml");
  EXPECT_EQ(back.to_yaml(), c.to_yaml());
  {
    std::ofstream f(dir / "bad.yaml");
    f << "llp:\n  alpha: [1, 2]\n";
  }
  EXPECT_NE(error_of([&] { Config().load_yaml_file(dir / "bad.yaml"); }).find("must be a single value"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Config, GameOfExperiment) {
  EXPECT_EQ(game_of_experiment("hallway-deploy"), "hallway");
  EXPECT_EQ(game_of_experiment("territory-switch-train"), "territory");
  EXPECT_THROW(game_of_experiment("territory-play"), std::invalid_argument);
}

TEST(Config, ParseExperiment) {
  const Experiment e = parse_experiment("territory-switch-train");
  EXPECT_EQ(e.game, Game::kTerritory);
  EXPECT_EQ(e.stage, Stage::kSwitchTrain);
  EXPECT_EQ(parse_experiment("hallway-pretrain").stage, Stage::kPretrain);
  EXPECT_EQ(parse_experiment("hallway-deploy").game, Game::kHallway);
  // An unknown name is refused with the list of the known ones.
  try {
    parse_experiment("hallway-play");
    ADD_FAILURE() << "an unknown experiment was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: hallway-pretrain, hallway-switch-train"), std::string::npos);
  }
  EXPECT_THROW(parse_experiment("hallway-deploy "), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::assembly
