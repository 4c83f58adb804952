// The driver's DDS ports against a fake controller and switch in this process, on a partition of
// their own: drops are counted and never applied, an unanswered observation is re-sent, and in real
// time a late command is a deadline miss that holds the last action.
#include "deploy/dds_ports.hpp"

#include "runtime/test_support.hpp"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace tdswitch::deploy {
namespace {

using namespace std::chrono_literals;
using namespace tdswitch::runtime;

using runtime::testing::unique_run_id;

// One agent "a" with its own switch: the controller's and switch's endpoints, answered by hand.
class FakePeer final {
 public:
  FakePeer(const std::string& run, Pacing pacing, std::chrono::nanoseconds period,
           const std::string& controller_role = "controller/a", const std::string& switch_role = "switch/a")
      : run_(run),
        controller_(participant_options(run, controller_role)),
        switch_(participant_options(run, switch_role)),
        publisher_(controller_, agent_partition_qos(run, "a")),  // commands and reports: the agent's partition
        subscriber_(controller_, partition_qos(run)),
        agent_subscriber_(controller_, agent_partition_qos(run, "a")),  // observations: the agent's partition
        switch_publisher_(switch_, partition_qos(run)),
        start_topic_(make_topic<tdswitch_msg_EpisodeStart>(controller_)),
        observation_topic_(make_topic<tdswitch_msg_AgentObservation>(controller_, pacing, period)),
        command_topic_(make_topic<tdswitch_msg_AgentCommand>(controller_, pacing, period)),
        report_topic_(make_topic<tdswitch_msg_EpisodeReport>(controller_)),
        decision_topic_(make_topic<tdswitch_msg_SwitchDecision>(switch_)),
        start_reader_(make_reader(subscriber_, start_topic_)),
        observation_reader_(make_reader(agent_subscriber_, observation_topic_, pacing, period)),
        command_writer_(make_writer(publisher_, command_topic_, pacing, period)),
        report_writer_(make_writer(publisher_, report_topic_)),
        decision_writer_(make_writer(switch_publisher_, decision_topic_)),
        waitset_(controller_) {
    waitset_.attach(observation_reader_, 1);
  }

  // The observations received within `timeout`, as (episode, step), at most `count`.
  std::vector<std::pair<int, int>> receive(std::size_t count, std::chrono::nanoseconds timeout) {
    std::vector<std::pair<int, int>> got;
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (got.size() < count && std::chrono::steady_clock::now() < end) {
      waitset_.wait(20ms);
      observation_reader_.take_each(
          [&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) { got.emplace_back(o.episode, o.step); });
    }
    return got;
  }

  void decide(const std::string& run, int episode, bool learning_on, double output, double reward) {
    tdswitch_msg_SwitchDecision d{};
    d.agent = const_cast<char*>("a");
    d.run = const_cast<char*>(run.c_str());
    d.episode = episode;
    d.learning_on = learning_on;
    d.hlp_output = output;
    d.hlp_reward = reward;
    decision_writer_.write(d);
  }

  // Until the plant's readers of commands and decisions see this peer's writers.
  bool wait_matched(std::chrono::nanoseconds timeout) {
    return command_writer_.wait_for_readers(1, timeout) && decision_writer_.wait_for_readers(1, timeout);
  }

  void command(int episode, int step, double action) {
    tdswitch_msg_AgentCommand c{};
    c.agent = const_cast<char*>("a");
    c.run = const_cast<char*>(run_.c_str());
    c.episode = episode;
    c.step = step;
    c.action = action;
    command_writer_.write(c);
  }

 private:
  std::string run_;
  Participant controller_;
  Participant switch_;
  Publisher publisher_;
  Subscriber subscriber_;
  Subscriber agent_subscriber_;
  Publisher switch_publisher_;
  Topic<tdswitch_msg_EpisodeStart> start_topic_;
  Topic<tdswitch_msg_AgentObservation> observation_topic_;
  Topic<tdswitch_msg_AgentCommand> command_topic_;
  Topic<tdswitch_msg_EpisodeReport> report_topic_;
  Topic<tdswitch_msg_SwitchDecision> decision_topic_;
  Reader<tdswitch_msg_EpisodeStart> start_reader_;
  Reader<tdswitch_msg_AgentObservation> observation_reader_;
  Writer<tdswitch_msg_AgentCommand> command_writer_;
  Writer<tdswitch_msg_EpisodeReport> report_writer_;
  Writer<tdswitch_msg_SwitchDecision> decision_writer_;
  WaitSet waitset_;
};

PlantLinkOptions options(const std::string& run, Pacing pacing, std::chrono::nanoseconds period,
                         bool listener_delivery = false, std::chrono::nanoseconds step_timeout = 5s) {
  PlantLinkOptions o;
  o.listener_delivery = listener_delivery;
  o.run = run;
  o.pacing = pacing;
  o.period = period;
  o.step_timeout = step_timeout;
  o.agents = {"a"};
  o.units = {"a"};
  o.observation_size = 1;
  o.deadline_qos = true;  // the fake peer offers and requests the deadline in real time
  return o;
}

plant::StepMessage message(int step, const std::vector<double>& observation, const std::vector<double>& reward) {
  return {1, step, step == 0 ? msg::StepStatus::kFirst : msg::StepStatus::kRunning, observation, reward};
}

// The plant's side and a fake peer on a run of their own, matched.
struct Rig {
  Rig(Pacing pacing, std::chrono::nanoseconds period, bool listener_delivery = false,
      std::chrono::nanoseconds step_timeout = 5s)
      : run(unique_run_id()),
        plant(participant_options(run, "plant")),
        barrier(plant, run),
        link(plant, barrier, options(run, pacing, period, listener_delivery, step_timeout)),
        peer(run, pacing, period) {}
  std::string run;
  Participant plant;
  DiscoveryBarrier barrier;
  PlantLink link;
  FakePeer peer;
};

TEST(DdsAgentPort, DropsStaleAndInvalidCommandsAndResendsAnUnansweredObservation) {
  Rig rig(Pacing::kLockstep, {});
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);

  std::thread controller([&] {
    // Ignore the first observation: the port re-sends it after 100 ms.
    const auto got = peer.receive(2, 5s);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[1], got[0]);  // the same observation again
    peer.command(1, 7, 0.1);         // another step: stale
    peer.command(1, 0, std::nan(""));  // invalid
    peer.command(1, 0, 2.0);         // out of [-1, 1]: invalid
    peer.command(1, 0, 0.25);        // the answer
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  port.exchange(message(0, observation, reward), actions);
  controller.join();

  EXPECT_EQ(actions[0], 0.25);
  const PortCounters& c = link.counters();
  EXPECT_EQ(c.steps, 1u);
  EXPECT_GE(c.resent, 1u);
  EXPECT_EQ(c.drops.future, 1u);  // step 7: not reached yet
  EXPECT_EQ(c.drops.invalid, 2u);
  EXPECT_EQ(c.drops.foreign_writer, 0u);
  EXPECT_EQ(c.deadline_misses, 0u);
}

// Commands travel in the agent's partition (tdswitch.<run>.agent.<agent>; --secure lets only that
// agent's controller write there): a valid command of agent "a" written in the run's partition by
// someone else never reaches the plant.
TEST(DdsAgentPort, TakesCommandsOnlyFromTheAgentsPartition) {
  Rig rig(Pacing::kLockstep, {});
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);
  Participant other(participant_options(run, "rogue"));
  Publisher in_run_partition(other, partition_qos(run));
  auto topic = make_topic<tdswitch_msg_AgentCommand>(other);
  auto forged = make_writer(in_run_partition, topic);

  std::thread controller([&] {
    ASSERT_EQ(peer.receive(1, 5s).size(), 1u);
    tdswitch_msg_AgentCommand c{};
    c.agent = const_cast<char*>("a");
    c.run = const_cast<char*>(run.c_str());
    c.episode = 1;
    c.step = 0;
    c.action = 0.9;  // valid: it would be applied if it arrived
    forged.write(c);
    std::this_thread::sleep_for(50ms);
    peer.command(1, 0, 0.25);
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  port.exchange(message(0, observation, reward), actions);
  controller.join();

  EXPECT_EQ(actions[0], 0.25);
  EXPECT_EQ(link.counters().drops.total(), 0u);
  EXPECT_EQ(forged.matched_readers(), 0u);
}

TEST(DdsSwitchPort, TakesTheDecisionOfThisEpisodeAndRunOnly) {
  Rig rig(Pacing::kLockstep, {});
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsSwitchPort port(link);

  // Bad decisions first, one at a time (the topic keeps one per agent), then the genuine one.
  std::thread fake_switch([&] {
    std::this_thread::sleep_for(200ms);
    peer.decide(run + "-other", 1, true, 9.0, 9.0);  // another run's
    std::this_thread::sleep_for(200ms);
    peer.decide(run, 5, true, 8.0, 8.0);  // a later episode's
    std::this_thread::sleep_for(200ms);
    peer.decide(run, 1, true, std::nan(""), 0.0);  // not finite
    std::this_thread::sleep_for(200ms);
    peer.decide(run, 1, true, 0.75, 0.0);  // the answer
  });
  std::vector<plant::SwitchDecision> next(1);
  port.first_decisions(next);
  fake_switch.join();

  EXPECT_TRUE(next[0].learning_on);
  EXPECT_EQ(next[0].output, 0.75) << "a bad decision was applied";
  const PortCounters& c = link.counters();
  EXPECT_LE(c.drops.invalid, 1u);  // each bad sample is dropped when it is seen (keep-last 1 may hide one)
  EXPECT_LE(c.drops.wrong_run + c.drops.future, 2u);
  EXPECT_GE(c.drops.invalid + c.drops.stale_total(), 1u);
}

TEST(DdsAgentPort, RealTimeHoldsTheLastActionWhenACommandMissesItsPeriod) {
  const auto period = 20ms;
  Rig rig(Pacing::kRealtime, period);
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);

  std::thread controller([&] {
    ASSERT_EQ(peer.receive(1, 5s).size(), 1u);
    peer.command(1, 0, 0.75);  // step 0 answered; step 1 never is
    peer.receive(1, 1s);
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  port.exchange(message(0, observation, reward), actions);  // the handshake: no deadline yet
  EXPECT_EQ(actions[0], 0.75);
  actions[0] = 0.0;
  port.exchange(message(1, observation, reward), actions);  // unanswered: returns after one period
  controller.join();

  EXPECT_EQ(actions[0], 0.75);  // held
  EXPECT_EQ(link.counters().deadline_misses, 1u);
  EXPECT_EQ(link.counters().steps, 2u);
}

// Samples bound to their sender: a command with the right numbers from a participant of another
// role, or from a second participant claiming the controller's role, is refused and named; the
// genuine one that comes after it is applied.
TEST(DdsAgentPort, CommandsFromAForeignWriterAreRefusedEvenWithTheRightNumbers) {
  Rig rig(Pacing::kLockstep, {});
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  std::thread first([&] {
    ASSERT_GE(peer.receive(1, 5s).size(), 1u);
    peer.command(1, 0, 0.25);  // binds controller/a to this participant
  });
  port.exchange(message(0, observation, reward), actions);
  first.join();
  ASSERT_EQ(actions[0], 0.25);

  FakePeer claimant(run, Pacing::kLockstep, {}, "controller/a", "switch/x");  // a second controller/a
  FakePeer rogue(run, Pacing::kLockstep, {}, "rogue", "rogue2");
  ASSERT_TRUE(claimant.wait_matched(10s));
  ASSERT_TRUE(rogue.wait_matched(10s));
  std::thread second([&] {
    ASSERT_GE(peer.receive(1, 5s).size(), 1u);
    claimant.command(1, 1, 0.9);  // right episode and step
    rogue.command(1, 1, 0.8);
    std::this_thread::sleep_for(300ms);  // both are in before the genuine one
    peer.command(1, 1, 0.5);
  });
  port.exchange(message(1, observation, reward), actions);
  second.join();

  EXPECT_EQ(actions[0], 0.5) << "a foreign command displaced the genuine one";
  const DropCounters& d = link.counters().drops;
  EXPECT_EQ(d.foreign_writer, 2u);
  EXPECT_EQ(d.stale_total(), 0u);
  const auto& roles = d.foreign_roles;
  EXPECT_NE(std::find(roles.begin(), roles.end(), "rogue"), roles.end());
  EXPECT_NE(std::find(roles.begin(), roles.end(), "controller/a (a second participant)"), roles.end());
}

// A decision for the next episode that is there before the plant reached the end of this one was
// sent early: dropped as "future", never applied; the switch's own decision, after the episode,
// is.
TEST(DdsSwitchPort, ADecisionSentBeforeTheEpisodeEndedIsNotApplied) {
  Rig rig(Pacing::kLockstep, {});
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort agents(link);
  DdsSwitchPort switches(link);
  peer.decide(run, 1, false, 0.0, 0.0);
  std::vector<plant::SwitchDecision> next(1);
  switches.first_decisions(next);

  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  std::thread controller([&] {
    ASSERT_GE(peer.receive(1, 5s).size(), 1u);
    peer.decide(run, 2, true, 0.875, 3.5);  // early: episode 1 is being played
    std::this_thread::sleep_for(50ms);       // before the plant's re-send (100 ms)
    peer.command(1, 0, 0.25);
    for (int i = 0; i < 50; ++i) {  // until step 1's observation (a re-sent step 0 may come first)
      const auto got = peer.receive(1, 100ms);
      if (!got.empty() && got.back().second == 1) break;
    }
    peer.command(1, 1, 0.25);
    std::this_thread::sleep_for(200ms);
    peer.decide(run, 2, false, 0.5, 1.0);  // after the episode: the switch's answer
  });
  agents.exchange(message(0, observation, reward), actions);
  agents.exchange(message(1, observation, reward), actions);  // the early decision is dropped here
  const std::vector<facl::TdSummary> td(1);
  const std::vector<std::uint8_t> learning(1);
  const std::vector<plant::AgentResult> results(1);
  std::vector<double> rewards(1);
  switches.decide({1, td, learning, results, "success", 1, false}, rewards, next);
  controller.join();

  EXPECT_FALSE(next[0].learning_on);
  EXPECT_EQ(next[0].output, 0.5) << "the early decision was applied";
  EXPECT_EQ(rewards[0], 1.0);
  EXPECT_EQ(link.counters().drops.future, 1u);
}

// Between episodes a peer that owes its report or decision is named: as silent after the episode
// timeout, and as lost once discovery no longer sees it.
TEST(DdsPorts, APeerOwingItsReportOrDecisionIsNamed) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  DiscoveryBarrier barrier(plant, run);
  PlantLinkOptions o = options(run, Pacing::kLockstep, {});
  o.episode_timeout = 500ms;
  PlantLink link(plant, barrier, o);
  auto peer = std::make_unique<FakePeer>(run, Pacing::kLockstep, std::chrono::nanoseconds{});
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort agents(link);
  DdsSwitchPort switches(link);
  std::vector<facl::TdSummary> td(1);
  const std::vector<std::uint8_t> learning(1);
  const std::vector<plant::AgentResult> results(1);
  std::vector<double> rewards(1);
  std::vector<plant::SwitchDecision> next(1);
  const auto error = [](const std::function<void()>& wait) {
    try {
      wait();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(nothing thrown)");
  };
  const auto started = std::chrono::steady_clock::now();
  EXPECT_EQ(error([&] { agents.finish_episode(1, td); }), "no episode report from controller/a (run " + run + ", episode 1)");
  EXPECT_GE(std::chrono::steady_clock::now() - started, 500ms);
  EXPECT_EQ(error([&] { switches.decide({1, td, learning, results, "success", 1, false}, rewards, next); }),
            "no switch decision from switch/a (run " + run + ", episode 2)");

  peer.reset();  // both of its participants leave
  EXPECT_EQ(error([&] { agents.finish_episode(2, td); }), "lost participant controller/a (run " + run + ", episode 2)");
  EXPECT_EQ(error([&] { switches.decide({2, td, learning, results, "success", 1, false}, rewards, next); }),
            "lost participant switch/a (run " + run + ", episode 3)");
}

// ---- listener delivery (lockstep): the driver's steps on Cyclone's receive thread ---------------

long thread_id() { return ::syscall(SYS_gettid); }  // a system call: never kept across a suspension

// Until the peer sees the observation of `step` (a re-sent earlier one may come first).
bool await_step(FakePeer& peer, int step) {
  for (int i = 0; i < 100; ++i) {
    const auto got = peer.receive(1, 50ms);
    if (!got.empty() && got.back().second == step) return true;
  }
  return false;
}

// Drives one unanswered exchange; what drive() threw ("" if nothing).
std::string drive_one_exchange(DdsAgentPort& port) {
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  try {
    port.drive([&] { port.exchange(message(0, observation, reward), actions); });
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The steps after the first exchange run on the receive thread, through the same validation: a
// future and an invalid command dropped and counted, an unanswered observation re-sent.
TEST(DdsAgentPortListener, PlaysTheStepsOnTheReceiveThreadWithTheSameValidation) {
  Rig rig(Pacing::kLockstep, {}, true);
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);
  constexpr int kSteps = 20;
  std::thread controller([&] {
    const auto got = peer.receive(2, 5s);  // the first observation, ignored, then re-sent
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[1], got[0]);
    peer.command(1, 7, 0.1);            // future
    peer.command(1, 0, std::nan(""));  // invalid
    peer.command(1, 0, 0.0);
    for (int step = 1; step < kSteps; ++step) {
      ASSERT_TRUE(await_step(peer, step)) << "step " << step;
      peer.command(1, step, step / 100.0);
    }
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  std::vector<double> applied;
  std::vector<long> threads;
  const long caller = thread_id();
  port.drive([&] {
    for (int step = 0; step < kSteps; ++step) {
      actions[0] = -1.0;
      port.exchange(message(step, observation, reward), actions);
      applied.push_back(actions[0]);
      threads.push_back(thread_id());
    }
  });
  controller.join();

  ASSERT_EQ(applied.size(), static_cast<size_t>(kSteps));
  for (int step = 0; step < kSteps; ++step) EXPECT_EQ(applied[step], step / 100.0) << "step " << step;
  // Only a timeout, a signal or a blocking wait would hand the driver back to this thread.
  for (int step = 0; step < kSteps; ++step) EXPECT_NE(threads[step], caller) << "step " << step;
  const PortCounters& c = link.counters();
  EXPECT_EQ(c.steps, static_cast<std::uint64_t>(kSteps));
  EXPECT_GE(c.resent, 1u);
  EXPECT_EQ(c.drops.future, 1u);
  EXPECT_EQ(c.drops.invalid, 1u);
}

TEST(DdsAgentPortListener, NamesASilentControllerAfterTheStepTimeout) {
  Rig rig(Pacing::kLockstep, {}, true, 350ms);
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);
  const std::string error = drive_one_exchange(port);
  EXPECT_NE(error.find("no valid command from controller/a within 0.35 s"), std::string::npos) << error;
  EXPECT_GE(link.counters().resent, 2u);  // every 100 ms until then
}

TEST(DdsAgentPortListener, ASignalEndsTheWaitForCommands) {
  Rig rig(Pacing::kLockstep, {}, true);
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);
  std::thread signal([&] {
    std::this_thread::sleep_for(200ms);
    link.driver_waitset().request_shutdown();
  });
  const std::string error = drive_one_exchange(port);
  signal.join();
  EXPECT_EQ(error, "interrupted");
}

// What the driver throws while it plays on the receive thread reaches drive()'s caller, and
// nothing unwinds into Cyclone.
TEST(DdsAgentPortListener, WhatTheDriverThrowsOnTheReceiveThreadReachesTheCaller) {
  Rig rig(Pacing::kLockstep, {}, true);
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort port(link);
  std::thread controller([&] {
    ASSERT_TRUE(await_step(peer, 0));
    std::this_thread::sleep_for(50ms);  // after the fiber suspended: the listener takes it
    peer.command(1, 0, 0.25);
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  const long caller = thread_id();
  long thrown_on = 0;
  std::string error;
  try {
    port.drive([&] {
      port.exchange(message(0, observation, reward), actions);
      thrown_on = thread_id();
      throw std::runtime_error("the game failed");
    });
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  controller.join();
  EXPECT_EQ(error, "the game failed");
  EXPECT_NE(thrown_on, caller);
}

// A wait for decisions (a waitset) runs on the plant's thread: the receive thread must stay free
// to deliver them.
TEST(DdsAgentPortListener, AWaitForDecisionsMovesTheDriverBackToThePlantsThread) {
  Rig rig(Pacing::kLockstep, {}, true);
  auto& [run, plant, barrier, link, peer] = rig;
  ASSERT_TRUE(link.wait_matched(10s));
  DdsAgentPort agents(link);
  DdsSwitchPort switches(link);
  peer.decide(run, 1, false, 0.0, 0.0);
  std::thread peers([&] {
    ASSERT_TRUE(await_step(peer, 0));
    std::this_thread::sleep_for(50ms);  // after the fiber suspended: the listener takes it
    peer.command(1, 0, 0.25);
    std::this_thread::sleep_for(200ms);
    peer.decide(run, 2, true, 0.5, 1.0);
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  std::vector<plant::SwitchDecision> next(1);
  std::vector<double> rewards(1);
  const long caller = thread_id();
  long after_step = 0, after_decisions = 0;
  agents.drive([&] {
    switches.first_decisions(next);
    agents.exchange(message(0, observation, reward), actions);
    after_step = thread_id();
    const std::vector<facl::TdSummary> td(1);
    const std::vector<std::uint8_t> learning(1);
    const std::vector<plant::AgentResult> results(1);
    switches.decide({1, td, learning, results, "success", 1, false}, rewards, next);
    after_decisions = thread_id();
  });
  peers.join();
  EXPECT_EQ(actions[0], 0.25);
  EXPECT_TRUE(next[0].learning_on);
  EXPECT_EQ(rewards[0], 1.0);
  EXPECT_NE(after_step, caller);
  EXPECT_EQ(after_decisions, caller);
}

}  // namespace
}  // namespace tdswitch::deploy
