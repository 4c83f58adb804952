// SenderGate against writers of participants in this process, on a run (partition) of their own:
// a topic's samples are accepted only from the first participant that holds the sender's role, and
// every refusal is counted with the role its writer claimed.
#include "deploy/sender_gate.hpp"

#include "runtime/test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "runtime/qos.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {
namespace {

using namespace std::chrono_literals;
using namespace tdswitch::runtime;

using runtime::testing::unique_run_id;

// A participant with one AgentCommand writer in the run's partition. An empty role: anonymous.
struct Sender {
  Sender(const std::string& run, const std::string& role)
      : participant(role.empty() ? ParticipantOptions{} : participant_options(run, role)),
        publisher(participant, partition_qos(run)),
        topic(make_topic<tdswitch_msg_AgentCommand>(participant)),
        writer(make_writer(publisher, topic)) {}
  void send(const std::string& run, int step) {
    tdswitch_msg_AgentCommand c{};
    c.agent = const_cast<char*>("a");
    c.run = const_cast<char*>(run.c_str());
    c.episode = 1;
    c.step = step;
    writer.write(c);
  }
  Participant participant;
  Publisher publisher;
  Topic<tdswitch_msg_AgentCommand> topic;
  Writer<tdswitch_msg_AgentCommand> writer;
};

// The receiving node: its participant, the run's discovery barrier and one reader of commands.
class GateRig {
 public:
  GateRig()
      : run_(unique_run_id()),
        participant_(participant_options(run_, "switch/a")),
        barrier_(participant_, run_),
        subscriber_(participant_, partition_qos(run_)),
        topic_(make_topic<tdswitch_msg_AgentCommand>(participant_)),
        // Deeper than keep-last 1: no sample of the one instance may push out another unseen.
        reader_(subscriber_, topic_, deep()),
        waitset_(participant_),
        gate_(barrier_) {
    waitset_.attach(reader_, 1);
  }

  const std::string& run() const { return run_; }

  // A sender of `role`, once the barrier sees its role (anonymous: none to see) and its writer
  // matched the reader.
  std::unique_ptr<Sender> join(const std::string& role) {
    auto s = std::make_unique<Sender>(run_, role);
    if (!role.empty()) {
      const std::vector<std::string> roles{role};
      EXPECT_TRUE(barrier_.wait_for(roles, 10s)) << role;
    }
    EXPECT_TRUE(s->writer.wait_for_readers(1, 10s)) << role;
    return s;
  }

  // Sends one sample from `sender` and answers whether the gate lets it through as `role`.
  bool sent_by(Sender& sender, const std::string& role) {
    sender.send(run_, ++step_);
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
      waitset_.wait(100ms);
      int verdicts = 0;
      bool accepted = false;
      reader_.take_each([&](const tdswitch_msg_AgentCommand& c, const dds_sample_info_t& info) {
        EXPECT_EQ(c.step, step_) << "a sample of an earlier call";
        accepted = gate_.accept(reader_.handle(), info.publication_handle, role, drops_);
        ++verdicts;
      });
      if (verdicts > 0) return accepted;
    }
    ADD_FAILURE() << "the sample of step " << step_ << " never arrived";
    return false;
  }

  DropCounters& drops() { return drops_; }

 private:
  static Qos deep() {
    QosProfile p = topic_profile(TopicKind::kAgentCommand, Pacing::kLockstep, {});
    p.depth = 16;
    return make_qos(p);
  }
  std::string run_;
  Participant participant_;
  DiscoveryBarrier barrier_;
  Subscriber subscriber_;
  Topic<tdswitch_msg_AgentCommand> topic_;
  Reader<tdswitch_msg_AgentCommand> reader_;
  WaitSet waitset_;
  SenderGate gate_;
  DropCounters drops_;
  int step_ = 0;
};

TEST(SenderGate, AcceptsTheFirstParticipantOfTheRoleAndKeepsAcceptingIt) {
  GateRig rig;
  auto plant = rig.join("plant");
  EXPECT_TRUE(rig.sent_by(*plant, "plant"));
  EXPECT_TRUE(rig.sent_by(*plant, "plant"));  // from the cache of writers seen
  EXPECT_EQ(rig.drops().total(), 0u);
  EXPECT_TRUE(rig.drops().foreign_roles.empty());
}

TEST(SenderGate, ASecondParticipantClaimingTheRoleIsDroppedAndCounted) {
  GateRig rig;
  auto plant = rig.join("plant");
  ASSERT_TRUE(rig.sent_by(*plant, "plant"));  // binds "plant" to this participant
  auto second = rig.join("plant");
  EXPECT_FALSE(rig.sent_by(*second, "plant"));
  EXPECT_FALSE(rig.sent_by(*second, "plant"));
  EXPECT_TRUE(rig.sent_by(*plant, "plant")) << "the binding moved to the second participant";
  EXPECT_EQ(rig.drops().foreign_writer, 2u);
  EXPECT_EQ(rig.drops().total(), 2u);
  EXPECT_EQ(rig.drops().foreign_roles, std::vector<std::string>{"plant (a second participant)"});
}

TEST(SenderGate, AWriterOfAnotherRoleOrOfNoRoleIsDroppedAndItsClaimNamed) {
  GateRig rig;
  auto controller = rig.join("controller/a");
  auto stranger = rig.join("");  // anonymous: no identity of this run
  EXPECT_FALSE(rig.sent_by(*controller, "plant"));
  EXPECT_FALSE(rig.sent_by(*stranger, "plant"));
  EXPECT_FALSE(rig.sent_by(*stranger, "plant"));
  EXPECT_EQ(rig.drops().foreign_writer, 3u);
  EXPECT_EQ(rig.drops().stale_total() + rig.drops().invalid, 0u);
  // Each claim once, in the order seen.
  EXPECT_EQ(rig.drops().foreign_roles, (std::vector<std::string>{"controller/a", "(no role of this run)"}));
  // The refusals bound nothing: the genuine plant that comes later is accepted.
  auto plant = rig.join("plant");
  EXPECT_TRUE(rig.sent_by(*plant, "plant"));
  EXPECT_TRUE(rig.sent_by(*controller, "controller/a"));
  EXPECT_EQ(rig.drops().foreign_writer, 3u);
}

// Roles are bound one by one: binding "plant" does not bind, or refuse, another role's participant.
TEST(SenderGate, EachRoleIsBoundToItsOwnParticipant) {
  GateRig rig;
  auto plant = rig.join("plant");
  auto controller = rig.join("controller/a");
  EXPECT_TRUE(rig.sent_by(*plant, "plant"));
  EXPECT_TRUE(rig.sent_by(*controller, "controller/a"));
  EXPECT_FALSE(rig.sent_by(*plant, "controller/a"));
  EXPECT_EQ(rig.drops().foreign_roles, std::vector<std::string>{"plant"});
}

}  // namespace
}  // namespace tdswitch::deploy
