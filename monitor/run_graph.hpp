#pragma once
// What a monitor knows of the runs in its domain, from the built-in discovery topics only (it never
// needs a run's cooperation): DCPSParticipant gives each participant's identity "tdswitch:<run>:<role>"
// (user data, discovery.hpp; sealed under --secure, so a monitor sees a secure run only with that
// deployment's --secure folder, and a plain monitor no secure run) and the process name, pid and host Cyclone puts in its QoS properties
// (__ProcessName, __Pid, __Hostname); DCPSPublication and DCPSSubscription give every writer and
// reader with its topic, type, partitions and QoS. An endpoint belongs to run R when it is in the
// partition "tdswitch.R". Matching is computed here the way DDS matches: same topic, opposite
// sides, a common partition, and the requested QoS no stronger than the offered one (reliability,
// durability, deadline).
//
// The monitor's own participant is anonymous (no identity), so discovery barriers never count it.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runtime/dds.hpp"

namespace tdswitch::monitor {

using Guid = std::array<std::uint8_t, 16>;

struct ParticipantInfo {
  Guid guid{};
  std::string run;   // empty: not a tdswitch participant
  std::string role;
  std::string process;  // "" when the peer did not say
  std::string pid;
  std::string host;
  bool alive = true;
};

struct EndpointQos {
  bool reliable = false;
  bool transient_local = false;
  std::int32_t depth = 1;       // keep-last depth; -1 keep-all
  std::int64_t deadline_ns = -1;  // -1: infinite
  std::string describe() const;  // "reliable transient-local keep-last 64 deadline 10 ms"
};

struct EndpointInfo {
  Guid guid{};
  Guid participant{};
  bool writer = false;
  std::string topic;
  std::string type;
  std::vector<std::string> partitions;
  EndpointQos qos;
};

// Whether a writer offering `offered` serves a reader requesting `requested`.
bool qos_compatible(const EndpointQos& offered, const EndpointQos& requested);

class RunGraph final {
 public:
  // Readers of the three built-in topics on `participant`, which must outlive this.
  explicit RunGraph(const runtime::Participant& participant);

  // Applies what discovery brought since the last call; does not wait. True when anything changed.
  bool update();

  // Runs with at least one alive participant, sorted.
  std::vector<std::string> runs() const;
  // Every participant ever seen of `run` (alive or gone), sorted by role.
  std::vector<ParticipantInfo> participants(const std::string& run) const;
  // The alive endpoints of `run` (in its partition), by topic then side.
  std::vector<EndpointInfo> endpoints(const std::string& run) const;
  // The endpoints of `run` that `e` is matched with.
  std::vector<EndpointInfo> matched(const std::string& run, const EndpointInfo& e) const;
  const ParticipantInfo* participant(const Guid& guid) const;
  // The role of the participant owning `e` ("?" when unknown).
  std::string role_of(const EndpointInfo& e) const;
  // Whether `run`'s participant with `role` has a writer of `topic` (e.g. the plant's LoopStats
  // writer, created once its start-up matching is over).
  bool has_writer(const std::string& run, const std::string& role, const std::string& topic) const;
  bool seen(const std::string& run, const std::string& role) const;   // ever
  bool alive(const std::string& run, const std::string& role) const;  // now

  // Read conditions of the built-in readers, to attach to a waitset.
  std::vector<dds_entity_t> conditions() const;

 private:
  Guid self_{};
  runtime::DiscoverySecret secret_;  // the monitor's (--secure): which identities it can verify
  runtime::Reader<dds_builtintopic_participant_t> participants_reader_;
  runtime::Reader<dds_builtintopic_endpoint_t> publications_reader_;
  runtime::Reader<dds_builtintopic_endpoint_t> subscriptions_reader_;
  std::map<Guid, ParticipantInfo> participants_;
  std::map<Guid, EndpointInfo> endpoints_;  // alive ones
  std::map<dds_instance_handle_t, Guid> guid_of_handle_;  // instance handles are per reader, but unique
};

}  // namespace tdswitch::monitor
