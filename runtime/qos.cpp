#include "runtime/qos.hpp"

#include <stdexcept>

namespace tdswitch::runtime {

std::string_view topic_name(TopicKind kind) {
  switch (kind) {
    case TopicKind::kEpisodeStart:
      return "tdswitch_EpisodeStart";
    case TopicKind::kAgentObservation:
      return "tdswitch_AgentObservation";
    case TopicKind::kAgentCommand:
      return "tdswitch_AgentCommand";
    case TopicKind::kEpisodeReport:
      return "tdswitch_EpisodeReport";
    case TopicKind::kSwitchDecision:
      return "tdswitch_SwitchDecision";
    case TopicKind::kLoopStats:
      return "tdswitch_LoopStats";
    case TopicKind::kEpisodeResult:
      return "tdswitch_EpisodeResult";
  }
  throw std::invalid_argument("topic_name: unknown topic kind");
}

QosProfile topic_profile(TopicKind kind, Pacing pacing, std::chrono::nanoseconds period) {
  QosProfile p;
  switch (kind) {
    case TopicKind::kEpisodeStart:
    case TopicKind::kSwitchDecision:
      p = {.reliable = true, .transient_local = true, .depth = 1};
      break;
    case TopicKind::kEpisodeReport:
    case TopicKind::kEpisodeResult:
      p = {.reliable = true, .transient_local = true, .depth = 64};
      break;
    case TopicKind::kAgentObservation:
    case TopicKind::kAgentCommand:
      p = {.reliable = true, .transient_local = false, .depth = 1};
      if (pacing == Pacing::kRealtime) {
        if (period <= std::chrono::nanoseconds::zero())
          throw std::invalid_argument("qos: real-time pacing needs a period > 0 for the " +
                                      std::string(topic_name(kind)) + " deadline, got " +
                                      std::to_string(period.count()) + " ns");
        p.deadline = period;
      }
      break;
    case TopicKind::kLoopStats:
      p = {.reliable = false, .transient_local = false, .depth = 1};
      break;
  }
  return p;
}

Qos make_qos(const QosProfile& profile) {
  Qos qos;
  dds_qset_reliability(qos.get(), profile.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       to_dds_duration(kReliableMaxBlocking));
  dds_qset_durability(qos.get(), profile.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.depth);
  // What a Cyclone writer keeps for late joiners is durability_service.history (default keep-last
  // 1), not its history: without this a monitor joining late would get 1 EpisodeReport, not 64.
  if (profile.transient_local)
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, profile.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(qos.get(), to_dds_duration(profile.deadline));
  dds_qset_latency_budget(qos.get(), 0);
  // Every type is @final: XCDR1, stated rather than left to each vendor's default (docs/protocol.md).
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

void validate_run_id(std::string_view run) {
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  };
  bool ok = !run.empty() && run.size() <= 64;
  for (const char c : run) ok = ok && allowed(c);
  if (!ok)
    throw std::invalid_argument("run id '" + std::string(run) + "': must be 1-64 characters of A-Z a-z 0-9 . _ -");
}

std::string partition_name(std::string_view run) {
  validate_run_id(run);
  return "tdswitch." + std::string(run);
}

Qos partition_qos(std::string_view run) {
  const std::string name = partition_name(run);
  Qos qos;
  dds_qset_partition1(qos.get(), name.c_str());
  return qos;
}

std::string agent_partition_name(std::string_view run, std::string_view agent) {
  validate_run_id(agent);  // the same characters: no wildcard, no separator
  return partition_name(run) + ".agent." + std::string(agent);
}

Qos agent_partition_qos(std::string_view run, std::string_view agent) {
  const std::string name = agent_partition_name(run, agent);
  Qos qos;
  dds_qset_partition1(qos.get(), name.c_str());
  return qos;
}

Qos watch_all_partitions_qos(std::string_view run) {
  const std::string own = partition_name(run);
  const std::string agents = own + ".agent.*";
  const char* names[] = {own.c_str(), agents.c_str()};
  Qos qos;
  dds_qset_partition(qos.get(), 2, names);
  return qos;
}

}  // namespace tdswitch::runtime
