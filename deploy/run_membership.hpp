#pragma once
// A node's membership of a run: its participant, named by its role ("plant", "controller/<agent>",
// "switch/<unit>"), and the discovery barrier over the run's partition. Every node joins so.
#include <chrono>
#include <span>
#include <string>

#include "runtime/dds.hpp"
#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"

namespace tdswitch::deploy {

struct RunMembership {
  RunMembership(const std::string& run, const std::string& role, int domain)
      : participant(runtime::participant_options(run, role, domain)), barrier(participant, run) {}

  // Until every one of `peers` is present: false when a signal came first (routed here from
  // `signals`); throws runtime::DiscoveryTimeout naming the missing ones after `timeout`.
  bool wait_for(runtime::ShutdownOnSignal& signals, std::span<const std::string> peers,
                std::chrono::nanoseconds timeout) {
    signals.notify(barrier.waitset());
    return barrier.wait_for(peers, timeout);
  }

  runtime::Participant participant;
  runtime::DiscoveryBarrier barrier;
};

}  // namespace tdswitch::deploy
