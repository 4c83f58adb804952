#pragma once
// What the plant checks in each AgentCommand, EpisodeReport and SwitchDecision it takes, after the
// sender gate: the run, the episode (and step) it expects next, a second sample for what was
// already taken, and the values. Plain fields, no DDS: the DDS ports call these in their take
// callbacks, and the fuzz target plant_checks calls them directly (docs/fuzzing.md).
#include <cstdint>
#include <string>

#include "deploy/drop_counters.hpp"

namespace tdswitch::deploy {

// Why a sample is dropped, or kTake.
enum class Verdict { kTake, kWrongRun, kStale, kFuture, kDuplicate, kInvalid };

// A sample's run id (null: none) is the expected one.
bool same_run(const char* run, const std::string& expected);

// Counts a drop in `d`; true for kTake.
bool count(DropCounters& d, Verdict v);

// `run` may be null (a sample without one is another run's). `taken`: this agent's sample of this
// step (or episode) is in already.
struct Expected {
  const std::string& run;
  int episode;
  int step;  // commands only
  bool taken;
};

// A command for step `step` of `episode`: its action finite and within [action_min, action_max].
Verdict check_command(const Expected& e, const char* run, int episode, int step, double action, double action_min,
                      double action_max);

// The report of `episode`, whose last step was `last_step`: finite statistics, std and count not
// negative, the count within the steps, and the steps those of the episode.
Verdict check_report(const Expected& e, const char* run, int episode, double td_mean, double td_std,
                     std::int64_t td_count, std::int64_t steps, int last_step);

// The decision for `episode`: its output and reward finite.
Verdict check_decision(const Expected& e, const char* run, int episode, double hlp_output, double hlp_reward);

}  // namespace tdswitch::deploy
