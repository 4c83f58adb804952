#pragma once
// What does not match, named (issue 25, item 4; docs/protocol.md, "What does not match"). A node
// whose endpoints do not match a peer's used to wait out its start-up timeout and say only that
// the endpoints "did not match". The audit reads the built-in DCPSPublication and DCPSSubscription
// topics (every endpoint of the domain, with its QoS, type name and partitions: unpartitioned,
// like DCPSParticipant) and compares each endpoint that a run member of the expected role has on
// one of this node's topics with what this node's own endpoint needs:
//
//   reliability          a best-effort writer for a reliable reader
//   durability           a writer less durable than the reader (volatile for transient-local)
//   partition            none of the peer's partitions is this endpoint's
//   type                 another type name on the same topic
//   data representation  the writer's is not XCDR1, or the reader does not accept XCDR1
//
// Cyclone's REQUESTED/OFFERED_INCOMPATIBLE_QOS status names a policy for the first two and the last,
// but not the peer; a partition or type mismatch raises no status at all (the endpoints simply
// never match), hence the built-in topics. A peer that has no endpoint on the topic at all is
// named by missing() (it matched nothing: silent).
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "runtime/dds.hpp"
#include "runtime/discovery.hpp"

namespace tdswitch::deploy {

struct ExpectedPeer {
  std::string topic;      // "tdswitch_AgentCommand"
  std::string type;       // "tdswitch::msg::AgentCommand"
  std::string role;       // the peer's role: "controller/diana"
  bool peer_writes = true;  // the peer's endpoint is a writer (this node reads), else a reader
  std::string partition;  // this node's partition for the topic
  bool reliable = true;   // this node's endpoint
  bool transient_local = false;
  bool required = true;   // missing() names the peer when it has no endpoint on the topic
};

class EndpointAudit final {
 public:
  // `who`: this node's role, for the messages ("plant").
  EndpointAudit(const runtime::Participant& participant, runtime::DiscoveryBarrier& barrier, std::string who,
                std::vector<ExpectedPeer> expected);
  ~EndpointAudit();
  EndpointAudit(const EndpointAudit&) = delete;
  EndpointAudit& operator=(const EndpointAudit&) = delete;

  // One line per peer endpoint that cannot match, naming the topic, the peer and the policy; empty
  // when every endpoint seen so far matches. Reads what discovery brought since the last call. A
  // mismatch is reported once it has held for kSettle: discovery brings a peer's endpoints one by
  // one, and the plant's endpoints of another agent's partition may come before this agent's.
  std::vector<std::string> mismatches();
  static constexpr std::chrono::milliseconds kSettle{1000};
  // The expected peers (present in the run) with no endpoint at all on their topic.
  std::vector<std::string> missing();

 private:
  struct Seen;
  void update();

  runtime::DiscoveryBarrier& barrier_;
  std::string who_;
  std::vector<ExpectedPeer> expected_;
  dds_entity_t publications_ = 0;
  dds_entity_t subscriptions_ = 0;
  std::vector<Seen> seen_;
  std::map<std::string, std::chrono::steady_clock::time_point> first_seen_;  // mismatch -> since when
};

}  // namespace tdswitch::deploy
