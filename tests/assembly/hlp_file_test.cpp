// Loading an HLP file (assembly/components): its stored input kind must be the run's, and a file
// trained with an input that was removed (scaled, outcome-span) is refused by that input's name.
#include "assembly/components.hpp"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "facl/policy_file.hpp"

namespace tdswitch::assembly {
namespace {

namespace fs = std::filesystem;
using learning_switch::LearningSwitch;
using learning_switch::SwitchInputKind;
using learning_switch::SwitchParams;

// A one-switch HLP file ("team") trained with `params`, its stored input number replaced by `input`.
fs::path hlp_with_input(const SwitchParams& params, double input, const std::string& name) {
  LearningSwitch sw(facl::RuleBase({facl::FuzzyPartition(0.0, 1.0, 3), facl::FuzzyPartition(0.0, 1.0, 3)}), params,
                    facl::Rng(1), false);
  facl::PolicyFile file = hlp_file({&sw}, {"team"}, params, "hlp/hallway");
  for (auto& [key, value] : file.meta)
    if (key == "input") value = input;
  const fs::path path = fs::path(testing::TempDir()) / name;
  facl::write_policy_file(path, file);
  return path;
}

std::string load_error(const fs::path& path, SwitchParams params) {
  try {
    load_hlp(path, {"team"}, params, 1, false, "hlp/hallway");
  } catch (const facl::PolicyFileError& e) {
    return e.what();
  }
  return "";
}

TEST(HlpFile, StoresTheInputNumbersItAlwaysStored) {
  SwitchParams p;
  p.input = SwitchInputKind::kOutcome;
  const fs::path path = hlp_with_input(p, 3, "outcome.tdp");
  EXPECT_EQ(facl::read_policy_file(path).meta_value("input", "test"), 3.0);  // as files of 283707c hold it
  EXPECT_EQ(load_error(path, p), "");
}

TEST(HlpFile, AFileOfARemovedInputIsRefusedByName) {
  SwitchParams p;
  p.input = SwitchInputKind::kLevel;
  for (const auto& [stored, name] : {std::pair{2.0, "scaled"}, std::pair{4.0, "outcome-span"}}) {
    const std::string error = load_error(hlp_with_input(p, stored, std::string(name) + ".tdp"), p);
    EXPECT_NE(error.find(std::string("trained with switch.input=") + name + ", which was removed"), std::string::npos)
        << error;
  }
  // Another run's input is named as such, not as removed.
  p.input = SwitchInputKind::kOutcome;
  const std::string other = load_error(hlp_with_input(p, 0, "level.tdp"), p);
  EXPECT_NE(other.find("trained with switch.input=level, this run has switch.input=outcome"), std::string::npos)
      << other;
}

}  // namespace
}  // namespace tdswitch::assembly
