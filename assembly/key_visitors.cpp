#include "assembly/key_visitors.hpp"

#include <algorithm>
#include <stdexcept>
#include <fmt/format.h>

namespace tdswitch::assembly {
namespace {

// The same refusal as Config's for a value out of range (an open lo excluded).
void check_in_range(const std::string& name, double value, double lo, double hi, bool lo_open) {
  if (value < lo || value > hi || (lo_open && value == lo))
    throw std::logic_error(fmt::format("config description: key '{}': default {} is outside {}{}, {}]", name, value,
                                       lo_open ? "(" : "[", lo, hi));
}

KeySpec spec(const std::string& name, KeyType type, std::string def, const std::string& doc) {
  KeySpec k;
  k.name = name;
  k.type = type;
  k.default_value = std::move(def);
  k.doc = doc;
  return k;
}

}  // namespace

void SchemaBuilder::real(const std::string& name, double&, const RealKey& k, const std::string& doc) {
  check_in_range(name, k.def, k.lo, k.hi, k.lo_open);
  KeySpec s = spec(name, KeyType::kReal, fmt::format("{}", k.def), doc);
  s.lo = k.lo;
  s.hi = k.hi;
  s.lo_open = k.lo_open;
  if (k.territory) {
    check_in_range(name, *k.territory, k.lo, k.hi, k.lo_open);
    s.territory_default = fmt::format("{}", *k.territory);
  }
  add(std::move(s));
}

void SchemaBuilder::check_fits(const std::string& name, const IntKey& k, double lowest, double highest) {
  if (k.lo < lowest || k.hi > highest)
    throw std::logic_error(fmt::format("config description: key '{}': its range [{}, {}] does not fit its field",
                                       name, k.lo, k.hi));
}

void SchemaBuilder::add_integer(const std::string& name, const IntKey& k, const std::string& doc) {
  check_in_range(name, static_cast<double>(k.def), k.lo, k.hi, false);
  KeySpec s = spec(name, KeyType::kInt, std::to_string(k.def), doc);
  s.lo = k.lo;
  s.hi = k.hi;
  if (k.territory) {
    check_in_range(name, static_cast<double>(*k.territory), k.lo, k.hi, false);
    s.territory_default = std::to_string(*k.territory);
  }
  add(std::move(s));
}

void SchemaBuilder::flag(const std::string& name, bool&, const FlagKey& k, const std::string& doc) {
  KeySpec s = spec(name, KeyType::kBool, k.def ? "true" : "false", doc);
  if (k.territory) s.territory_default = *k.territory ? "true" : "false";
  add(std::move(s));
}

void SchemaBuilder::add_choice(const std::string& name, const NameKey& k, const std::string& doc) {
  for (const std::string* def : {&k.def, k.territory ? &*k.territory : nullptr})
    if (def && std::find(k.names.begin(), k.names.end(), *def) == k.names.end())
      throw std::logic_error(fmt::format("config description: key '{}': default '{}' is not one of its choices",
                                         name, *def));
  KeySpec s = spec(name, KeyType::kChoice, k.def, doc);
  s.choices = k.names;
  if (k.territory) s.territory_default = *k.territory;
  add(std::move(s));
}

void SchemaBuilder::add(KeySpec spec) {
  if (std::any_of(keys_.begin(), keys_.end(), [&](const KeySpec& k) { return k.name == spec.name; }))
    throw std::logic_error(fmt::format("config description: key '{}' is described twice", spec.name));
  keys_.push_back(std::move(spec));
}

}  // namespace tdswitch::assembly
