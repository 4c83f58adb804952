#include "deploy/fastdds/fastdds_qos.hpp"

#include <algorithm>

#include "deploy/controller_protocol.hpp"

namespace tdswitch::deploy::fastdds {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using runtime::QosProfile;
using runtime::TopicKind;

namespace {

Duration_t duration(std::chrono::nanoseconds d) {
  if (d == runtime::kNoDeadline) return eprosima::fastrtps::c_TimeInfinite;
  return Duration_t(static_cast<int32_t>(d.count() / 1000000000), static_cast<uint32_t>(d.count() % 1000000000));
}

// The policies a writer and a reader share.
template <class Qos>
void set_common(Qos& q, const QosProfile& p) {
  q.reliability().kind = p.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = duration(runtime::kReliableMaxBlocking);
  q.durability().kind = p.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = p.depth;
  q.resource_limits().max_instances = 64;
  q.resource_limits().max_samples_per_instance = std::max(p.depth, 1);
  q.resource_limits().max_samples = 5000 * std::max(p.depth, 1);
  q.resource_limits().allocated_samples = std::max(p.depth, 1);
  q.deadline().period = duration(p.deadline);
  q.latency_budget().duration = Duration_t(0, 0);
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  q.ownership().kind = dds::SHARED_OWNERSHIP_QOS;
  q.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  q.lifespan().duration = eprosima::fastrtps::c_TimeInfinite;
  q.data_sharing().off();
}

}  // namespace

dds::DataWriterQos writer_qos(const QosProfile& p) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  set_common(q, p);
  q.durability_service().history_kind = dds::KEEP_LAST_HISTORY_QOS;
  q.durability_service().history_depth = p.depth;
  q.durability_service().service_cleanup_delay = Duration_t(0, 0);
  q.transport_priority().value = 0;
  q.writer_data_lifecycle().autodispose_unregistered_instances = true;
  q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  q.representation().m_value = {dds::XCDR_DATA_REPRESENTATION};  // XCDR1: what Cyclone writes for @final types
  // Fast DDS 2.9 does not announce it (no PID_DATA_REPRESENTATION on the wire), so peers assume
  // the default, XCDR1, which is also what it writes.
  // A lost sample is repaired after the writer's next heartbeat: Fast DDS's default period is 3 s,
  // longer than the plant's 2 s step timeout; Cyclone's own writers heartbeat every 100 ms.
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100000000);
  q.reliable_writer_qos().times.nackResponseDelay = Duration_t(0, 0);
  return q;
}

dds::DataReaderQos reader_qos(const QosProfile& p) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  set_common(q, p);
  q.time_based_filter().minimum_separation = Duration_t(0, 0);
  q.reader_data_lifecycle().autopurge_no_writer_samples_delay = eprosima::fastrtps::c_TimeInfinite;
  q.reader_data_lifecycle().autopurge_disposed_samples_delay = eprosima::fastrtps::c_TimeInfinite;
  q.type_consistency().representation.m_value = {dds::XCDR_DATA_REPRESENTATION};
  q.type_consistency().type_consistency.m_force_type_validation = false;
  // heartbeatResponseDelay: Fast DDS's default (5 ms). 0, an ACKNACK for every heartbeat Cyclone
  // piggybacks, was slower: 3.3-3.5k against 4.0-4.9k lockstep exchanges/s (hallway, 30 episodes).
  return q;
}

ControllerProfiles controller_profiles(bool realtime, bool deadline_qos, std::chrono::nanoseconds period) {
  const runtime::Pacing step =
      runtime::step_qos_pacing(realtime ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep, deadline_qos);
  const auto deep = [](QosProfile p) {
    p.depth = std::max(p.depth, kControllerReaderDepth);
    return p;
  };
  return {.start_reader = deep(runtime::topic_profile(TopicKind::kEpisodeStart)),
          .observation_reader = deep(runtime::topic_profile(TopicKind::kAgentObservation, step, period)),
          .command_writer = runtime::topic_profile(TopicKind::kAgentCommand, step, period),
          .report_writer = runtime::topic_profile(TopicKind::kEpisodeReport),
          .stats_writer = runtime::topic_profile(TopicKind::kLoopStats)};
}

}  // namespace tdswitch::deploy::fastdds
