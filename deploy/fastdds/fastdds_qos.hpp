#pragma once
// The Fast DDS controller's QoS, built from the one table of both vendors (runtime/topic_table.hpp,
// which runtime/qos turns into Cyclone's): every policy announced in discovery is set explicitly,
// since Fast DDS's defaults differ from Cyclone's (a Fast DDS writer is transient-local by default,
// a reader best-effort).
#include <chrono>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "runtime/topic_table.hpp"

namespace tdswitch::deploy::fastdds {

eprosima::fastdds::dds::DataWriterQos writer_qos(const runtime::QosProfile& profile);
eprosima::fastdds::dds::DataReaderQos reader_qos(const runtime::QosProfile& profile);

// The profile of each of the controller's endpoints, from the table: the readers of EpisodeStart
// and AgentObservation keep kControllerReaderDepth (deploy/controller_protocol.hpp), as the Cyclone
// controller's; the step topics carry the real-time deadline only with deploy.deadline_qos.
struct ControllerProfiles {
  runtime::QosProfile start_reader, observation_reader, command_writer, report_writer, stats_writer;
};
ControllerProfiles controller_profiles(bool realtime, bool deadline_qos, std::chrono::nanoseconds period);

}  // namespace tdswitch::deploy::fastdds
