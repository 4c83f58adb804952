// ControllerNode against a fake plant in this process (the runtime's DDS classes), on a run of its
// own: configure() waits for the plant and names it when it is missing, run() answers each
// observation with the command the agent's policy computes, drops and counts a sample with a wrong
// field without answering it, and a signal ends either call with kInterrupted.
#include "deploy/controller_node.hpp"

#include "deploy/node_test_support.hpp"
#include "runtime/test_support.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <memory>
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
using msg::StepStatus;
using runtime::testing::unique_run_id;

// One input, greedy u(0.25) = 1, u(0.9) = 0.12 (tests/deploy/controller_protocol_test.cpp's agent).
controllers::LlpAgent tiny_agent() {
  controllers::LlpParams p;
  p.learning.alpha = 0.5;
  p.learning.beta = 0.25;
  p.learning.gamma = 0.9;
  p.sigma = 0.9;
  controllers::LlpAgent agent(facl::RuleBase({facl::FuzzyPartition(0.0, 2.0, 3)}), p, facl::Rng(1));
  agent.policy().actor() << 3.0, -0.2, -4.0;
  agent.policy().critic() << 1.0, 2.0, 4.0;
  return agent;
}

struct SentCommand {
  int episode = 0;
  int step = 0;
  double action = 0.0;
  double td = 0.0;
};

struct SentReport {
  int episode = 0;
  int steps = 0;
  double td_mean = 0.0;
  double td_std = 0.0;
  long long td_count = 0;
  bool learning_on = false;
};

Qos deep(TopicKind kind) {
  QosProfile p = topic_profile(kind);
  p.depth = 16;
  return make_qos(p);
}

// The plant's endpoints for agent "a", written and read by hand. `role` may be another's (a rogue).
class FakePlant final {
 public:
  FakePlant(const std::string& run, const std::string& role = "plant")
      : participant_(participant_options(run, role)),
        run_publisher_(participant_, partition_qos(run)),
        agent_publisher_(participant_, agent_partition_qos(run, "a")),
        agent_subscriber_(participant_, agent_partition_qos(run, "a")),
        start_topic_(make_topic<tdswitch_msg_EpisodeStart>(participant_)),
        observation_topic_(make_topic<tdswitch_msg_AgentObservation>(participant_)),
        command_topic_(make_topic<tdswitch_msg_AgentCommand>(participant_)),
        report_topic_(make_topic<tdswitch_msg_EpisodeReport>(participant_)),
        start_writer_(make_writer(run_publisher_, start_topic_)),
        observation_writer_(make_writer(agent_publisher_, observation_topic_)),
        command_reader_(agent_subscriber_, command_topic_, deep(TopicKind::kAgentCommand)),
        report_reader_(agent_subscriber_, report_topic_, deep(TopicKind::kEpisodeReport)),
        commands_(participant_),
        reports_(participant_) {
    commands_.attach(command_reader_, 1);
    reports_.attach(report_reader_, 1);
  }

  // Until the controller's endpoints matched ours (it made them in configure()).
  bool wait_matched(std::chrono::nanoseconds timeout) {
    return observation_writer_.wait_for_readers(1, timeout) && command_reader_.wait_for_writers(1, timeout);
  }

  void start(const std::string& run, int episode, bool learning) {
    tdswitch_msg_AgentLearning a{const_cast<char*>("a"), learning};
    tdswitch_msg_EpisodeStart s{};
    s.run = const_cast<char*>(run.c_str());
    s.episode = episode;
    s.learning._maximum = s.learning._length = 1;
    s.learning._buffer = &a;
    start_writer_.write(s);
  }

  void observe(const std::string& run, const std::string& agent, int episode, int step, StepStatus status, double x,
               double reward) {
    tdswitch_msg_AgentObservation o{};
    o.agent = const_cast<char*>(agent.c_str());
    o.run = const_cast<char*>(run.c_str());
    o.episode = episode;
    o.step = step;
    o.status = static_cast<tdswitch_msg_StepStatus>(status);
    o.observation._maximum = o.observation._length = 1;
    o.observation._buffer = &x;
    o.reward = reward;
    observation_writer_.write(o);
  }

  // The commands that arrive within `timeout` (stops at the first wake-up that brought some).
  std::vector<SentCommand> commands(std::chrono::nanoseconds timeout) {
    std::vector<SentCommand> got;
    take_within(command_reader_, commands_, timeout, [&](const tdswitch_msg_AgentCommand& c) {
      got.push_back({c.episode, c.step, c.action, c.td});
    });
    return got;
  }

  std::vector<SentReport> reports(std::chrono::nanoseconds timeout) {
    std::vector<SentReport> got;
    take_within(report_reader_, reports_, timeout, [&](const tdswitch_msg_EpisodeReport& r) {
      got.push_back({r.episode, r.steps, r.td_mean, r.td_std, r.td_count, r.learning_on});
    });
    return got;
  }

 private:
  Participant participant_;
  Publisher run_publisher_;
  Publisher agent_publisher_;
  Subscriber agent_subscriber_;
  Topic<tdswitch_msg_EpisodeStart> start_topic_;
  Topic<tdswitch_msg_AgentObservation> observation_topic_;
  Topic<tdswitch_msg_AgentCommand> command_topic_;
  Topic<tdswitch_msg_EpisodeReport> report_topic_;
  Writer<tdswitch_msg_EpisodeStart> start_writer_;
  Writer<tdswitch_msg_AgentObservation> observation_writer_;
  Reader<tdswitch_msg_AgentCommand> command_reader_;
  Reader<tdswitch_msg_EpisodeReport> report_reader_;
  WaitSet commands_;
  WaitSet reports_;
};

ControllerNodeOptions options(const std::string& run, int episodes = 1) {
  ControllerNodeOptions o;
  o.stop = deploy::testing::g_test_stop;
  o.run = run;
  o.agent = "a";
  o.process = "controller_node_test";
  o.startup_timeout = 10s;
  o.idle_timeout_s = 20.0;
  o.episodes = episodes;
  o.observation_size = 1;
  return o;
}

// A node and its fake plant, configured (the plant's participant first, as in a launch).
struct Rig {
  explicit Rig(int episodes = 1) : run(unique_run_id()), plant(run), node(options(run, episodes), agent) {}
  void configure() {
    ASSERT_EQ(node.configure(), NodeResult::kDone);
    ASSERT_TRUE(plant.wait_matched(10s));
  }
  std::string run;
  FakePlant plant;
  controllers::LlpAgent agent = tiny_agent();
  ControllerNode node;
};

TEST(ControllerNode, ConfigureNamesTheMissingPlantAfterTheStartupTimeout) {
  const std::string run = unique_run_id();
  controllers::LlpAgent agent = tiny_agent();
  ControllerNodeOptions o = options(run);
  o.startup_timeout = 1s;
  ControllerNode node(o, agent);
  const auto started = std::chrono::steady_clock::now();
  try {
    node.configure();
    ADD_FAILURE() << "configure() returned without a plant";
  } catch (const DiscoveryTimeout& e) {
    EXPECT_EQ(e.missing(), std::vector<std::string>{"plant"});
  }
  EXPECT_GE(std::chrono::steady_clock::now() - started, 1s);
  EXPECT_LT(std::chrono::steady_clock::now() - started, 8s);
}

TEST(ControllerNode, ASignalWhileWaitingForThePlantEndsConfigureWithInterrupted) {
  deploy::testing::InstalledStop stop;  // before the node: its options take the token
  controllers::LlpAgent agent = tiny_agent();
  ControllerNode node(options(unique_run_id()), agent);
  Background<NodeResult> configure([&] { return node.configure(); });
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(::raise(SIGINT), 0);
  const auto o = configure.get(8s);  // the start-up timeout is 10 s
  EXPECT_EQ(o.error, "");
  EXPECT_EQ(o.result, NodeResult::kInterrupted);
}

// The answers are those of the same agent fed the same observations (learning on: the same
// exploration stream too), and the report is its episode's TD summary.
TEST(ControllerNode, AnswersWithTheCommandsTheAgentsPolicyComputesAndReportsTheEpisode) {
  Rig rig;
  rig.configure();
  controllers::LlpAgent twin = tiny_agent();
  twin.start_episode(true);

  Background<NodeResult> run([&] { return rig.node.run(); });
  rig.plant.start(rig.run, 1, true);
  const std::vector<std::pair<double, double>> steps{{0.25, 0.0}, {0.9, 0.5}, {1.5, -0.2}};  // (x, reward)
  for (int step = 0; step < 3; ++step) {
    const StepStatus status = step == 0 ? StepStatus::kFirst : step == 2 ? StepStatus::kTerminal : StepStatus::kRunning;
    const auto [x, reward] = steps[static_cast<std::size_t>(step)];
    const double action = twin.observe(std::vector<double>{x}, reward, status);
    rig.plant.observe(rig.run, "a", 1, step, status, x, reward);
    const auto got = rig.plant.commands(10s);
    ASSERT_EQ(got.size(), 1u) << "step " << step;
    EXPECT_EQ(got[0].episode, 1);
    EXPECT_EQ(got[0].step, step);
    EXPECT_EQ(got[0].action, action) << "step " << step;
    EXPECT_EQ(got[0].td, twin.last_td()) << "step " << step;
  }
  const auto reports = rig.plant.reports(10s);
  const auto o = run.get(20s);
  EXPECT_EQ(o.error, "");
  EXPECT_EQ(o.result, NodeResult::kDone);
  rig.node.shutdown();

  ASSERT_EQ(reports.size(), 1u);
  const facl::TdSummary td = twin.td_summary();
  EXPECT_EQ(reports[0].episode, 1);
  EXPECT_EQ(reports[0].steps, 2);
  EXPECT_EQ(reports[0].td_count, 2);
  EXPECT_EQ(reports[0].td_mean, td.mean);
  EXPECT_EQ(reports[0].td_std, td.std);
  EXPECT_TRUE(reports[0].learning_on);
  EXPECT_EQ(rig.node.protocol().drops().total(), 0u);
}

// An observation of another run, one keyed for another agent in this agent's partition, and one
// from a participant that is not the plant: each dropped and counted, none answered; the genuine
// one after them is.
TEST(ControllerNode, DropsAndCountsObservationsWithAWrongFieldOrSenderWithoutAnsweringThem) {
  Rig rig;
  rig.configure();
  FakePlant rogue(rig.run, "rogue");
  ASSERT_TRUE(rogue.wait_matched(10s));
  Background<NodeResult> run([&] { return rig.node.run(); });
  rig.plant.start(rig.run, 1, false);

  rig.plant.observe(rig.run + "-other", "a", 1, 0, StepStatus::kFirst, 0.25, 0.0);
  rig.plant.observe(rig.run, "b", 1, 0, StepStatus::kFirst, 0.25, 0.0);
  rogue.observe(rig.run, "a", 1, 0, StepStatus::kFirst, 0.25, 0.0);
  EXPECT_TRUE(rig.plant.commands(1s).empty()) << "a bad observation was answered";
  rig.plant.observe(rig.run, "a", 1, 0, StepStatus::kFirst, 0.9, 0.0);
  const auto got = rig.plant.commands(10s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0].action, 0.12, 1e-15);  // greedy u(0.9): the genuine observation's answer
  rig.plant.observe(rig.run, "a", 1, 1, StepStatus::kTerminal, 0.9, 0.0);  // ends the run
  ASSERT_EQ(rig.plant.commands(10s).size(), 1u);
  const auto o = run.get(20s);
  EXPECT_EQ(o.result, NodeResult::kDone) << o.error;
  rig.node.shutdown();

  const DropCounters& d = rig.node.protocol().drops();
  EXPECT_EQ(d.wrong_run, 1u);
  EXPECT_EQ(d.unknown_agent, 1u);
  EXPECT_EQ(d.foreign_writer, 1u);
  EXPECT_EQ(d.foreign_roles, std::vector<std::string>{"rogue"});
  EXPECT_EQ(d.total(), 3u);
}

TEST(ControllerNode, ASignalDuringTheRunEndsItWithInterrupted) {
  deploy::testing::InstalledStop stop;  // before the node: its options take the token
  Rig rig(5);
  rig.configure();
  Background<NodeResult> run([&] { return rig.node.run(); });
  rig.plant.start(rig.run, 1, false);
  rig.plant.observe(rig.run, "a", 1, 0, StepStatus::kFirst, 0.25, 0.0);
  ASSERT_EQ(rig.plant.commands(10s).size(), 1u);
  ASSERT_EQ(::raise(SIGINT), 0);
  const auto o = run.get(10s);
  EXPECT_EQ(o.error, "");
  EXPECT_EQ(o.result, NodeResult::kInterrupted);
  rig.node.shutdown();
}

TEST(ControllerNode, APlantThatLeavesMidRunIsNamed) {
  const std::string run_id = unique_run_id();
  auto plant = std::make_unique<FakePlant>(run_id);
  controllers::LlpAgent agent = tiny_agent();
  ControllerNode node(options(run_id, 5), agent);
  ASSERT_EQ(node.configure(), NodeResult::kDone);
  ASSERT_TRUE(plant->wait_matched(10s));
  Background<NodeResult> run([&] { return node.run(); });
  plant->start(run_id, 1, false);
  plant->observe(run_id, "a", 1, 0, StepStatus::kFirst, 0.25, 0.0);
  ASSERT_EQ(plant->commands(10s).size(), 1u);
  plant.reset();  // a clean exit: discovery sees it at once
  const auto o = run.get(15s);
  EXPECT_FALSE(o.result.has_value());
  EXPECT_EQ(o.error, "lost participant plant (run " + run_id + ", episode 1)");
  node.shutdown();
}

}  // namespace
}  // namespace tdswitch::deploy
