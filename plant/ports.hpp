#pragma once
// The ports through which the episode driver (Algorithm 1) talks to the agents' controllers and to
// the learning switches. In one process they call the components directly (experiments/in_process_ports);
// deployed they publish and wait on DDS topics. The driver cannot tell the difference, which is what
// makes an in-process run and a lockstep DDS run byte-identical.
#include <span>

#include "facl/td_stats.hpp"
#include "messages/driver_messages.hpp"
#include "plant/environment.hpp"

namespace tdswitch::plant {

// The messages are the shared vocabulary (messages/driver_messages.hpp); the plant names them as its own.
using msg::AgentResult;
using msg::episode_over;
using msg::EpisodeStart;
using msg::StepMessage;
using msg::StepStatus;
using msg::SwitchDecision;
using msg::SwitchInput;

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

class SwitchPort {
 public:
  virtual ~SwitchPort() = default;
  // Decisions for episode 1, before any episode was played.
  virtual void first_decisions(std::span<SwitchDecision> next) = 0;
  // After an episode: each switch's reward (18) for it, and the decisions for the next episode.
  virtual void decide(const SwitchInput& input, std::span<double> rewards, std::span<SwitchDecision> next) = 0;
};

}  // namespace tdswitch::plant
