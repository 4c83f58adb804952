#pragma once
// Who is there: the discovery barrier of a run (docs/design.md 8.4, failure behaviour: a participant
// missing at start-up is named after a timeout).
//
// Naming scheme. Every participant of a run carries the identity
//     tdswitch:<run>:<role>
// as its USER_DATA QoS (what the barrier reads) and as its entity name (what tools such as ddsls
// show). Under --secure it carries it sealed instead, and no entity name (sealed_identity.hpp):
// only participants of the same deployment read it, and the role is the certificate's. <run> is the run id (qos.hpp: 1-64 of [A-Za-z0-9._-]); <role> says what the process is,
// 1-64 of [A-Za-z0-9._/-], one of
//     plant | controller/<agent> | switch/<agent> | switch/team | monitor | launcher
// (the scheme does not enforce the list: tools and tests may use other roles).
//
// The barrier reads the built-in DCPSParticipant topic: every participant of the domain, this
// process's included, unpartitioned. It keeps those whose user data is an identity of its run and
// forgets those that go away (a clean exit is seen at once; a killed process when its lease
// expires, 10 s by default: docs/middleware-notes.md 5).
#include <chrono>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/dds.hpp"

namespace tdswitch::runtime {

void validate_role(std::string_view role);  // std::invalid_argument naming the value and the rule
std::string participant_identity(std::string_view run, std::string_view role);  // validates both

struct PeerIdentity {
  std::string run;
  std::string role;
  bool operator==(const PeerIdentity&) const = default;
};
// nullopt unless `user_data` is a well-formed identity.
std::optional<PeerIdentity> parse_identity(std::string_view user_data);
// The identity a DCPSParticipant sample announces, as a participant with `secret` may accept it:
// with a secret (--secure) only a sealed identity that opens for the sample's GUID
// (sealed_identity.hpp); without one only a plain identity. nullopt otherwise.
std::optional<PeerIdentity> announced_identity(const dds_builtintopic_participant_t& sample,
                                               const DiscoverySecret& secret);

// A Participant announcing `role` in `run` (identity set, the default domain config).
ParticipantOptions participant_options(std::string_view run, std::string_view role, dds_domainid_t domain = 0);

class DiscoveryTimeout final : public std::runtime_error {
 public:
  DiscoveryTimeout(const std::string& run, std::vector<std::string> missing, const std::vector<std::string>& present,
                   std::chrono::nanoseconds waited);
  const std::vector<std::string>& missing() const noexcept { return missing_; }

 private:
  std::vector<std::string> missing_;
};

// Must not outlive `participant` (its reader and waitset are the participant's children).
class DiscoveryBarrier final {
 public:
  DiscoveryBarrier(const Participant& participant, std::string run);

  // Applies what discovery brought since the last call; does not wait.
  void update();
  // As of the last update:
  bool present(std::string_view role) const;
  std::vector<std::string> present_roles() const;  // sorted, each once
  std::vector<std::string> duplicated_roles() const;  // roles claimed by more than one participant
  std::vector<std::string> missing(std::span<const std::string> roles) const;  // in the given order
  // The role of the participant with this instance handle (or, failing that, GUID), as of the last
  // update; nullopt when it is not a live participant of this run.
  std::optional<std::string> role_of(dds_instance_handle_t participant, const dds_guid_t& key) const;

  // Returns true once every one of `roles` is present; false if shutdown was requested on
  // waitset() first; throws DiscoveryTimeout naming the missing ones when `timeout` passed first.
  bool wait_for(std::span<const std::string> roles, std::chrono::nanoseconds timeout);

  WaitSet& waitset() noexcept { return waitset_; }  // e.g. for ShutdownOnSignal::notify
  const std::string& run() const noexcept { return run_; }

 private:
  std::string run_;
  DiscoverySecret secret_;  // the participant's (--secure), else empty
  Reader<dds_builtintopic_participant_t> reader_;
  WaitSet waitset_;
  std::map<dds_instance_handle_t, std::string> roles_;  // alive participants of this run
  std::map<dds_instance_handle_t, dds_guid_t> keys_;     // their GUIDs
};

}  // namespace tdswitch::runtime
