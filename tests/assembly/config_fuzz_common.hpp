#pragma once
// What the two config fuzz targets check of a Config that accepted its input: every key holds a
// value its schema allows, and the effective configuration written as YAML reads back to itself.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "fuzz/fuzz_check.hpp"

namespace tdswitch::assembly::fuzz {

// The key's value is one its schema allows.
inline void check_value(const Config& c, const KeySpec& s) {
  switch (s.type) {
    case KeyType::kInt: {
      const auto v = c.integer(s.name);
      TDSWITCH_FUZZ_CHECK(v >= s.lo && v <= s.hi, s.name + " = " + std::to_string(v));
      break;
    }
    case KeyType::kReal: {
      const double v = c.real(s.name);
      TDSWITCH_FUZZ_CHECK(std::isfinite(v) && v >= s.lo && v <= s.hi && !(s.lo_open && v == s.lo),
                          s.name + " = " + std::to_string(v));
      break;
    }
    case KeyType::kBool:
      (void)c.flag(s.name);
      break;
    case KeyType::kChoice: {
      const std::string& v = c.choice(s.name);
      TDSWITCH_FUZZ_CHECK(std::find(s.choices.begin(), s.choices.end(), v) != s.choices.end(), s.name + " = " + v);
      break;
    }
  }
}

inline void check_values(const Config& c) {
  for (const auto& s : config_schema()) check_value(c, s);
}

// A key's value, read through its typed getter.
inline Config::Value value_of(const Config& c, const KeySpec& s) {
  switch (s.type) {
    case KeyType::kInt: return c.integer(s.name);
    case KeyType::kReal: return c.real(s.name);
    case KeyType::kBool: return c.flag(s.name);
    case KeyType::kChoice: return c.choice(s.name);
  }
  return {};
}

// Every key's value: cheaper to compare than to_yaml.
inline std::vector<Config::Value> values_of(const Config& c) {
  std::vector<Config::Value> v;
  v.reserve(config_schema().size());
  for (const auto& s : config_schema()) v.push_back(value_of(c, s));
  return v;
}

// to_yaml, with and without the descriptions, loads into a fresh Config of the same game as the
// same configuration.
inline void check_round_trip(const Config& c) {
  const std::string yaml = c.to_yaml();
  for (const bool docs : {false, true}) {
    Config again(c.game());
    try {
      again.load_yaml_text(c.to_yaml(docs), "round trip");
    } catch (const ConfigError& e) {
      ::tdswitch::fuzz::fail("to_yaml reads back", __FILE__, __LINE__, e.what());
    }
    TDSWITCH_FUZZ_CHECK(again.to_yaml() == yaml, "to_yaml(" + std::to_string(docs) + ") reads back otherwise");
  }
}

}  // namespace tdswitch::assembly::fuzz
