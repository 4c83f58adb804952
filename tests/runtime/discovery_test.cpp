// The discovery barrier: identities, success when every peer exists (in this process and in
// another), failure naming the missing ones after a short timeout, isolation of runs, departures,
// and shutdown.
#include "runtime/discovery.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace tdswitch::runtime {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::unique_run_id;

TEST(DiscoveryIdentity, FormatAndParse) {
  EXPECT_EQ(participant_identity("r1", "controller/diana"), "tdswitch:r1:controller/diana");
  const auto id = parse_identity("tdswitch:r1:controller/diana");
  ASSERT_TRUE(id);
  EXPECT_EQ(*id, (PeerIdentity{"r1", "controller/diana"}));
  for (const char* bad : {"", "tdswitch:", "tdswitch:r1", "tdswitch::plant", "tdswitch:r1:", "other:r1:plant",
                          "tdswitch:r*:plant", "tdswitch:r1:pl:ant", "tdswitch:r1:pl ant"})
    EXPECT_FALSE(parse_identity(bad)) << bad;
  EXPECT_THROW(participant_identity("r1", "a:b"), std::invalid_argument);
  EXPECT_THROW(participant_identity("r 1", "plant"), std::invalid_argument);
  EXPECT_THROW(participant_identity("r1", ""), std::invalid_argument);
}

TEST(DiscoveryBarrier, SucceedsWhenEveryPeerExists) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  DiscoveryBarrier barrier(plant, run);
  Participant controller(participant_options(run, "controller/diana"));
  Participant sw(participant_options(run, "switch/diana"));
  const std::vector<std::string> peers{"plant", "controller/diana", "switch/diana"};
  EXPECT_TRUE(barrier.wait_for(peers, 10s));
  EXPECT_TRUE(barrier.missing(peers).empty());
  EXPECT_EQ(barrier.present_roles(), (std::vector<std::string>{"controller/diana", "plant", "switch/diana"}));
  EXPECT_TRUE(barrier.duplicated_roles().empty());
}

TEST(DiscoveryBarrier, FailsNamingTheMissingAfterTheTimeout) {
  const std::string run = unique_run_id();
  const std::string other_run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  Participant diana(participant_options(run, "controller/diana"));
  Participant anonymous;  // no identity: not a peer of anyone
  Participant elsewhere(participant_options(other_run, "controller/sharon"));  // another run does not count
  DiscoveryBarrier barrier(plant, run);
  const std::vector<std::string> peers{"controller/diana", "controller/sharon", "switch/sharon"};
  const auto start = std::chrono::steady_clock::now();
  try {
    barrier.wait_for(peers, 500ms);
    FAIL() << "the barrier passed without controller/sharon";
  } catch (const DiscoveryTimeout& e) {
    const auto waited = std::chrono::steady_clock::now() - start;
    EXPECT_GE(waited, 490ms);
    EXPECT_LT(waited, 5s);
    EXPECT_EQ(e.missing(), (std::vector<std::string>{"controller/sharon", "switch/sharon"}));
    const std::string what = e.what();
    EXPECT_NE(what.find("controller/sharon, switch/sharon"), std::string::npos) << what;
    EXPECT_NE(what.find("run '" + run + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("present: controller/diana, plant"), std::string::npos) << what;
  }
}

TEST(DiscoveryBarrier, ForgetsAParticipantThatLeaves) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  DiscoveryBarrier barrier(plant, run);
  auto diana = std::make_unique<Participant>(participant_options(run, "controller/diana"));
  ASSERT_TRUE(barrier.wait_for(std::vector<std::string>{"controller/diana"}, 10s));
  diana.reset();  // a clean exit is seen at once
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (barrier.present("controller/diana") && std::chrono::steady_clock::now() < end) {
    barrier.waitset().wait(50ms);
    barrier.update();
  }
  EXPECT_FALSE(barrier.present("controller/diana"));
  EXPECT_TRUE(barrier.present("plant"));
}

TEST(DiscoveryBarrier, ReportsDuplicatedRoles) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  Participant a(participant_options(run, "controller/diana"));
  Participant b(participant_options(run, "controller/diana"));
  DiscoveryBarrier barrier(plant, run);
  ASSERT_TRUE(barrier.wait_for(std::vector<std::string>{"controller/diana"}, 10s));
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (barrier.duplicated_roles().empty() && std::chrono::steady_clock::now() < end) {
    barrier.waitset().wait(50ms);
    barrier.update();
  }
  EXPECT_EQ(barrier.duplicated_roles(), std::vector<std::string>{"controller/diana"});
}

TEST(DiscoveryBarrier, ShutdownEndsTheWait) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  DiscoveryBarrier barrier(plant, run);
  std::thread stopper([&] {
    std::this_thread::sleep_for(100ms);
    barrier.waitset().request_shutdown();
  });
  EXPECT_FALSE(barrier.wait_for(std::vector<std::string>{"controller/nobody"}, 20s));
  stopper.join();
}

// A peer in another process: found by the barrier, and gone from it soon after SIGTERM (which it
// turns into a clean exit through ShutdownOnSignal).
TEST(DiscoveryBarrier, SeesAPeerProcessComeAndGo) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  DiscoveryBarrier barrier(plant, run);
  ChildProcess peer(TDSWITCH_RUNTIME_PEER, {run, "controller/peer", "30"});
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(barrier.wait_for(std::vector<std::string>{"plant", "controller/peer"}, 20s));
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait(10s), 0);
  const auto start = std::chrono::steady_clock::now();
  while (barrier.present("controller/peer") && std::chrono::steady_clock::now() - start < 5s) {
    barrier.waitset().wait(50ms);
    barrier.update();
  }
  EXPECT_FALSE(barrier.present("controller/peer"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);  // docs/design.md 8.4: a lost participant within about 2 s
}

}  // namespace
}  // namespace tdswitch::runtime
