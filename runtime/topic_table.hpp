#pragma once
// The wire contract's topics as data, without any vendor header: name, IDL type name and QoS
// policy values of each topic (docs/design.md 8.2, docs/protocol.md), and the partition names.
// runtime/qos builds Cyclone's QoS from it; the Fast DDS controller (deploy/fastdds) builds its
// own from it too, so the two vendors cannot drift apart. Header-only: tdswitch_topic_table.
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
// Transient-local topics keep the same depth for late joiners (durability_service.history).
// Reliable writers block at most kReliableMaxBlocking on full resources.
#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tdswitch::runtime {

enum class TopicKind { kEpisodeStart, kAgentObservation, kAgentCommand, kEpisodeReport, kSwitchDecision, kLoopStats,
                       kEpisodeResult };

enum class Pacing { kLockstep, kRealtime };

inline constexpr std::chrono::nanoseconds kNoDeadline = std::chrono::nanoseconds::max();
inline constexpr std::chrono::milliseconds kReliableMaxBlocking{100};

// One topic of the contract. `deadline_in_realtime`: in real time (with deploy.deadline_qos) the
// deadline QoS is the game's period; otherwise, and on every other topic, there is none.
struct TopicSpec {
  TopicKind kind;
  std::string_view name;       // the DDS topic name
  std::string_view type_name;  // the IDL's fully qualified type name, as both vendors register it
  bool reliable;
  bool transient_local;
  std::int32_t depth;  // keep-last
  bool deadline_in_realtime;
};

inline constexpr std::array<TopicSpec, 7> kTopicTable{{
    {TopicKind::kEpisodeStart, "tdswitch_EpisodeStart", "tdswitch::msg::EpisodeStart", true, true, 1, false},
    {TopicKind::kAgentObservation, "tdswitch_AgentObservation", "tdswitch::msg::AgentObservation", true, false, 1,
     true},
    {TopicKind::kAgentCommand, "tdswitch_AgentCommand", "tdswitch::msg::AgentCommand", true, false, 1, true},
    {TopicKind::kEpisodeReport, "tdswitch_EpisodeReport", "tdswitch::msg::EpisodeReport", true, true, 64, false},
    {TopicKind::kSwitchDecision, "tdswitch_SwitchDecision", "tdswitch::msg::SwitchDecision", true, true, 1, false},
    {TopicKind::kLoopStats, "tdswitch_LoopStats", "tdswitch::msg::LoopStats", false, false, 1, false},
    {TopicKind::kEpisodeResult, "tdswitch_EpisodeResult", "tdswitch::msg::EpisodeResult", true, true, 64, false},
}};

inline constexpr std::array<TopicKind, kTopicTable.size()> kAllTopicKinds = [] {
  std::array<TopicKind, kTopicTable.size()> kinds{};
  for (std::size_t i = 0; i < kTopicTable.size(); ++i) kinds[i] = kTopicTable[i].kind;
  return kinds;
}();

// The table is in TopicKind's order (checked here, at compile time).
constexpr const TopicSpec& topic_spec(TopicKind kind) { return kTopicTable[static_cast<std::size_t>(kind)]; }
static_assert([] {
  for (std::size_t i = 0; i < kTopicTable.size(); ++i)
    if (static_cast<std::size_t>(kTopicTable[i].kind) != i) return false;
  return true;
}());

constexpr std::string_view topic_name(TopicKind kind) { return topic_spec(kind).name; }  // "tdswitch_EpisodeStart", ...

// A topic's QoS policy values, as the vendors' QoS builders take them.
struct QosProfile {
  bool reliable = true;
  bool transient_local = false;
  std::int32_t depth = 1;  // keep-last
  std::chrono::nanoseconds deadline = kNoDeadline;
  bool operator==(const QosProfile&) const = default;
};

// The table's profile of `kind`. Real-time pacing sets deadline = `period` where the table says so,
// and then needs period > 0 (std::invalid_argument otherwise).
inline QosProfile topic_profile(TopicKind kind, Pacing pacing = Pacing::kLockstep, std::chrono::nanoseconds period = {}) {
  const TopicSpec& spec = topic_spec(kind);
  QosProfile p{.reliable = spec.reliable, .transient_local = spec.transient_local, .depth = spec.depth};
  if (spec.deadline_in_realtime && pacing == Pacing::kRealtime) {
    if (period <= std::chrono::nanoseconds::zero())
      throw std::invalid_argument("qos: real-time pacing needs a period > 0 for the " + std::string(spec.name) +
                                  " deadline, got " + std::to_string(period.count()) + " ns");
    p.deadline = period;
  }
  return p;
}

// The pacing whose QoS an AgentObservation or AgentCommand endpoint uses: real time with the
// deadline QoS only when the run asks for it (deploy.deadline_qos). Without it Cyclone keeps no
// deadline timer per instance: about 5 context switches and 60-90 us less per 100 Hz round trip
// here (docs/results/speed.md); the plant counts its own deadline misses either way.
inline Pacing step_qos_pacing(Pacing pacing, bool deadline_qos) { return deadline_qos ? pacing : Pacing::kLockstep; }

// Run ids are 1-64 characters of [A-Za-z0-9._-]: they become part of a partition name, where
// * ? [ ] \ would be wildcards, and of the discovery identity, where ':' separates fields.
// std::invalid_argument naming the value and the rule.
inline void validate_run_id(std::string_view run) {
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  };
  bool ok = !run.empty() && run.size() <= 64;
  for (const char c : run) ok = ok && allowed(c);
  if (!ok)
    throw std::invalid_argument("run id '" + std::string(run) + "': must be 1-64 characters of A-Z a-z 0-9 . _ -");
}

// Isolation: every publisher and subscriber of a run is in the partition "tdswitch.<run>", so runs
// on one machine never see each other's data.
inline std::string partition_name(std::string_view run) {
  validate_run_id(run);
  return "tdswitch." + std::string(run);
}

// Per agent: AgentObservation, AgentCommand and EpisodeReport travel in
// "tdswitch.<run>.agent.<agent>", so that the permissions of --secure can let only that agent's
// controller write them (DDS permissions are per topic and partition, not per key). The agent
// follows the run id's rule.
inline std::string agent_partition_name(std::string_view run, std::string_view agent) {
  validate_run_id(agent);  // the same characters: no wildcard, no separator
  return partition_name(run) + ".agent." + std::string(agent);
}

}  // namespace tdswitch::runtime
