#pragma once
// Keys and choice values that were removed (CHANGES.md): a config file or --set that names one is
// refused with what was removed and what replaces it, instead of "unknown key" or "not allowed".
// The results of the removed variants, and the commit that still runs them:
// docs/results/removed-variants.md.
#include <optional>
#include <string>

namespace tdswitch::assembly {

// The removal message for key `key`, or nothing when the key was never removed.
std::optional<std::string> removed_key(const std::string& key);
// The removal message for `value` of key `key` (a removed choice, or a removed meaning of a
// number), or nothing when that value was never removed.
std::optional<std::string> removed_value(const std::string& key, const std::string& value);

}  // namespace tdswitch::assembly
