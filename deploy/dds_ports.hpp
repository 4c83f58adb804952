#pragma once
// The episode driver's ports over DDS (docs/design.md 8.1, one episode driver, two transports): the plant
// runs the same EpisodeDriver as `tdswitch run`, and these ports publish its messages and wait for
// the controllers' and switches' answers.
//
//   DdsAgentPort::start_episode   -> EpisodeStart (transient-local: a late joiner gets it at once)
//   DdsAgentPort::exchange        -> AgentObservation per agent, then waits for each agent's
//                                    AgentCommand with the same run, episode and step
//   DdsAgentPort::finish_episode  <- EpisodeReport per agent (TD mean, std, count)
//   DdsSwitchPort::decide         -> EpisodeResult per agent (the outcome only the plant knows: the
//                                    switches read it, and tdswitch-monitor)
//   DdsSwitchPort::first_decisions / decide <- SwitchDecision per agent for the next episode
//
// Bad samples are dropped and counted per reason (DropCounters), never applied: a sample from a
// writer whose participant does not hold the sender's role ("foreign_writer", SenderGate), of
// another run ("wrong_run"), of an episode or step already done ("stale") or not reached yet
// ("future": a report or decision sent before the plant reached the end of its episode counts so
// too), a second one for what was taken ("duplicate"), of an agent the game does not have, and a
// NaN, infinite or out-of-range value ("invalid"; a report whose td_count exceeds the episode's
// steps, too). In lockstep the port keeps waiting
// for a valid command until the step timeout, then throws naming the agent (and, when discovery
// already lost it, "lost participant"); an unanswered observation is re-sent every 100 ms (the
// controller answers a repeated one with its last command), so a sample lost in the match handshake
// costs a delay, not the run. In real time the port ticks at the game's period on absolute
// deadlines: a command that is not in one period after its observation was published is a counted
// deadline miss and the agent's last command is held (a late wake-up of the plant counts as
// lateness and missed periods instead).
//
// Plant delivery (lockstep; PlantLinkOptions::listener_delivery). DdsAgentPort::drive runs the
// episode driver on a DriverFiber. Each exchange publishes the step's observations and suspends the
// fiber; the listener on the command readers (Cyclone's receive thread) takes the commands and, with
// the last one, resumes the fiber there: the next game step is played and published without waking
// the plant's thread. The plant's thread supervises: it re-sends, names a timeout and ends the run
// on a signal, as the waitset path does, and it runs everything between the steps (reports,
// decisions, files), since those block on waitsets. Same samples in the same order: the run is
// byte-identical to the waitset path and to an in-process run.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "deploy/driver_fiber.hpp"
#include "deploy/drop_counters.hpp"
#include "deploy/sender_gate.hpp"
#include "plant/ports.hpp"
#include "runtime/discovery.hpp"
#include "runtime/loop_stats.hpp"
#include "runtime/timing_series.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {

struct PlantLinkOptions {
  std::string run;
  runtime::Pacing pacing = runtime::Pacing::kLockstep;
  std::chrono::nanoseconds period{0};  // the game's dt; the tick in real time
  std::chrono::nanoseconds step_timeout = std::chrono::seconds(2);  // lockstep: for one step's commands
  std::chrono::nanoseconds episode_timeout = std::chrono::seconds(5);  // reports and decisions
  std::vector<std::string> agents;  // in the game's order
  std::vector<std::string> units;   // switch units: the agents, or {"team"}
  int observation_size = 0;
  double action_min = -1.0;
  double action_max = 1.0;
  bool deadline_qos = false;  // real time: the DDS deadline QoS on the step path (runtime::step_qos_pacing)
  bool listener_delivery = false;  // lockstep: play each step on the receive thread (deploy.plant_delivery)
};

// LoopStats publishes the loop's share (steps, deadline misses, missed periods); summary.json all.
struct PortCounters : runtime::LoopCounters {
  DropCounters drops;       // per reason; summary.json "dds"."dropped"
  std::uint64_t resent = 0;  // lockstep: observations re-sent after 100 ms without answer
};

// The DDS entities of the plant; both ports use them. Must not outlive the participant.
class PlantLink final {
 public:
  PlantLink(const runtime::Participant& participant, runtime::DiscoveryBarrier& barrier, PlantLinkOptions options);

  // Until every controller and switch has matched our endpoints; false after `timeout`.
  bool wait_matched(std::chrono::nanoseconds timeout);

  const PlantLinkOptions& options() const { return options_; }
  PortCounters& counters() { return counters_; }
  const PortCounters& counters() const { return counters_; }
  // Real time: the ticks' period, lateness, execution and command round trip.
  const runtime::LoopRecorder& ticks() const { return ticks_; }
  // For ShutdownOnSignal::notify: a signal ends a wait of the ports.
  runtime::WaitSet& commands_waitset() { return commands_; }
  runtime::WaitSet& reports_waitset() { return reports_; }
  runtime::WaitSet& decisions_waitset() { return decisions_; }
  runtime::WaitSet& driver_waitset() { return driver_; }

 private:
  friend class DdsAgentPort;
  friend class DdsSwitchPort;
  // The roles (of `pending`) that discovery no longer sees.
  std::string lost_roles(const std::vector<std::string>& roles);
  // Between episodes: waits on `waitset` until `take` returns true (nothing owed), for at most
  // `timeout`. Per agent, `pending` says who still owes and `roles` which role owes it. A lost peer
  // that still owes ends the wait at once; at the timeout the error names who owes ("no <what> from
  // ...") or a lost peer.
  void await_all(runtime::WaitSet& waitset, std::chrono::nanoseconds timeout, int episode, const char* what,
                 const std::vector<std::uint8_t>& pending, const std::vector<std::string>& roles,
                 const std::function<bool()>& take, const std::function<bool()>& arrived);
  // Between the steps of an episode: a report or decision that is there already was sent before
  // the plant reached the end of the episode. Dropped and counted ("future", or "stale").
  void drop_early();
  // Listener delivery: a port about to block on a waitset first moves the driver's fiber back to
  // the plant's thread (Cyclone's receive thread must not block: it delivers what the port awaits).
  void to_plant_thread();
  DriverFiber* fiber_ = nullptr;         // while DdsAgentPort::drive runs one
  bool fiber_on_receive_thread_ = false;  // set by whoever resumes the fiber

  int episode_ = 0;  // the episode being played
  int decided_ = 0;  // the last episode whose decisions were taken
  std::vector<std::string> controller_roles_;  // per agent: "controller/<agent>"
  std::vector<std::string> switch_roles_;      // per agent: "switch/<agent>" or "switch/team"
  // Real time, every tick: a signal ends the run now, and so does a controller or switch that
  // discovery lost (dead, or stalled past its lease), named at once rather than at the episode end.
  void check_tick(int episode, int step);
  std::vector<std::string> peer_roles_;  // every controller and switch of the run

  PlantLinkOptions options_;
  runtime::DiscoveryBarrier& barrier_;
  runtime::Publisher publisher_;
  runtime::Subscriber subscriber_;
  runtime::Topic<tdswitch_msg_EpisodeStart> start_topic_;
  runtime::Topic<tdswitch_msg_AgentObservation> observation_topic_;
  runtime::Topic<tdswitch_msg_AgentCommand> command_topic_;
  runtime::Topic<tdswitch_msg_EpisodeReport> report_topic_;
  runtime::Topic<tdswitch_msg_SwitchDecision> decision_topic_;
  runtime::Topic<tdswitch_msg_EpisodeResult> result_topic_;
  runtime::Writer<tdswitch_msg_EpisodeStart> start_writer_;
  runtime::Writer<tdswitch_msg_EpisodeResult> result_writer_;
  // Per agent, in the game's order, in its partition (runtime::agent_partition_qos): its
  // observation writer, and its command and report readers. A controller thus receives only its own
  // agent's observations (one wake-up per step, not one per agent). A sample is taken only from its
  // own agent's readers, and one keyed for another agent is dropped (unknown_agent): with --secure
  // only that agent's controller may write in its partition.
  struct AgentReaders {
    AgentReaders(const runtime::Participant& participant, const PlantLinkOptions& o, const std::string& agent,
                 const runtime::Topic<tdswitch_msg_AgentObservation>& observations_topic,
                 const runtime::Topic<tdswitch_msg_AgentCommand>& commands_topic,
                 const runtime::Topic<tdswitch_msg_EpisodeReport>& reports_topic);
    runtime::Publisher publisher;
    runtime::Subscriber subscriber;
    runtime::Writer<tdswitch_msg_AgentObservation> observations;
    runtime::Reader<tdswitch_msg_AgentCommand> commands;
    runtime::Reader<tdswitch_msg_EpisodeReport> reports;
  };
  std::vector<std::unique_ptr<AgentReaders>> agent_readers_;
  runtime::Reader<tdswitch_msg_SwitchDecision> decision_reader_;
  runtime::WaitSet commands_;
  runtime::WaitSet reports_;
  runtime::WaitSet decisions_;
  runtime::GuardCondition wake_plant_;  // the fiber wants the plant's thread, or ended
  runtime::WaitSet driver_;             // wake_plant_ and the shutdown guard
  PortCounters counters_;
  SenderGate gate_;
  runtime::LoopRecorder ticks_;
};

class DdsAgentPort final : public plant::AgentPort {
 public:
  explicit DdsAgentPort(PlantLink& link);
  void start_episode(const plant::EpisodeStart& start) override;
  void exchange(const plant::StepMessage& message, std::span<double> actions) override;
  void finish_episode(int episode, std::span<facl::TdSummary> td) override;

  // Runs `body`, which plays episodes through this port, and returns when it does (rethrowing what
  // it threw). Lockstep with listener_delivery: on a DriverFiber, as described above; otherwise
  // body() on this thread.
  void drive(const std::function<void()>& body);

 private:
  void publish_observations(const plant::StepMessage& m, bool only_pending);
  // The steps of exchange(). Real time: sleeps to the step's period, returns the commands' deadline.
  std::int64_t wait_for_period();
  void exchange_on_fiber(const plant::StepMessage& m, std::span<double> actions);  // listener delivery
  // Lockstep: until every command is in (resending to the pending ones), or the step timeout throws.
  void await_commands(const plant::StepMessage& m, std::span<double> actions);
  // Real time: until every command is in, or the deadline, where each missing one holds its last action.
  void await_commands_until(const plant::StepMessage& m, std::span<double> actions, std::int64_t deadline,
                            std::int64_t sent);
  void hold_missing_commands(const plant::StepMessage& m, std::span<double> actions);
  void note_round_trip(const plant::StepMessage& m, std::int64_t sent);  // and checks the tick
  // Takes and validates the step's commands into `actions`; true once every agent's is in.
  bool take_commands(const plant::StepMessage& m, std::span<double> actions);
  // The lockstep step timeout's error, naming who did not answer (or who discovery lost).
  std::string step_timeout_error(const plant::StepMessage& m);
  // Listener delivery.
  enum class FiberState { kRunning, kAwaitingCommands, kWantsPlantThread, kDone };
  void on_commands();                        // the listener: Cyclone's receive thread
  void run_fiber(bool on_receive_thread);    // resumes the fiber, serves it until it waits
  std::string supervise_step(std::chrono::steady_clock::time_point now);  // under mutex_: a failure, or ""
  std::mutex mutex_;                   // state_ and, while kAwaitingCommands, the step's fields
  FiberState state_ = FiberState::kRunning;
  const plant::StepMessage* message_ = nullptr;  // the step the fiber waits on
  std::span<double> actions_;
  std::chrono::steady_clock::time_point awaiting_since_, last_send_;
  std::string failure_;                // set by the supervisor: exchange() throws it in the fiber
  std::unique_ptr<runtime::Listener> listener_;

  PlantLink& link_;
  std::vector<std::string> roles_;  // "controller/<agent>"
  size_t left_ = 0;                 // of the step's commands, still to come
  std::vector<std::uint8_t> pending_;
  std::vector<double> held_;  // real time: the last valid action per agent
  std::int64_t next_deadline_ns_ = 0;
  int last_step_ = 0;  // of the episode being played: a report's td_count is at most this
};

class DdsSwitchPort final : public plant::SwitchPort {
 public:
  explicit DdsSwitchPort(PlantLink& link);
  void first_decisions(std::span<plant::SwitchDecision> next) override;
  void decide(const plant::SwitchInput& input, std::span<double> rewards, std::span<plant::SwitchDecision> next) override;

 private:
  void wait_decisions(int episode, std::span<double> rewards, std::span<plant::SwitchDecision> next);
  PlantLink& link_;
};

}  // namespace tdswitch::deploy
