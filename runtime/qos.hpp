#pragma once
// The QoS of the tdswitch topics, exactly as docs/design.md 8.2 gives them:
//
//   topic             reliability  durability       history       deadline
//   EpisodeStart      reliable     transient-local  keep-last 1   -
//   AgentObservation  reliable     volatile         keep-last 1   = period when real-time
//   AgentCommand      reliable     volatile         keep-last 1   = period when real-time
//   EpisodeReport     reliable     transient-local  keep-last 64  -
//   SwitchDecision    reliable     transient-local  keep-last 1   -
//   LoopStats         best-effort  volatile         keep-last 1   -
//   EpisodeResult     reliable     transient-local  keep-last 64  -   (plant -> monitor)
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
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "runtime/dds.hpp"

namespace tdswitch::runtime {

enum class TopicKind { kEpisodeStart, kAgentObservation, kAgentCommand, kEpisodeReport, kSwitchDecision, kLoopStats,
                       kEpisodeResult };
inline constexpr std::array<TopicKind, 7> kAllTopicKinds{TopicKind::kEpisodeStart,  TopicKind::kAgentObservation,
                                                         TopicKind::kAgentCommand,  TopicKind::kEpisodeReport,
                                                         TopicKind::kSwitchDecision, TopicKind::kLoopStats,
                                                         TopicKind::kEpisodeResult};

enum class Pacing { kLockstep, kRealtime };

std::string_view topic_name(TopicKind kind);  // "tdswitch_EpisodeStart", ...

inline constexpr std::chrono::nanoseconds kNoDeadline = std::chrono::nanoseconds::max();
inline constexpr std::chrono::milliseconds kReliableMaxBlocking{100};

struct QosProfile {
  bool reliable = true;
  bool transient_local = false;
  std::int32_t depth = 1;  // keep-last
  std::chrono::nanoseconds deadline = kNoDeadline;
  bool operator==(const QosProfile&) const = default;
};

// The documented profile of `kind`. Real-time pacing sets deadline = `period` on AgentObservation
// and AgentCommand, and then needs period > 0 (std::invalid_argument otherwise).
QosProfile topic_profile(TopicKind kind, Pacing pacing = Pacing::kLockstep, std::chrono::nanoseconds period = {});

// The profile as a QoS for a topic, reader or writer.
Qos make_qos(const QosProfile& profile);
// The pacing whose QoS an AgentObservation or AgentCommand endpoint uses: real time with the
// deadline QoS only when the run asks for it (deploy.deadline_qos). Without it Cyclone keeps no
// deadline timer per instance: about 5 context switches and 60-90 us less per 100 Hz round trip
// here (docs/results/speed.md); the plant counts its own deadline misses either way.
inline Pacing step_qos_pacing(Pacing pacing, bool deadline_qos) { return deadline_qos ? pacing : Pacing::kLockstep; }

inline Qos topic_qos(TopicKind kind, Pacing pacing = Pacing::kLockstep, std::chrono::nanoseconds period = {}) {
  return make_qos(topic_profile(kind, pacing, period));
}

// Run ids are 1-64 characters of [A-Za-z0-9._-]: they become part of a partition name, where
// * ? [ ] \ would be wildcards, and of the discovery identity, where ':' separates fields.
// std::invalid_argument naming the value and the rule.
void validate_run_id(std::string_view run);
std::string partition_name(std::string_view run);  // "tdswitch.<run>"
Qos partition_qos(std::string_view run);  // for the Publisher and Subscriber of a run
// Per agent: AgentCommand and EpisodeReport travel in "tdswitch.<run>.agent.<agent>", so that the
// permissions of --secure can let only that agent's controller write them (DDS permissions are per
// topic and partition, not per key). The agent follows the run id's rule. Readers of one agent use
// agent_partition_qos; a watcher of every agent (the monitor) also the wildcard "tdswitch.<run>.agent.*".
std::string agent_partition_name(std::string_view run, std::string_view agent);
Qos agent_partition_qos(std::string_view run, std::string_view agent);
Qos watch_all_partitions_qos(std::string_view run);  // "tdswitch.<run>" and "tdswitch.<run>.agent.*"

}  // namespace tdswitch::runtime
