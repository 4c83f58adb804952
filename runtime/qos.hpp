#pragma once
// The QoS of the tdswitch topics as Cyclone QoS objects, built from the one DDS-free table of
// runtime/topic_table.hpp (names, policy values, partitions), which the Fast DDS controller uses too.
//
// The same profile serves the topic, its writers and its readers, so offered and requested QoS
// always match. Transient-local profiles also set durability_service.history to the same keep-last
// depth: that, not the history, is what a Cyclone writer keeps for late joiners. Every profile sets
// latency_budget 0: a budget > 0 makes a Cyclone writer batch asynchronously (docs/middleware-notes.md 5). Reliable
// writers block at most 100 ms on full resources (keep-last writers in practice never do).
//
// Isolation: every publisher and subscriber of a run is in the partition "tdswitch.<run id>", so
// runs on one machine never see each other's data (built-in discovery topics are not partitioned:
// discovery.hpp filters those by run).
#include <chrono>
#include <string_view>

#include "runtime/dds.hpp"
#include "runtime/topic_table.hpp"

namespace tdswitch::runtime {

// The profile as a QoS for a topic, reader or writer.
Qos make_qos(const QosProfile& profile);

inline Qos topic_qos(TopicKind kind, Pacing pacing = Pacing::kLockstep, std::chrono::nanoseconds period = {}) {
  return make_qos(topic_profile(kind, pacing, period));
}

Qos partition_qos(std::string_view run);  // for the Publisher and Subscriber of a run
// Readers of one agent use agent_partition_qos; a watcher of every agent (the monitor) also the
// wildcard "tdswitch.<run>.agent.*".
Qos agent_partition_qos(std::string_view run, std::string_view agent);
Qos watch_all_partitions_qos(std::string_view run);  // "tdswitch.<run>" and "tdswitch.<run>.agent.*"

}  // namespace tdswitch::runtime
