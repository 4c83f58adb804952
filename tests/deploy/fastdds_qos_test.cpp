// The Fast DDS controller builds its QoS from the same table as runtime/qos (runtime/topic_table.hpp):
// each topic's writer and reader QoS, read back from Fast DDS's QoS objects, has the table's
// reliability, durability, history depth and deadline; the controller's endpoints take the table's
// profiles (the readers of EpisodeStart and AgentObservation deeper, as the Cyclone controller's).
#include "deploy/fastdds/fastdds_qos.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "deploy/controller_protocol.hpp"

namespace tdswitch::deploy::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;
using runtime::Pacing;
using runtime::QosProfile;
using runtime::TopicKind;
using runtime::TopicSpec;
using namespace std::chrono_literals;

std::int64_t nanoseconds_of(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1;
  return static_cast<std::int64_t>(d.seconds) * 1000000000 + d.nanosec;
}

std::int64_t expected_deadline(const TopicSpec& e, Pacing pacing, std::chrono::nanoseconds period) {
  return pacing == Pacing::kRealtime && e.deadline_in_realtime ? period.count() : -1;
}

template <class Qos>
void expect_table(const Qos& q, const TopicSpec& e, std::int32_t depth, std::int64_t deadline, const std::string& where) {
  SCOPED_TRACE(where + " " + std::string(e.name));
  EXPECT_EQ(q.reliability().kind, e.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(nanoseconds_of(q.reliability().max_blocking_time),
            std::chrono::nanoseconds(runtime::kReliableMaxBlocking).count());
  EXPECT_EQ(q.durability().kind, e.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(q.history().kind, dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(q.history().depth, depth);
  EXPECT_EQ(nanoseconds_of(q.deadline().period), deadline);
  EXPECT_EQ(nanoseconds_of(q.latency_budget().duration), 0);
}

TEST(FastDdsQos, WriterAndReaderQosEqualTheTable) {
  for (const TopicSpec& e : runtime::kTopicTable) {
    for (const Pacing pacing : {Pacing::kLockstep, Pacing::kRealtime}) {
      const auto period = 10ms;
      const QosProfile p = runtime::topic_profile(e.kind, pacing, period);
      const std::string mode = pacing == Pacing::kRealtime ? "realtime" : "lockstep";
      const dds::DataWriterQos w = writer_qos(p);
      expect_table(w, e, e.depth, expected_deadline(e, pacing, period), mode + " writer");
      // What a late joiner gets from a transient-local writer: the same depth (as Cyclone's).
      EXPECT_EQ(w.durability_service().history_depth, e.depth) << e.name;
      EXPECT_EQ(w.representation().m_value.front(), dds::XCDR_DATA_REPRESENTATION) << e.name;
      expect_table(reader_qos(p), e, e.depth, expected_deadline(e, pacing, period), mode + " reader");
    }
  }
}

// The controller's endpoints: the table's profile of their topic, nothing typed again.
TEST(FastDdsQos, ControllerEndpointsTakeTheTablesProfiles) {
  const auto deep = [](QosProfile p) {
    p.depth = std::max(p.depth, kControllerReaderDepth);
    return p;
  };
  for (const bool realtime : {false, true}) {
    for (const bool deadline_qos : {false, true}) {
      SCOPED_TRACE(std::string(realtime ? "realtime" : "lockstep") + (deadline_qos ? " with" : " without") +
                   " deploy.deadline_qos");
      const Pacing step = realtime && deadline_qos ? Pacing::kRealtime : Pacing::kLockstep;
      const ControllerProfiles c = controller_profiles(realtime, deadline_qos, 10ms);
      EXPECT_EQ(c.start_reader, deep(runtime::topic_profile(TopicKind::kEpisodeStart)));
      EXPECT_EQ(c.observation_reader, deep(runtime::topic_profile(TopicKind::kAgentObservation, step, 10ms)));
      EXPECT_EQ(c.command_writer, runtime::topic_profile(TopicKind::kAgentCommand, step, 10ms));
      EXPECT_EQ(c.report_writer, runtime::topic_profile(TopicKind::kEpisodeReport));
      EXPECT_EQ(c.stats_writer, runtime::topic_profile(TopicKind::kLoopStats));
    }
  }
  EXPECT_EQ(controller_profiles(false, false, {}).start_reader.depth, kControllerReaderDepth);
}

}  // namespace
}  // namespace tdswitch::deploy::fastdds
