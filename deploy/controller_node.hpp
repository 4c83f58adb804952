#pragma once
// tdswitch-controller's node: one agent's LLP behind DDS (ControllerProtocol carries the logic).
//
//   configure()  joins the run's partition, waits for the plant, makes the endpoints and waits
//                until the plant subscribes to commands
//   run()        answers every AgentObservation of the agent with an AgentCommand, inside a
//                data-available listener, until the last episode's EpisodeReport is out
//   shutdown()   stops the listener, lets the last samples be acknowledged, stops LoopStats
//
// run() throws when the plant is lost or silent for idle_timeout_s; a signal ends configure() or
// run() with NodeResult::kInterrupted.
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "controllers/llp_agent.hpp"
#include "deploy/controller_protocol.hpp"
#include "deploy/node_result.hpp"
#include "deploy/run_membership.hpp"
#include "deploy/sender_gate.hpp"
#include "runtime/dds.hpp"
#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"

namespace tdswitch::deploy {

struct ControllerNodeOptions {
  std::string run;
  int domain = 0;
  std::string agent;
  std::string process = "tdswitch-controller";  // LoopStats' process name
  runtime::Pacing pacing = runtime::Pacing::kLockstep;
  std::chrono::nanoseconds period{0};  // the game's dt: the real-time deadline
  std::chrono::nanoseconds startup_timeout = std::chrono::seconds(10);
  double idle_timeout_s = 30.0;  // without an observation
  int episodes = 0;
  int observation_size = 0;
  bool deadline_qos = false;  // real time: the DDS deadline QoS on the step path (runtime::step_qos_pacing)
  runtime::StopToken stop;  // the process's stop request: ends configure() and run()
};

class ControllerNode final {
 public:
  ControllerNode(ControllerNodeOptions options, controllers::LlpAgent& agent);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  NodeResult configure();
  NodeResult run();
  void shutdown();
  const ControllerProtocol& protocol() const { return protocol_; }
  ControllerProtocol& protocol() { return protocol_; }  // before configure(): resume, checkpoint hook

 private:
  struct Endpoints;
  void process();  // takes what arrived and answers it; from the listener or before it is set
  void act(Reply reply);

  ControllerNodeOptions options_;
  ControllerProtocol protocol_;
  std::mutex mutex_;  // protocol_ and last_seen_: the listener's thread and run()'s
  std::chrono::steady_clock::time_point last_seen_ = std::chrono::steady_clock::now();
  runtime::ShutdownOnSignal signals_;
  std::unique_ptr<RunMembership> member_;
  std::unique_ptr<Endpoints> endpoints_;
  std::unique_ptr<SenderGate> gate_;  // the plant's writers only; used under mutex_
  std::unique_ptr<runtime::Listener> listener_;  // last: unset before the readers go
};

}  // namespace tdswitch::deploy
