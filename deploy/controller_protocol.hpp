#pragma once
// What a deployed controller does with the plant's messages, without DDS (ControllerNode carries
// them). It accepts only what the protocol expects next:
//   - EpisodeStart of the next episode (started() + 1), once the current one is reported: it sets
//     the agent's learning flag for that episode. A repeated or older one is "stale" (or
//     "duplicate"), one further ahead or one that arrives mid-episode is "future": neither moves
//     the episode on nor changes the learning flag.
//   - The observation of the next step (0 with status kFirst, then 1, 2, ...) of the episode that
//     started: answered with a command (the LLP's action and TD), after the last step of an episode
//     also with the EpisodeReport. A repeated observation (the plant re-sends after 100 ms without
//     an answer) is answered with the last command again; an older one is "stale", one that skips
//     a step "future", one of the wrong size or with NaN/inf values or a reward beyond kMaxReward "invalid". An observation of
//     the next episode whose EpisodeStart has not arrived yet is kept (the last one only) and
//     answered once it has.
// Every drop is counted per reason (drops()).
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "deploy/drop_counters.hpp"
#include "messages/driver_messages.hpp"

namespace tdswitch::deploy {

// Both controllers (Cyclone's and Fast DDS's) read EpisodeStart and AgentObservation with this
// keep-last depth, deeper than the topics' 1 (history is not request-offered, so it still matches):
// a burst of foreign samples on an instance must not push out the plant's before they are refused.
inline constexpr std::int32_t kControllerReaderDepth = 8;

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

  // `observation_size`: the game's observation length for one agent. `steps_may_skip`: real time,
  // where the plant ticks on without a late answer and a lost observation leaves a gap; in
  // lockstep the plant never skips a step, so a gap is refused.
  ControllerProtocol(controllers::LlpAgent& agent, int observation_size, bool steps_may_skip = false);

  // An EpisodeStart that names this agent's learning flag; false (counted, ignored) unless it is
  // the next episode's and the current one is over.
  bool start(int episode, bool learning);
  // A controller resumed from its checkpoint of `episode`: that episode counts as started and
  // reported, so the plant's next EpisodeStart is episode + 1.
  void resume_after(int episode) { started_ = reported_ = episode; }
  // Called once per episode, when its last step was answered (before the report goes out): the
  // agent is then between episodes, which is when a checkpoint may be taken.
  void on_reported(std::function<void(int)> callback) { on_reported_ = std::move(callback); }
  Reply observe(const Observation& o);
  // The kept observation, once its episode has started: its reply. Call after start().
  std::optional<Reply> replay_deferred();

  const Command& command() const { return command_; }
  const Report& report() const { return report_; }
  int started() const { return started_; }
  int reported() const { return reported_; }
  std::uint64_t dropped() const { return drops_.stale_total(); }  // wrong run, episode or step
  std::uint64_t invalid() const { return drops_.invalid; }  // NaN/inf values or reward, bad status or size
  // Per reason; the node adds what it drops before the protocol sees it (wrong run, foreign writer).
  DropCounters& drops() { return drops_; }
  const DropCounters& drops() const { return drops_; }

 private:
  Reply handle(const Observation& o);

  controllers::LlpAgent& agent_;
  std::size_t size_;
  int started_ = 0;     // the last episode started
  bool learning_ = false;
  int last_step_ = -1;  // of episode started_
  bool steps_may_skip_ = false;
  int reported_ = 0;
  DropCounters drops_;
  Command command_;
  Report report_;
  bool have_deferred_ = false;
  Observation deferred_;
  std::vector<double> deferred_values_;  // sized once: a deferred observation costs no allocation
  std::function<void(int)> on_reported_;
};

}  // namespace tdswitch::deploy
