#include "runtime/qos.hpp"

#include <string>

namespace tdswitch::runtime {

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

Qos partition_qos(std::string_view run) {
  const std::string name = partition_name(run);
  Qos qos;
  dds_qset_partition1(qos.get(), name.c_str());
  return qos;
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
