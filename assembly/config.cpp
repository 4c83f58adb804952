#include "assembly/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "assembly/parameters.hpp"
#include "assembly/removed_keys.hpp"

namespace tdswitch::assembly {
namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// A value or key as it is quoted in a message: a long one is cut and control characters are
// escaped (a YAML block scalar holds newlines), so that a 10 MB value gives a one-line error.
std::string quoted(const std::string& text) {
  constexpr size_t kMax = 60;
  std::string out;
  for (const char c : text.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  if (text.size() <= kMax) return out;
  return fmt::format("{}... ({} characters)", out, text.size());
}

const KeySpec& spec_of(const std::string& key, const std::string& origin) {
  for (const auto& s : config_schema())
    if (s.name == key) return s;
  if (const auto removed = removed_key(key)) throw ConfigError(fmt::format("config ({}): {}", origin, *removed));
  // Only an unknown key pays for the edit distances (a whole config file is a hundred look-ups).
  const KeySpec* nearest = nullptr;
  size_t best = 4;  // suggest only close spellings
  for (const auto& s : config_schema()) {
    // The distance is at least the difference in length: a 10 MB key costs no 10 MB rows.
    if ((s.name.size() > key.size() ? s.name.size() - key.size() : key.size() - s.name.size()) >= best) continue;
    const size_t d = edit_distance(s.name, key);
    if (d < best) best = d, nearest = &s;
  }
  throw ConfigError(fmt::format("config: unknown key '{}'{}; 'tdswitch config' lists every key", quoted(key),
                                nearest ? " (did you mean '" + nearest->name + "'?)" : ""));
}

std::string allowed(const KeySpec& s) {
  switch (s.type) {
    case KeyType::kInt: return fmt::format("an integer in [{}, {}]", s.lo, s.hi);
    case KeyType::kReal: return fmt::format("a number in {}{}, {}]", s.lo_open ? "(" : "[", s.lo, s.hi);
    case KeyType::kBool: return "true or false";
    case KeyType::kChoice: {
      std::string c;
      for (const auto& x : s.choices) c += (c.empty() ? "" : "|") + x;
      return "one of " + c;
    }
  }
  return "";
}

Config::Value parse(const KeySpec& s, const std::string& text, const std::string& origin) {
  auto fail = [&] {
    if (const auto removed = removed_value(s.name, text)) return ConfigError(fmt::format("config ({}): {}", origin, *removed));
    return ConfigError(fmt::format("config ({}): key '{}': value '{}' is not allowed; expected {}", origin, s.name,
                                   quoted(text), allowed(s)));
  };
  switch (s.type) {
    case KeyType::kInt: {
      std::int64_t v = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size() || v < s.lo || v > s.hi) throw fail();
      return v;
    }
    case KeyType::kReal: {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < s.lo || v > s.hi ||
          (s.lo_open && v == s.lo))
        throw fail();
      return v;
    }
    case KeyType::kBool:
      if (text == "true") return true;
      if (text == "false") return false;
      throw fail();
    case KeyType::kChoice:
      for (const auto& c : s.choices)
        if (c == text) return text;
      throw fail();
  }
  throw fail();
}

std::string format_value(const Config::Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else if constexpr (std::is_same_v<T, double>) return fmt::format("{}", x);
        else return std::to_string(x);
      },
      v);
}

void load_node(Config& config, const YAML::Node& node, const std::string& prefix, const std::string& origin) {
  if (!node.IsMap())
    throw ConfigError(fmt::format("config ({}): '{}' must be a map of keys", origin, prefix.empty() ? "top level" : prefix));
  std::set<std::string> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar())
      throw ConfigError(fmt::format("config ({}): a key under '{}' is not a name", origin,
                                    prefix.empty() ? "top level" : quoted(prefix)));
    const std::string key = prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
    if (!seen.insert(item.first.Scalar()).second)  // YAML forbids it; yaml-cpp would keep both silently
      throw ConfigError(fmt::format("config ({}): key '{}' is given twice", origin, quoted(key)));
    if (item.second.IsMap()) {
      load_node(config, item.second, key, origin);
    } else if (item.second.IsScalar()) {
      config.set(key, item.second.Scalar(), origin);
    } else {
      spec_of(key, origin);  // unknown and removed keys are named as such first
      throw ConfigError(fmt::format("config ({}): key '{}' must be a single value", origin, quoted(key)));
    }
  }
}

}  // namespace

// Built once from the description of every parameter struct (assembly/parameters.cpp).
const std::vector<KeySpec>& config_schema() {
  static const std::vector<KeySpec> schema = parameter_schema();
  return schema;
}

Config::Config(const std::string& game) : game_(game) {
  if (game != "hallway" && game != "territory") throw ConfigError("config: unknown game '" + game + "'");
  for (const auto& s : config_schema()) {
    const std::string& def = game == "territory" && !s.territory_default.empty() ? s.territory_default : s.default_value;
    values_[s.name] = parse(s, def, "default");
  }
}

const char* game_name(Game game) { return game == Game::kHallway ? "hallway" : "territory"; }

Experiment parse_experiment(const std::string& name) {
  constexpr std::pair<Stage, const char*> kStages[] = {
      {Stage::kPretrain, "-pretrain"}, {Stage::kSwitchTrain, "-switch-train"}, {Stage::kDeploy, "-deploy"}};
  std::string known;
  for (const Game game : {Game::kHallway, Game::kTerritory})
    for (const auto& [stage, suffix] : kStages) {
      const std::string candidate = std::string(game_name(game)) + suffix;
      if (name == candidate) return {game, stage};
      known += (known.empty() ? "" : ", ") + candidate;
    }
  throw std::invalid_argument("unknown experiment '" + name + "' (known: " + known + ")");
}

std::string game_of_experiment(const std::string& experiment) { return game_name(parse_experiment(experiment).game); }

const std::vector<std::string>& experiment_names() {
  static const std::vector<std::string> names{"hallway-pretrain",   "hallway-switch-train",   "hallway-deploy",
                                              "territory-pretrain", "territory-switch-train", "territory-deploy"};
  return names;
}

std::string episodes_key(const std::string& experiment) {
  switch (parse_experiment(experiment).stage) {  // refuses an unknown experiment
    case Stage::kPretrain: return "pretrain.episodes";
    case Stage::kSwitchTrain: return "switch_train.episodes";
    case Stage::kDeploy: break;
  }
  return "deploy.episodes";
}

bool resumable(const std::string& experiment) { return parse_experiment(experiment).stage != Stage::kSwitchTrain; }

void Config::set(const std::string& key, const std::string& text, const std::string& origin) {
  const KeySpec& s = spec_of(key, origin);
  values_[key] = parse(s, text, origin);
}

void Config::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(fmt::format("config (--set): '{}' is not of the form key=value", quoted(assignment)));
  set(assignment.substr(0, eq), assignment.substr(eq + 1), "--set");
}

namespace {

void load_root(Config& config, const YAML::Node& root, const std::string& origin) {
  if (root.IsNull()) return;  // an empty file changes nothing
  try {
    load_node(config, root, "", origin);
  } catch (const YAML::Exception& e) {  // e.g. a value yaml-cpp cannot convert: name the file
    throw ConfigError(fmt::format("config ({}): {}", origin, e.what()));
  }
}

}  // namespace

void Config::load_yaml_file(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError(fmt::format("config: cannot read file '{}'", path.string()));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("config ({}): not valid YAML: {}", path.string(), e.what()));
  }
  load_root(*this, root, path.string());
}

void Config::load_yaml_text(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("config ({}): not valid YAML: {}", origin, e.what()));
  }
  load_root(*this, root, origin);
}

const Config::Value& Config::get(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw ConfigError("config: unknown key '" + key + "'");
  return it->second;
}

std::int64_t Config::integer(const std::string& key) const { return std::get<std::int64_t>(get(key)); }

double Config::real(const std::string& key) const {
  const Value& v = get(key);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

bool Config::flag(const std::string& key) const { return std::get<bool>(get(key)); }
const std::string& Config::choice(const std::string& key) const { return std::get<std::string>(get(key)); }

std::string Config::to_yaml(bool with_docs) const {
  // Keys are emitted in schema order, grouped by their first component.
  std::string out;
  std::string group;
  for (const auto& s : config_schema()) {
    const auto dot = s.name.find('.');
    const std::string head = dot == std::string::npos ? "" : s.name.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? s.name : s.name.substr(dot + 1);
    if (head != group) {
      group = head;
      if (!head.empty()) out += head + ":\n";
    }
    const std::string indent = head.empty() ? "" : "  ";
    std::string value = format_value(values_.at(s.name));
    if (with_docs)
      out += fmt::format("{}{}: {}  # {} ({})\n", indent, leaf, value, s.doc, allowed(s));
    else
      out += fmt::format("{}{}: {}\n", indent, leaf, value);
  }
  return out;
}

}  // namespace tdswitch::assembly
