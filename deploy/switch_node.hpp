#pragma once
// tdswitch-switch's node: the switch of one agent, or of the team, behind DDS.
//
//   configure()  joins the run's partition, waits for the plant, makes the endpoints
//   run()        publishes the decision for episode 1, then, each time every served agent's
//                EpisodeReport (the controller's TD statistics) and EpisodeResult (the plant's
//                outcome) of the next episode are in (ReportAggregator), the decision for the one
//                after it with its reward, until the last episode
//   shutdown()   lets the last decisions be acknowledged, stops LoopStats
//
// run() throws when the plant is lost or no report came for idle_timeout_s; a signal ends
// configure() or run() with NodeResult::kInterrupted.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "deploy/node_result.hpp"
#include "deploy/run_membership.hpp"
#include "deploy/report_aggregator.hpp"
#include "deploy/sender_gate.hpp"
#include "plant/environment.hpp"
#include "runtime/dds.hpp"
#include "runtime/discovery.hpp"
#include "switch/switch_policy.hpp"
#include "switch/team.hpp"

namespace tdswitch::deploy {

struct SwitchNodeOptions {
  std::string run;
  int domain = 0;
  std::string unit;                 // the agent, or "team"
  std::vector<std::string> served;  // the agents it decides for
  std::vector<std::string> agents;  // every agent of the game (a report of another is counted)
  std::string process = "tdswitch-switch";
  std::chrono::nanoseconds startup_timeout = std::chrono::seconds(10);
  double idle_timeout_s = 60.0;  // without a report
  int episodes = 0;
  learning_switch::TeamCombine combine{};  // a team's TD summaries into one
  // > 0: resumed from the checkpoint of this episode; the plant holds the decision for the next
  // one already (its own checkpoint), so none is published before the next reports.
  int resume_after = 0;
  runtime::StopToken stop;  // the process's stop request: ends configure() and run()
};

class SwitchNode final {
 public:
  // `schedule` says whether the next episode starts a scheduled change, as the plant's does.
  SwitchNode(SwitchNodeOptions options, learning_switch::SwitchPolicy& policy,
             const plant::EnvironmentSchedule& schedule);
  ~SwitchNode();
  SwitchNode(const SwitchNode&) = delete;
  SwitchNode& operator=(const SwitchNode&) = delete;

  NodeResult configure();
  NodeResult run();
  void shutdown();
  const DropCounters& drops() const { return reports_.drops(); }

 private:
  struct Endpoints;
  void publish(int episode, const learning_switch::Decision& d, double reward);

  SwitchNodeOptions options_;
  learning_switch::SwitchPolicy& policy_;
  const plant::EnvironmentSchedule& schedule_;
  ReportAggregator reports_;
  runtime::ShutdownOnSignal signals_;
  std::unique_ptr<RunMembership> member_;
  std::unique_ptr<Endpoints> endpoints_;
  std::unique_ptr<SenderGate> gate_;  // reports from the served agents' controllers only
  std::string role_;                  // the sender's expected role, reused per report
};

}  // namespace tdswitch::deploy
