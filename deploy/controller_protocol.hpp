#pragma once
// What a deployed controller does with the plant's messages, without DDS (ControllerNode carries
// them): each EpisodeStart for a newer episode sets the agent's learning flag; each observation of
// its agent is answered with a command (the LLP's action and TD), and after the last step of an
// episode also with the EpisodeReport. A repeated observation (the plant re-sends after 100 ms
// without an answer) is answered with the last command again; an older one, one of another
// episode or one of the wrong size is dropped and counted, one with a non-finite value or an absurd
// reward refused as invalid. An observation of an episode whose
// EpisodeStart has not arrived yet is kept (the last one only) and answered once it has.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "messages/driver_messages.hpp"

namespace tdswitch::deploy {

struct Observation {
  int episode = 0;
  int step = 0;
  msg::StepStatus status = msg::StepStatus::kFirst;
  std::span<const double> values;
  double reward = 0.0;
};

struct Command {
  int episode = 0;
  int step = -1;  // -1: none sent yet
  double action = 0.0;
  double td = 0.0;
};

struct Report {
  int episode = 0;
  int steps = 0;
  facl::TdSummary td;
  bool learning_on = false;
};

// What to send in answer to an observation.
enum class Reply : std::uint8_t {
  kCommand,           // command()
  kCommandAndReport,  // command(), then report(): the episode is over
  kResend,            // command() again: the plant re-sent the observation
  kDrop,              // nothing: stale or of the wrong size (dropped()), or not finite (invalid())
  kDeferred,          // nothing yet: its EpisodeStart is on the way (see replay_deferred)
};

class ControllerProtocol final {
 public:
  // The largest reward magnitude fed to the LLP: far above any game's (the configuration bounds each
  // hallway reward term to 1e9, a territory reward to the field's size). A larger finite reward (a
  // rogue publisher's 1e308) is invalid like a NaN: it would overflow the critic to infinity, and
  // every TD after it to NaN.
  static constexpr double kMaxReward = 1e12;

  // `observation_size`: the game's observation length for one agent.
  ControllerProtocol(controllers::LlpAgent& agent, int observation_size);

  // An EpisodeStart that names this agent's learning flag; an older or repeated one is ignored
  // (false).
  bool start(int episode, bool learning);
  Reply observe(const Observation& o);
  // The kept observation, once its episode has started: its reply. Call after start().
  std::optional<Reply> replay_deferred();

  const Command& command() const { return command_; }
  const Report& report() const { return report_; }
  int started() const { return started_; }
  int reported() const { return reported_; }
  std::uint64_t dropped() const { return dropped_; }
  // NaN or infinite values, a NaN, infinite or larger than kMaxReward reward, an unknown status.
  std::uint64_t invalid() const { return invalid_; }

 private:
  Reply handle(const Observation& o);

  controllers::LlpAgent& agent_;
  std::size_t size_;
  int started_ = 0;     // the last episode started
  bool learning_ = false;
  int last_step_ = -1;  // of episode started_
  int reported_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t invalid_ = 0;
  Command command_;
  Report report_;
  bool have_deferred_ = false;
  Observation deferred_;
  std::vector<double> deferred_values_;  // sized once: a deferred observation costs no allocation
};

}  // namespace tdswitch::deploy
