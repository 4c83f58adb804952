#pragma once
// The run configuration: a flat set of dotted keys ("llp.alpha"), each with a type, an allowed range
// or set of choices, an embedded default (docs/design.md's values) and a one-line description. A YAML file
// (nested maps) and --set key=value override the defaults; every value is validated when it is
// set, and a bad one is refused with the key, the value and what is allowed. The keys are described
// once, beside the fields they fill, in assembly/parameters.cpp.
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace tdswitch::assembly {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class KeyType { kInt, kReal, kBool, kChoice };

struct KeySpec {
  std::string name;
  KeyType type = KeyType::kReal;
  std::string default_value;
  double lo = 0.0;  // inclusive range for kInt and kReal
  double hi = 0.0;
  std::vector<std::string> choices;  // for kChoice
  std::string doc;
  bool lo_open = false;  // the range excludes lo
  std::string territory_default;  // the default for the territory game, when it differs
};

const std::vector<KeySpec>& config_schema();

class Config final {
 public:
  using Value = std::variant<std::int64_t, double, bool, std::string>;

  // The embedded defaults of `game` ("hallway" or "territory"): the values of docs/design.md for that game.
  explicit Config(const std::string& game = "hallway");
  const std::string& game() const { return game_; }

  // `origin` says where the value came from, for the error message ("--set", a file name).
  void set(const std::string& key, const std::string& text, const std::string& origin = "--set");
  // "key=value", as given to --set.
  void set_assignment(const std::string& assignment);
  void load_yaml_file(const std::filesystem::path& path);
  // The text of a YAML file; `origin` names it in the errors. Throws ConfigError only.
  void load_yaml_text(const std::string& text, const std::string& origin);

  std::int64_t integer(const std::string& key) const;
  double real(const std::string& key) const;  // also reads integer keys
  bool flag(const std::string& key) const;
  const std::string& choice(const std::string& key) const;

  // The effective configuration as nested YAML, with each key's description as a comment when
  // `with_docs`.
  std::string to_yaml(bool with_docs = false) const;

 private:
  const Value& get(const std::string& key) const;
  std::string game_;
  std::map<std::string, Value> values_;
};

enum class Game { kHallway, kTerritory };
enum class Stage { kPretrain, kSwitchTrain, kDeploy };  // docs/design.md 5

// An experiment's name, "<game>-<stage>": "hallway-pretrain", "territory-switch-train", ...
struct Experiment {
  Game game;
  Stage stage;
};
// Throws std::invalid_argument naming the experiments that exist.
Experiment parse_experiment(const std::string& name);
const char* game_name(Game game);  // "hallway", "territory"

// The game an experiment plays: "hallway-deploy" -> "hallway"; throws std::invalid_argument.
std::string game_of_experiment(const std::string& experiment);
const std::vector<std::string>& experiment_names();
// The config key that --episodes sets for `experiment`.
std::string episodes_key(const std::string& experiment);
// Whether `experiment` can be checkpointed and resumed (*-pretrain, *-deploy).
bool resumable(const std::string& experiment);

}  // namespace tdswitch::assembly
