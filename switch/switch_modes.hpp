#pragma once
// The switch modes (switch.mode, docs/switch.md): one value per mode, the table of their names and
// of what each is built from, and the one factory that builds a mode's switch policy for a switch
// unit from inputs its caller has already computed (the LLP's calibration comes in as numbers, so
// this folder stays free of the games and of DDS). Every way of running builds its switches here.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "switch/change_detectors.hpp"
#include "switch/learning_switch.hpp"
#include "switch/switch_policy.hpp"

namespace tdswitch::learning_switch {

enum class SwitchMode {
  kLearned,           // the HLP decides
  kOff,               // LLP learning never
  kOn,                // always
  kThreshold,         // on while the filtered TD std exceeds switch.threshold
  kScaledThreshold,   // change detectors, calibrated on the LLP, on for switch.detector_span episodes
  kCusum,             //   when they fire
  kPageHinkley,
  kAdwin,
  kSuccessThreshold,  // on while the recent success ratio is below the LLP's calibrated level
  kOracle,            // on for switch.min_on episodes after each scheduled change (knows the schedule)
};

struct SwitchModeInfo {
  SwitchMode mode;
  std::string_view name;  // as switch.mode spells it
  bool needs_hlp;          // a trained HLP file (--hlp, or one trained on the way)
  bool needs_calibration;  // the LLP's calibration (greedy episodes of the LLP it runs with)
  bool needs_schedule;     // the environment schedule's changes (told as period_ends)
  bool detector;           // a change detector (switch.detector_span, the detector keys)
};

// Every mode, in the order the docs list them.
std::span<const SwitchModeInfo> switch_modes();
const SwitchModeInfo& switch_mode_info(SwitchMode mode);
std::string_view switch_mode_name(SwitchMode mode);
std::optional<SwitchMode> find_switch_mode(std::string_view name);
// Throws std::invalid_argument naming the modes when `name` is none of them.
SwitchMode parse_switch_mode(std::string_view name);
// Whether `name` is the learned mode's (the one switch.mode value that deploys an HLP).
bool is_learned_mode(std::string_view name);
// The name as a string, for the studies' labels and keys.
inline std::string mode_name(SwitchMode mode) { return std::string(switch_mode_name(mode)); }
// "learned, off, on, ...": for messages.
std::string switch_mode_list();

// What a switch policy is built from. The caller fills what its mode needs (switch_mode_info).
struct SwitchInputs {
  SwitchParams params;  // the reward (18) every mode reports, min_on (the threshold's and oracle's span)
  double threshold = 0;  // threshold: the absolute level of the filtered TD std
  TdCalibration td{};    // detectors: the LLP's TD statistics, as a switch unit sees them
  DetectorParams detector;
  double success_level = 0;  // success-threshold: the level and its window of episodes
  int success_window = 1;
};

// `mode`'s policy for one switch unit. `hlp`: the unit's learned switch (kLearned; required there,
// refused elsewhere). Throws std::invalid_argument.
std::unique_ptr<SwitchPolicy> make_switch_policy(SwitchMode mode, const SwitchInputs& inputs,
                                                 std::unique_ptr<LearningSwitch> hlp = nullptr);

}  // namespace tdswitch::learning_switch
