// RunGraph: what the monitor learns of a run from the built-in discovery topics alone, against
// participants of this process on a run (partition) of their own; and the QoS matching rule.
#include "monitor/run_graph.hpp"

#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "runtime/discovery.hpp"
#include "runtime/test_support.hpp"
#include "runtime/qos.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::monitor {
namespace {

using namespace std::chrono_literals;
using namespace tdswitch::runtime;

using runtime::testing::unique_run_id;

// Polls `graph` until `done` holds or 10 s pass.
template <class Done>
bool poll(RunGraph& graph, Done done) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end) {
    graph.update();
    if (done()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST(RunGraph, SeesARunsParticipantsEndpointsAndTheirMatches) {
  const std::string run = unique_run_id();
  Participant watcher(ParticipantOptions{});
  RunGraph graph(watcher);

  Participant plant(participant_options(run, "plant"));
  Publisher publisher(plant, partition_qos(run));
  auto topic = make_topic<tdswitch_msg_AgentObservation>(plant);
  auto writer = make_writer(publisher, topic);
  auto controller = std::make_unique<Participant>(participant_options(run, "controller/a"));
  Subscriber subscriber(*controller, partition_qos(run));
  auto reader_topic = make_topic<tdswitch_msg_AgentObservation>(*controller);
  auto reader = make_reader(subscriber, reader_topic);

  ASSERT_TRUE(poll(graph, [&] { return graph.endpoints(run).size() == 2; }));
  const auto runs = graph.runs();
  EXPECT_NE(std::find(runs.begin(), runs.end(), run), runs.end());
  const auto participants = graph.participants(run);
  ASSERT_EQ(participants.size(), 2u);
  EXPECT_EQ(participants[0].role, "controller/a");  // sorted by role
  EXPECT_EQ(participants[1].role, "plant");
  EXPECT_EQ(participants[1].pid, std::to_string(::getpid()));
  EXPECT_TRUE(graph.has_writer(run, "plant", std::string(topic_name(TopicKind::kAgentObservation))));
  EXPECT_FALSE(graph.has_writer(run, "controller/a", std::string(topic_name(TopicKind::kAgentObservation))));
  const auto endpoints = graph.endpoints(run);
  const auto w = std::find_if(endpoints.begin(), endpoints.end(), [](const EndpointInfo& e) { return e.writer; });
  ASSERT_NE(w, endpoints.end());
  EXPECT_EQ(graph.role_of(*w), "plant");
  const auto matched = graph.matched(run, *w);
  ASSERT_EQ(matched.size(), 1u);
  EXPECT_EQ(graph.role_of(matched[0]), "controller/a");

  // A participant that leaves is seen as gone; the run stays while the plant is there.
  controller.reset();  // dds_delete is recursive: its reader and subscriber go with it
  EXPECT_TRUE(poll(graph, [&] { return !graph.alive(run, "controller/a"); }));
  EXPECT_TRUE(graph.seen(run, "controller/a"));
  EXPECT_TRUE(graph.alive(run, "plant"));
}

TEST(RunGraph, RequestedQosMustBeNoStrongerThanOffered) {
  EndpointQos best_effort, reliable, transient;
  reliable.reliable = true;
  transient.reliable = true;
  transient.transient_local = true;
  EXPECT_TRUE(qos_compatible(reliable, best_effort));
  EXPECT_FALSE(qos_compatible(best_effort, reliable));
  EXPECT_TRUE(qos_compatible(transient, reliable));
  EXPECT_FALSE(qos_compatible(reliable, transient));
  EndpointQos fast = reliable, slow = reliable;
  fast.deadline_ns = 10'000'000;
  slow.deadline_ns = 100'000'000;
  EXPECT_TRUE(qos_compatible(fast, slow));   // offers updates more often than asked
  EXPECT_FALSE(qos_compatible(slow, fast));
  EXPECT_FALSE(qos_compatible(reliable, fast));  // infinite offered, 10 ms requested
}

}  // namespace
}  // namespace tdswitch::monitor
