#pragma once
// The two visitors of the configuration's one description (assembly/parameters.cpp): the same
// calls, `v.real("llp.alpha", field, {...}, "doc")`, either add the key to the schema or fill the
// field from a Config. A key's default, range, doc and territory default are written once, in that
// call; the parameter structs' own member initializers are their defaults outside a run (tests,
// benches) and are not read here.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "assembly/config.hpp"

namespace tdswitch::assembly {

struct RealKey {
  double def = 0;
  double lo = 0, hi = 0;  // inclusive, except lo with lo_open
  bool lo_open = false;
  std::optional<double> territory = std::nullopt;  // the territory game's default, where it differs
};

struct IntKey {
  std::int64_t def = 0;
  double lo = 0, hi = 0;  // inclusive
  std::optional<std::int64_t> territory = std::nullopt;
};

struct FlagKey {
  bool def = false;
  std::optional<bool> territory = std::nullopt;
};

// A choice read into an enum: its names in the order they are listed, each with its value.
template <class Enum>
struct ChoiceKey {
  std::string def;
  std::vector<std::pair<std::string, Enum>> names;
  std::optional<std::string> territory = std::nullopt;
};

// A choice whose consumers take the name itself (a schedule, a delivery mode).
struct NameKey {
  std::string def;
  std::vector<std::string> names;
  std::optional<std::string> territory = std::nullopt;
};

// Builds the schema in description order. Refuses (std::logic_error) a key described twice, a
// default outside its range and a default that is not one of its choices: a broken description
// stops the first run, not a later --set.
class SchemaBuilder final {
 public:
  // Also refuses a range the field cannot hold: reading would wrap the value silently.
  template <class Int>
  void integer(const std::string& name, Int& /*field*/, const IntKey& k, const std::string& doc) {
    check_fits(name, k, static_cast<double>(std::numeric_limits<Int>::lowest()),
               static_cast<double>(std::numeric_limits<Int>::max()));
    add_integer(name, k, doc);
  }
  void real(const std::string& name, double& /*field*/, const RealKey& k, const std::string& doc);
  void flag(const std::string& name, bool& /*field*/, const FlagKey& k, const std::string& doc);
  template <class Enum>
  void choice(const std::string& name, Enum& /*field*/, const ChoiceKey<Enum>& k, const std::string& doc) {
    NameKey names{k.def, {}, k.territory};
    for (const auto& [text, value] : k.names) names.names.push_back(text);
    add_choice(name, names, doc);
  }
  void choice(const std::string& name, std::string& /*field*/, const NameKey& k, const std::string& doc) {
    add_choice(name, k, doc);
  }

  std::vector<KeySpec> take() { return std::move(keys_); }

 private:
  static void check_fits(const std::string& name, const IntKey& k, double lowest, double highest);
  void add_integer(const std::string& name, const IntKey& k, const std::string& doc);
  void add_choice(const std::string& name, const NameKey& k, const std::string& doc);
  void add(KeySpec spec);
  std::vector<KeySpec> keys_;
};

// Fills each described field with the Config's value of its key (validated when it was set).
class ConfigReader final {
 public:
  explicit ConfigReader(const Config& config) : config_(config) {}

  template <class Int>
  void integer(const std::string& name, Int& field, const IntKey&, const std::string&) {
    field = static_cast<Int>(config_.integer(name));
  }
  void real(const std::string& name, double& field, const RealKey&, const std::string&) {
    field = config_.real(name);
  }
  void flag(const std::string& name, bool& field, const FlagKey&, const std::string&) { field = config_.flag(name); }
  template <class Enum>
  void choice(const std::string& name, Enum& field, const ChoiceKey<Enum>& k, const std::string&) {
    const std::string& text = config_.choice(name);
    for (const auto& [candidate, value] : k.names)
      if (candidate == text) field = value;
  }
  void choice(const std::string& name, std::string& field, const NameKey&, const std::string&) {
    field = config_.choice(name);
  }

 private:
  const Config& config_;
};

}  // namespace tdswitch::assembly
