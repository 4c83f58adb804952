// Fuzz target config_yaml (docs/fuzzing.md): a config file's text, then --set overrides, as
// `tdswitch --config FILE --set ...` applies them (assembly/cli.cpp), for both games.
//
// Input: the YAML text; optionally a NUL byte and then one --set assignment per line.
// Invariants: only ConfigError escapes, with a bounded one-line message; an accepted configuration
// holds only allowed values and reads back from its own to_yaml.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/config_fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tdswitch::assembly;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const auto nul = in.find('\0');
  const std::string yaml(in.substr(0, nul));
  std::vector<std::string> sets;
  if (nul != std::string_view::npos) {
    std::string_view rest = in.substr(nul + 1);
    while (!rest.empty()) {
      const auto eol = rest.find('\n');
      sets.emplace_back(rest.substr(0, eol));
      rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    }
  }
  for (const char* game : {"hallway", "territory"}) {
    Config config(game);
    try {
      config.load_yaml_text(yaml, "fuzz.yaml");
      for (const auto& s : sets) config.set_assignment(s);
    } catch (const ConfigError& e) {
      TDSWITCH_FUZZ_CHECK_MESSAGE(e);
      continue;
    }
    fuzz::check_values(config);
    fuzz::check_round_trip(config);
  }
  return 0;
}
