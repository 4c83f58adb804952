#pragma once
// tdswitch-plant's node: the DDS side of the plant. The episode driver itself runs in experiments/
// (run_experiment, as `tdswitch run` does) with this node's ports.
//
//   configure()  joins the run's partition, waits for every controller and switch of the run and
//                until their endpoints match ours, then starts LoopStats
//   agents(), switches()   the driver's ports over DDS (deploy/dds_ports)
//   after_episode()        the drop counters into LoopStats (EpisodeResult is the switch port's)
//   shutdown()   stops LoopStats
//
// configure() throws when a peer is missing (naming it) or does not match; a signal ends it with
// NodeResult::kInterrupted, and makes a port's wait throw (interrupted() tells).
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "deploy/dds_ports.hpp"
#include "deploy/node_result.hpp"
#include "deploy/run_membership.hpp"
#include "plant/episode_driver.hpp"
#include "runtime/dds.hpp"

namespace tdswitch::deploy {

struct PlantNodeOptions {
  PlantLinkOptions link;
  int domain = 0;
  std::string process = "tdswitch-plant";
  double startup_timeout_s = 10.0;
  runtime::StopToken stop;  // the process's stop request: ends configure() and the driver's waits
};

class PlantNode final {
 public:
  explicit PlantNode(PlantNodeOptions options);
  ~PlantNode();
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;

  NodeResult configure();
  plant::AgentPort& agents();
  plant::SwitchPort& switches();
  void after_episode();
  // Runs `body` (the episode driver, playing through agents() and switches()): in lockstep with
  // listener delivery its steps are played on Cyclone's receive thread (DdsAgentPort::drive).
  void drive(const std::function<void()>& body);
  void shutdown();

  bool interrupted() const { return signals_.signal_number() != 0; }
  const PortCounters& counters() const;
  const runtime::LoopRecorder& ticks() const;

 private:
  struct Entities;
  void wait_matched(PlantLink& link, std::chrono::nanoseconds timeout);
  PlantNodeOptions options_;
  runtime::ShutdownOnSignal signals_;
  std::unique_ptr<RunMembership> member_;
  std::unique_ptr<Entities> entities_;
};

}  // namespace tdswitch::deploy
