// SwitchNode against a fake plant and a fake controller in this process (the runtime's DDS classes),
// on a run of its own: configure() waits for the plant, run() decides from the served agent's report
// and the plant's outcome as its policy says, drops and counts a sample with a wrong field or sender
// without deciding on it, and a signal ends it with kInterrupted.
#include "deploy/switch_node.hpp"

#include "deploy/node_test_support.hpp"
#include "runtime/test_support.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "runtime/topics.hpp"

namespace tdswitch::deploy {
namespace {

using namespace std::chrono_literals;
using namespace tdswitch::runtime;

using deploy::testing::Background;
using deploy::testing::take_within;
using runtime::testing::unique_run_id;

// Decides learning on for episode 1, then off with output 0.25 and reward 2.5; keeps what it saw.
class RecordingPolicy final : public learning_switch::SwitchPolicy {
 public:
  learning_switch::Decision first_decision() override { return {true, 0.5}; }
  learning_switch::SwitchStep after_episode(const learning_switch::EpisodeSummary& episode, bool period_ends) override {
    seen.push_back(episode);
    period_ended.push_back(period_ends);
    return {2.5, {false, 0.25}};
  }
  std::vector<learning_switch::EpisodeSummary> seen;
  std::vector<bool> period_ended;
};

struct SentDecision {
  int episode = 0;
  bool learning_on = false;
  double output = 0.0;
  double reward = 0.0;
};

Qos deep(TopicKind kind) {
  QosProfile p = topic_profile(kind);
  p.depth = 16;
  return make_qos(p);
}

// The plant's side for the switch: EpisodeResult out, SwitchDecision in (the run's partition).
class FakePlant final {
 public:
  explicit FakePlant(const std::string& run, const std::string& role = "plant")
      : participant_(participant_options(run, role)),
        publisher_(participant_, partition_qos(run)),
        subscriber_(participant_, partition_qos(run)),
        result_topic_(make_topic<tdswitch_msg_EpisodeResult>(participant_)),
        decision_topic_(make_topic<tdswitch_msg_SwitchDecision>(participant_)),
        result_writer_(make_writer(publisher_, result_topic_)),
        decision_reader_(subscriber_, decision_topic_, deep(TopicKind::kSwitchDecision)),
        waitset_(participant_) {
    waitset_.attach(decision_reader_, 1);
  }
  bool wait_matched(std::chrono::nanoseconds timeout) { return result_writer_.wait_for_readers(1, timeout); }
  void result(const std::string& run, int episode, bool success) {
    tdswitch_msg_EpisodeResult r{};
    r.agent = const_cast<char*>("a");
    r.run = const_cast<char*>(run.c_str());
    r.episode = episode;
    r.outcome = const_cast<char*>(success ? "success" : "timeout");
    r.success = success;
    result_writer_.write(r);
  }
  std::vector<SentDecision> decisions(std::chrono::nanoseconds timeout) {
    std::vector<SentDecision> got;
    take_within(decision_reader_, waitset_, timeout, [&](const tdswitch_msg_SwitchDecision& d) {
      got.push_back({d.episode, d.learning_on, d.hlp_output, d.hlp_reward});
    });
    return got;
  }

 private:
  Participant participant_;
  Publisher publisher_;
  Subscriber subscriber_;
  Topic<tdswitch_msg_EpisodeResult> result_topic_;
  Topic<tdswitch_msg_SwitchDecision> decision_topic_;
  Writer<tdswitch_msg_EpisodeResult> result_writer_;
  Reader<tdswitch_msg_SwitchDecision> decision_reader_;
  WaitSet waitset_;
};

// A controller's EpisodeReport writer in agent "a"'s partition; `role` may be another's (a rogue).
class FakeController final {
 public:
  FakeController(const std::string& run, const std::string& role)
      : participant_(participant_options(run, role)),
        publisher_(participant_, agent_partition_qos(run, "a")),
        topic_(make_topic<tdswitch_msg_EpisodeReport>(participant_)),
        writer_(make_writer(publisher_, topic_)) {}
  bool wait_matched(std::chrono::nanoseconds timeout) { return writer_.wait_for_readers(1, timeout); }
  void report(const std::string& run, const std::string& agent, int episode, double td_mean, double td_std) {
    tdswitch_msg_EpisodeReport r{};
    r.agent = const_cast<char*>(agent.c_str());
    r.run = const_cast<char*>(run.c_str());
    r.episode = episode;
    r.td_mean = td_mean;
    r.td_std = td_std;
    r.td_count = 10;
    r.steps = 10;
    r.outcome = const_cast<char*>("");
    writer_.write(r);
  }

 private:
  Participant participant_;
  Publisher publisher_;
  Topic<tdswitch_msg_EpisodeReport> topic_;
  Writer<tdswitch_msg_EpisodeReport> writer_;
};

SwitchNodeOptions options(const std::string& run) {
  SwitchNodeOptions o;
  o.stop = deploy::testing::g_test_stop;
  o.run = run;
  o.unit = "a";
  o.served = {"a"};
  o.agents = {"a"};
  o.process = "switch_node_test";
  o.startup_timeout = 10s;
  o.idle_timeout_s = 20.0;
  o.episodes = 1;
  return o;
}

// The node for agent "a" of a one-episode run whose environment changes with episode 2, with its
// plant and controller; configured, and the first decision read.
struct Rig {
  Rig()
      : run(unique_run_id()),
        plant(run),
        controller(run, "controller/a"),
        schedule(plant::EnvironmentSchedule::fixed(msg::Environment({{"mass", 1.0}}), {{2, {{"mass", 2.0}}}})),
        node(options(run), policy, schedule) {}
  void configure() {
    ASSERT_EQ(node.configure(), NodeResult::kDone);
    ASSERT_TRUE(plant.wait_matched(10s));
    ASSERT_TRUE(controller.wait_matched(10s));
  }
  std::string run;
  FakePlant plant;
  FakeController controller;
  RecordingPolicy policy;
  plant::EnvironmentSchedule schedule;
  SwitchNode node;
};

TEST(SwitchNode, ConfigureNamesTheMissingPlantAfterTheStartupTimeout) {
  RecordingPolicy policy;
  const auto schedule = plant::EnvironmentSchedule::fixed(msg::Environment({{"mass", 1.0}}), {});
  SwitchNodeOptions o = options(unique_run_id());
  o.startup_timeout = 1s;
  SwitchNode node(o, policy, schedule);
  try {
    node.configure();
    ADD_FAILURE() << "configure() returned without a plant";
  } catch (const DiscoveryTimeout& e) {
    EXPECT_EQ(e.missing(), std::vector<std::string>{"plant"});
  }
}

TEST(SwitchNode, DecidesFromTheReportAndTheOutcomeAsItsPolicySays) {
  Rig rig;
  rig.configure();
  Background<NodeResult> run([&] { return rig.node.run(); });
  const auto first = rig.plant.decisions(10s);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].episode, 1);
  EXPECT_TRUE(first[0].learning_on);
  EXPECT_EQ(first[0].output, 0.5);
  EXPECT_EQ(first[0].reward, 0.0);

  rig.controller.report(rig.run, "a", 1, 0.125, 0.75);
  EXPECT_TRUE(rig.plant.decisions(500ms).empty()) << "decided before the plant's outcome";
  rig.plant.result(rig.run, 1, false);
  const auto next = rig.plant.decisions(10s);
  const auto o = run.get(20s);
  EXPECT_EQ(o.result, NodeResult::kDone) << o.error;
  rig.node.shutdown();

  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].episode, 2);
  EXPECT_FALSE(next[0].learning_on);
  EXPECT_EQ(next[0].output, 0.25);
  EXPECT_EQ(next[0].reward, 2.5);
  ASSERT_EQ(rig.policy.seen.size(), 1u);
  EXPECT_EQ(rig.policy.seen[0].td.mean, 0.125);
  EXPECT_EQ(rig.policy.seen[0].td.std, 0.75);
  EXPECT_EQ(rig.policy.seen[0].td.count, 10);
  EXPECT_FALSE(rig.policy.seen[0].success);
  EXPECT_EQ(rig.policy.period_ended, std::vector<bool>{true}) << "episode 2 starts the scheduled change";
  EXPECT_EQ(rig.node.drops().total(), 0u);
}

// A report of another run, one of another agent in this agent's partition, one from a participant
// that is not agent a's controller, and an outcome of another run: each dropped and counted, none
// decided on; the policy sees only the genuine ones that come after them.
TEST(SwitchNode, DropsAndCountsSamplesWithAWrongFieldOrSenderWithoutDecidingOnThem) {
  Rig rig;
  rig.configure();
  FakeController rogue(rig.run, "controller/b");
  ASSERT_TRUE(rogue.wait_matched(10s));
  Background<NodeResult> run([&] { return rig.node.run(); });
  ASSERT_EQ(rig.plant.decisions(10s).size(), 1u);

  rig.controller.report(rig.run + "-other", "a", 1, 9.0, 9.0);
  rig.controller.report(rig.run, "b", 1, 8.0, 8.0);
  rogue.report(rig.run, "a", 1, 7.0, 7.0);
  rig.plant.result(rig.run + "-other", 1, true);
  std::this_thread::sleep_for(500ms);  // all of them in before the genuine ones
  rig.plant.result(rig.run, 1, true);
  EXPECT_TRUE(rig.plant.decisions(1s).empty()) << "decided on a bad report";
  rig.controller.report(rig.run, "a", 1, 0.125, 0.75);
  ASSERT_EQ(rig.plant.decisions(10s).size(), 1u);
  const auto o = run.get(20s);
  EXPECT_EQ(o.result, NodeResult::kDone) << o.error;
  rig.node.shutdown();

  ASSERT_EQ(rig.policy.seen.size(), 1u);
  EXPECT_EQ(rig.policy.seen[0].td.mean, 0.125);
  EXPECT_TRUE(rig.policy.seen[0].success);
  const DropCounters& d = rig.node.drops();
  EXPECT_EQ(d.wrong_run, 2u);
  EXPECT_EQ(d.unknown_agent, 1u);
  EXPECT_EQ(d.foreign_writer, 1u);
  EXPECT_EQ(d.foreign_roles, std::vector<std::string>{"controller/b"});
  EXPECT_EQ(d.total(), 4u);
}

TEST(SwitchNode, ASignalDuringTheRunEndsItWithInterrupted) {
  deploy::testing::InstalledStop stop;  // before the node: its options take the token
  Rig rig;
  rig.configure();
  Background<NodeResult> run([&] { return rig.node.run(); });
  ASSERT_EQ(rig.plant.decisions(10s).size(), 1u);
  ASSERT_EQ(::raise(SIGINT), 0);
  const auto o = run.get(10s);
  EXPECT_EQ(o.error, "");
  EXPECT_EQ(o.result, NodeResult::kInterrupted);
  EXPECT_TRUE(rig.policy.seen.empty());
  rig.node.shutdown();
}

// Resumed after episode 3: the plant holds the decision for episode 4 already, so none is published
// until episode 4's report and outcome are in.
TEST(SwitchNode, AResumedSwitchPublishesNoFirstDecision) {
  const std::string run_id = unique_run_id();
  FakePlant plant(run_id);
  FakeController controller(run_id, "controller/a");
  RecordingPolicy policy;
  const auto schedule = plant::EnvironmentSchedule::fixed(msg::Environment({{"mass", 1.0}}), {});
  SwitchNodeOptions o = options(run_id);
  o.resume_after = 3;
  o.episodes = 4;
  SwitchNode node(o, policy, schedule);
  ASSERT_EQ(node.configure(), NodeResult::kDone);
  ASSERT_TRUE(plant.wait_matched(10s));
  ASSERT_TRUE(controller.wait_matched(10s));
  Background<NodeResult> run([&] { return node.run(); });
  EXPECT_TRUE(plant.decisions(1s).empty()) << "a first decision after a resume";
  controller.report(run_id, "a", 4, 0.0, 0.5);
  plant.result(run_id, 4, true);
  const auto next = plant.decisions(10s);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].episode, 5);
  EXPECT_EQ(run.get(20s).result, NodeResult::kDone);
  node.shutdown();
}

}  // namespace
}  // namespace tdswitch::deploy
