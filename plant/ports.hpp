#pragma once
// The ports through which the episode driver (Algorithm 1) talks to the agents' controllers and to
// the learning switches. In one process they call the components directly (app/in_process_ports);
// deployed they publish and wait on DDS topics. The driver cannot tell the difference, which is what
// makes an in-process run and a lockstep DDS run byte-identical.
#include <cstdint>
#include <span>

#include "facl/td_stats.hpp"
#include "plant/environment.hpp"

namespace tdswitch::plant {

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

class AgentPort {
 public:
  virtual ~AgentPort() = default;
  virtual void start_episode(const EpisodeStart& start) = 0;
  // Every agent receives its observation and reward; `actions` gets one action per agent (ignored
  // once the episode is over). Hot path: no allocation.
  virtual void exchange(const StepMessage& message, std::span<double> actions) = 0;
  // Each agent's TD statistics of the episode that just ended.
  virtual void finish_episode(int episode, std::span<facl::TdSummary> td) = 0;
};

struct SwitchDecision {
  bool learning_on = false;
  double output = 0.0;  // the HLP actor's output u behind the decision (0 for fixed modes)
};

struct SwitchInput {
  int episode = 0;
  std::span<const facl::TdSummary> td;  // per agent, of this episode
  std::span<const std::uint8_t> learning;  // per agent: was the LLP learning in this episode
  bool period_ends = false;  // the next episode starts a scheduled change
};

class SwitchPort {
 public:
  virtual ~SwitchPort() = default;
  // Decisions for episode 1, before any episode was played.
  virtual void first_decisions(std::span<SwitchDecision> next) = 0;
  // After an episode: each switch's reward (18) for it, and the decisions for the next episode.
  virtual void decide(const SwitchInput& input, std::span<double> rewards, std::span<SwitchDecision> next) = 0;
};

}  // namespace tdswitch::plant
