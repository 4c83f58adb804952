#pragma once
// A node's membership of a run: its participant, named by its role ("plant", "controller/<agent>",
// "switch/<unit>"), and the discovery barrier over the run's partition. Every node joins so.
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <span>
#include <string>

#include "runtime/dds.hpp"
#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"

namespace tdswitch::deploy {

struct RunMembership {
  RunMembership(const std::string& run, const std::string& role, int domain)
      : role(role), participant(runtime::participant_options(run, role, domain)), barrier(participant, run) {}

  // Until every one of `peers` is present: false when a signal came first (routed here from
  // `signals`); throws runtime::DiscoveryTimeout naming the missing ones after `timeout`, and
  // std::runtime_error naming the role when two participants claim one of `peers` or this node's
  // own role: samples are bound to the first participant of a role (SenderGate), so a claimant that
  // is there before the genuine node must stop the run rather than be bound.
  bool wait_for(runtime::ShutdownOnSignal& signals, std::span<const std::string> peers,
                std::chrono::nanoseconds timeout) {
    signals.notify(barrier.waitset());
    if (!barrier.wait_for(peers, timeout)) return false;
    refuse_claimed_twice(peers);
    return true;
  }

  // "There before" is seen only through discovery, in no fixed order: the peers may all be found
  // before a claimant that was there first. So a node looks again until kClaimSettle after its
  // participant was created, by which time every participant that was already there has announced
  // itself several times (SPDP every 250 ms in the embedded config). Called once the endpoints are
  // made and matched (nothing is bound before the first sample), so that the wait overlaps theirs.
  // False when a signal came first.
  bool settle_claims(std::span<const std::string> peers) {
    for (;;) {
      refuse_claimed_twice(peers);
      const auto left = created_ + kClaimSettle - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) return true;
      if (barrier.waitset().wait(left).shutdown) return false;
    }
  }

  // Throws (as wait_for) if two participants now claim this node's role or one of `peers`.
  void refuse_claimed_twice(std::span<const std::string> peers) {
    barrier.update();
    std::string twice;
    for (const auto& r : barrier.duplicated_roles())
      if (r == role || std::find(peers.begin(), peers.end(), r) != peers.end()) twice += (twice.empty() ? "" : ", ") + r;
    if (!twice.empty())
      throw std::runtime_error("more than one participant claims " + twice + " in run " + barrier.run() +
                               ": refusing to bind its samples to either");
  }

  // 4 SPDP intervals of the embedded config: a host stall of a few hundred ms (seen on CI VMs)
  // still leaves an announcement inside it.
  static constexpr std::chrono::seconds kClaimSettle{1};

  std::string role;
  runtime::Participant participant;
  runtime::DiscoveryBarrier barrier;

 private:
  std::chrono::steady_clock::time_point created_ = std::chrono::steady_clock::now();
};

}  // namespace tdswitch::deploy
