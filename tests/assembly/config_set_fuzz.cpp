// Fuzz target config_set (docs/fuzzing.md): `--set KEY=VALUE` values, and a value's parse for each
// kind of key.
//
// Input: lines. Each line is given to Config::set_assignment as `--set` gives it, and as a value
// (the whole line) to one key of each kind: an integer with a wide range (seed), one with a narrow
// range (hallway.mfs), a real with an open lower end (hallway.dt), one with a closed range
// (hallway.w), a flag (switch.calibrate) and a choice (switch.mode).
// Invariants: only ConfigError escapes, with a bounded one-line message; an accepted value is one
// the key allows, a refused one leaves the configuration as it was; at the end every key holds an
// allowed value, and the configuration reads back from its own to_yaml.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/config_fuzz_common.hpp"

namespace {

// Sets `text` into `key`; true when accepted. A refused value leaves the key as it was.
bool try_set(tdswitch::assembly::Config& config, const tdswitch::assembly::KeySpec& key, const std::string& text) {
  const auto before = tdswitch::assembly::fuzz::value_of(config, key);
  try {
    config.set(key.name, text, "--set");
    tdswitch::assembly::fuzz::check_value(config, key);
    return true;
  } catch (const tdswitch::assembly::ConfigError& e) {
    TDSWITCH_FUZZ_CHECK_MESSAGE(e);
    TDSWITCH_FUZZ_CHECK(tdswitch::assembly::fuzz::value_of(config, key) == before, "a refused value changed " + key.name);
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tdswitch::assembly;
  static const std::vector<KeySpec> kKeys = [] {
    std::vector<KeySpec> keys;
    for (const char* name : {"seed", "hallway.mfs", "hallway.dt", "hallway.w", "switch.calibrate", "switch.mode"})
      for (const auto& s : config_schema())
        if (s.name == name) keys.push_back(s);
    return keys;
  }();
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  Config config("hallway");
  while (!rest.empty()) {
    const auto eol = rest.find('\n');
    const std::string line(rest.substr(0, eol));
    rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    const auto before = fuzz::values_of(config);
    try {
      config.set_assignment(line);
    } catch (const ConfigError& e) {
      TDSWITCH_FUZZ_CHECK_MESSAGE(e);
      TDSWITCH_FUZZ_CHECK(fuzz::values_of(config) == before, "a refused assignment changed the configuration");
    }
    for (const auto& key : kKeys) try_set(config, key, line);
  }
  fuzz::check_values(config);
  fuzz::check_round_trip(config);
  return 0;
}
