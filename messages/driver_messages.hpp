#pragma once
// The vocabulary of the episode driver (Algorithm 1): what the plant says to the controllers and
// switches and what they answer, whatever carries it (direct calls in one process, DDS topics
// deployed). Header-only and free of DDS, so that a controller or a switch can speak it without
// linking the plant. The ports that carry these messages are plant/ports.hpp.
#include <cstdint>
#include <span>

#include "facl/td_stats.hpp"
#include "messages/environment.hpp"

namespace tdswitch::msg {

// Each episode's TD statistics (mean (16), standard deviation (17), count): the switch's input.
using facl::TdSummary;

enum class StepStatus : std::uint8_t {
  kFirst,     // the first observation of an episode: no reward, no transition yet
  kRunning,   // a transition happened, the episode goes on
  kTerminal,  // the last transition, terminal for the critic (V_t+1 = 0)
  kTimeout,   // the last transition, the horizon was reached: the critic bootstraps
};

inline bool episode_over(StepStatus s) { return s == StepStatus::kTerminal || s == StepStatus::kTimeout; }

struct EpisodeStart {
  int episode = 0;
  const Environment* environment = nullptr;
  bool environment_changed = false;  // a scheduled change takes effect with this episode
  std::span<const std::uint8_t> learning;  // per agent: is the LLP learning in this episode
};

struct StepMessage {
  int episode = 0;
  int step = 0;  // 0 for the first observation
  StepStatus status = StepStatus::kFirst;
  std::span<const double> observations;  // agent-major
  std::span<const double> rewards;  // of the transition into these observations; zeros when first
};

struct SwitchDecision {
  bool learning_on = false;
  double output = 0.0;  // the HLP actor's output u behind the decision (0 for fixed modes)
};

// One agent's episode as only the plant knows it: the game's outcome for that agent.
struct AgentResult {
  bool success = false;
  double success_ratio = 0.0;  // over the driver's window (fewer episodes at the start)
  double episode_return = 0.0;
};

struct SwitchInput {
  int episode = 0;
  std::span<const TdSummary> td;  // per agent, of this episode
  std::span<const std::uint8_t> learning;  // per agent: was the LLP learning in this episode
  std::span<const AgentResult> results;  // per agent: the outcome (deployed, the plant publishes it)
  const char* outcome = "";  // the episode's outcome name (plant::outcome_name)
  int steps = 0;
  bool period_ends = false;  // the next episode starts a scheduled change
};

}  // namespace tdswitch::msg
