// EndpointAudit (deploy/endpoint_audit) against Cyclone peers in this process: a participant that
// claims controller/sharon offers AgentCommand with one policy wrong at a time, and the audit names
// the topic, the peer and the policy; with everything right it names nothing. (The same five with a
// Fast DDS peer: tests/deploy/mismatch_test.sh. Fast DDS 2.9 announces no data representation, so
// that one is shown here, with a Cyclone peer.)
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <unistd.h>

#include "deploy/endpoint_audit.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {
namespace {

using namespace tdswitch::runtime;

std::string unique_run(const char* what) {
  return std::string("audit-") + what + "-" + std::to_string(::getpid()) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 100000000);
}

enum class Wrong { kNone, kReliability, kDurability, kPartition, kType, kDataRepresentation };

// What the plant's audit says of a controller/sharon whose AgentCommand writer has `wrong` wrong.
std::vector<std::string> audit_of(Wrong wrong, const std::string& run) {
  Participant plant(participant_options(run, "plant"));
  DiscoveryBarrier barrier(plant, run);
  const std::string part = agent_partition_name(run, "sharon");
  EndpointAudit audit(plant, barrier, "plant",
                      {{"tdswitch_AgentCommand", "tdswitch::msg::AgentCommand", "controller/sharon", true, part, true, false},
                       {"tdswitch_EpisodeReport", "tdswitch::msg::EpisodeReport", "controller/sharon", true, part, true, true}});

  Participant peer(participant_options(run, "controller/sharon"));
  Qos pub_qos;
  const std::string wrong_part = run + ".elsewhere";
  dds_qset_partition1(pub_qos.get(), wrong == Wrong::kPartition ? wrong_part.c_str() : part.c_str());
  Publisher publisher(peer, pub_qos);
  QosProfile p = topic_profile(TopicKind::kAgentCommand);
  if (wrong == Wrong::kReliability) p.reliable = false;
  Qos wq = make_qos(p);
  if (wrong == Wrong::kDataRepresentation) {
    const dds_data_representation_id_t xcdr2 = DDS_DATA_REPRESENTATION_XCDR2;
    dds_qset_data_representation(wq.get(), 1, &xcdr2);
  }
  // Durability: an EpisodeReport writer that is volatile (the plant's reader is transient-local).
  QosProfile rp = topic_profile(TopicKind::kEpisodeReport);
  if (wrong == Wrong::kDurability) rp.transient_local = false;
  std::optional<Topic<tdswitch_msg_AgentCommand>> command_topic;
  std::optional<Writer<tdswitch_msg_AgentCommand>> command_writer;
  std::optional<Topic<tdswitch_msg_EpisodeResult>> other_topic;
  std::optional<Writer<tdswitch_msg_EpisodeResult>> other_writer;
  if (wrong == Wrong::kType) {  // another type on the topic's name
    const Qos tq = make_qos(p);
    other_topic.emplace(peer, tdswitch_msg_EpisodeResult_desc, "tdswitch_AgentCommand", &tq);
    other_writer.emplace(publisher, *other_topic, wq);
  } else {
    command_topic.emplace(make_topic<tdswitch_msg_AgentCommand>(peer));
    command_writer.emplace(publisher, *command_topic, wq);
  }
  auto report_topic = make_topic<tdswitch_msg_EpisodeReport>(peer);
  Writer<tdswitch_msg_EpisodeReport> report_writer(publisher, report_topic, make_qos(rp));

  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  std::vector<std::string> found;
  bool seen_peer = false;
  while (std::chrono::steady_clock::now() < end) {
    found = audit.mismatches();
    seen_peer = seen_peer || audit.missing().empty();
    if (!found.empty() || (wrong == Wrong::kNone && seen_peer)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (wrong == Wrong::kNone) EXPECT_TRUE(seen_peer) << "the peer's endpoints were never seen";
  return found;
}

void expect_named(Wrong wrong, const std::string& topic, const std::string& words) {
  const auto found = audit_of(wrong, unique_run("x"));
  // A wrong partition is the publisher's: both of its writers are named (AgentCommand sorts first).
  ASSERT_EQ(found.size(), wrong == Wrong::kPartition ? 2u : 1u) << (found.empty() ? "nothing named" : found[0]);
  EXPECT_NE(found[0].find("topic " + topic + ": the writer of controller/sharon does not match the plant's reader: " + words),
            std::string::npos)
      << found[0];
}

TEST(EndpointAudit, NamesNothingWhenEverythingMatches) { EXPECT_TRUE(audit_of(Wrong::kNone, unique_run("ok")).empty()); }
TEST(EndpointAudit, NamesReliability) {
  expect_named(Wrong::kReliability, "tdswitch_AgentCommand", "reliability: the writer offers best-effort, the reader requests reliable");
}
TEST(EndpointAudit, NamesDurability) {
  expect_named(Wrong::kDurability, "tdswitch_EpisodeReport", "durability: the writer offers volatile, the reader requests transient-local");
}
TEST(EndpointAudit, NamesPartition) { expect_named(Wrong::kPartition, "tdswitch_AgentCommand", "partition: it is in '"); }
TEST(EndpointAudit, NamesType) {
  expect_named(Wrong::kType, "tdswitch_AgentCommand", "type: it has type 'tdswitch::msg::EpisodeResult'");
}
TEST(EndpointAudit, NamesDataRepresentation) {
  expect_named(Wrong::kDataRepresentation, "tdswitch_AgentCommand", "data representation: it writes XCDR2, the reader accepts XCDR1");
}

// The other direction: this node writes, the peer's reader asks for more than it offers.
TEST(EndpointAudit, NamesAPeerReaderThatAsksForMore) {
  const std::string run = unique_run("reader");
  Participant controller(participant_options(run, "controller/sharon"));
  DiscoveryBarrier barrier(controller, run);
  const std::string part = agent_partition_name(run, "sharon");
  EndpointAudit audit(controller, barrier, "controller/sharon",
                      {{"tdswitch_AgentCommand", "tdswitch::msg::AgentCommand", "plant", false, part, true, false}});
  Participant plant(participant_options(run, "plant"));
  Qos sub_qos;
  dds_qset_partition1(sub_qos.get(), part.c_str());
  Subscriber subscriber(plant, sub_qos);
  QosProfile p = topic_profile(TopicKind::kAgentCommand);
  p.transient_local = true;  // the commands are volatile
  auto topic = make_topic<tdswitch_msg_AgentCommand>(plant);
  Reader<tdswitch_msg_AgentCommand> reader(subscriber, topic, make_qos(p));
  std::vector<std::string> found;
  for (int i = 0; i < 100 && found.empty(); ++i) {
    found = audit.mismatches();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], "topic tdswitch_AgentCommand: the reader of plant does not match the controller/sharon's writer: "
                      "durability: the writer offers volatile, the reader requests transient-local");
}

}  // namespace
}  // namespace tdswitch::deploy
