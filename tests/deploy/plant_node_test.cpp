// PlantNode against a fake controller and switch in this process (the runtime's DDS classes), on a
// run of its own: configure() names the peers that are missing or whose endpoints do not match,
// the node's ports count what they drop, and a signal ends a port's wait.
#include "deploy/plant_node.hpp"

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

using deploy::testing::take_within;
using runtime::testing::unique_run_id;

// Agent "a"'s controller (with every endpoint the plant matches) and switch, answered by hand.
// The roles may be others' (a rogue).
class FakePeers final {
 public:
  FakePeers(const std::string& run, const std::string& controller_role = "controller/a",
            const std::string& switch_role = "switch/a")
      : run_(run),
        controller_(participant_options(run, controller_role)),
        switch_(participant_options(run, switch_role)),
        publisher_(controller_, agent_partition_qos(run, "a")),
        subscriber_(controller_, partition_qos(run)),
        agent_subscriber_(controller_, agent_partition_qos(run, "a")),
        switch_publisher_(switch_, partition_qos(run)),
        start_topic_(make_topic<tdswitch_msg_EpisodeStart>(controller_)),
        observation_topic_(make_topic<tdswitch_msg_AgentObservation>(controller_)),
        command_topic_(make_topic<tdswitch_msg_AgentCommand>(controller_)),
        report_topic_(make_topic<tdswitch_msg_EpisodeReport>(controller_)),
        decision_topic_(make_topic<tdswitch_msg_SwitchDecision>(switch_)),
        start_reader_(make_reader(subscriber_, start_topic_)),
        observation_reader_(make_reader(agent_subscriber_, observation_topic_)),
        command_writer_(make_writer(publisher_, command_topic_)),
        report_writer_(make_writer(publisher_, report_topic_)),
        decision_writer_(make_writer(switch_publisher_, decision_topic_)),
        waitset_(controller_) {
    waitset_.attach(observation_reader_, 1);
  }

  // Until the plant's reader of commands sees ours.
  bool wait_matched(std::chrono::nanoseconds timeout) { return command_writer_.wait_for_readers(1, timeout); }

  // The step of the observation that arrives within `timeout`, or -1.
  int observed_step(std::chrono::nanoseconds timeout) {
    int step = -1;
    take_within(observation_reader_, waitset_, timeout, [&](const tdswitch_msg_AgentObservation& o) { step = o.step; });
    return step;
  }

  void command(const std::string& run, int step, double action) {
    tdswitch_msg_AgentCommand c{};
    c.agent = const_cast<char*>("a");
    c.run = const_cast<char*>(run.c_str());
    c.episode = 1;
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

PlantNodeOptions options(const std::string& run, double startup_timeout_s = 10.0) {
  PlantNodeOptions o;
  o.stop = deploy::testing::g_test_stop;
  o.link.run = run;
  o.link.agents = {"a"};
  o.link.units = {"a"};
  o.link.observation_size = 1;
  o.link.step_timeout = 10s;
  o.process = "plant_node_test";
  o.startup_timeout_s = startup_timeout_s;
  return o;
}

// What configure() threw: the roles a DiscoveryTimeout names, or the message of another error.
struct ConfigureError {
  std::vector<std::string> missing;
  std::string message;
};
ConfigureError configure_error(PlantNode& node) {
  try {
    node.configure();
  } catch (const DiscoveryTimeout& e) {
    return {e.missing(), e.what()};
  } catch (const std::exception& e) {
    return {{}, e.what()};
  }
  return {{}, "(nothing thrown)"};
}

plant::StepMessage first_step(const std::vector<double>& observation, const std::vector<double>& reward) {
  return {1, 0, msg::StepStatus::kFirst, observation, reward};
}

TEST(PlantNode, ConfigureNamesEveryMissingControllerAndSwitch) {
  PlantNode node(options(unique_run_id(), 1.0));
  const auto started = std::chrono::steady_clock::now();
  const ConfigureError e = configure_error(node);
  EXPECT_EQ(e.missing, (std::vector<std::string>{"controller/a", "switch/a"})) << e.message;
  EXPECT_GE(std::chrono::steady_clock::now() - started, 1s);
}

TEST(PlantNode, ConfigureNamesTheSwitchWhenOnlyTheControllerIsThere) {
  const std::string run = unique_run_id();
  Participant controller(participant_options(run, "controller/a"));
  PlantNode node(options(run, 1.0));
  const ConfigureError e = configure_error(node);
  EXPECT_EQ(e.missing, std::vector<std::string>{"switch/a"}) << e.message;
}

// Present but without endpoints: discovered, never matched; named after the start-up timeout.
TEST(PlantNode, ConfigureRefusesPeersWhoseEndpointsNeverMatch) {
  const std::string run = unique_run_id();
  Participant controller(participant_options(run, "controller/a"));
  Participant switch_unit(participant_options(run, "switch/a"));
  PlantNode node(options(run, 1.0));
  const auto started = std::chrono::steady_clock::now();
  const ConfigureError e = configure_error(node);
  EXPECT_TRUE(e.missing.empty());
  EXPECT_EQ(e.message.rfind("the peers of run " + run + " were discovered but their endpoints did not match within 1", 0),
            0u)
      << e.message;
  EXPECT_GE(std::chrono::steady_clock::now() - started, 1s);
}

// Configured against its peers: a command of another run and one from a participant that is not
// agent a's controller are dropped and counted by the node's port; the genuine one is applied.
TEST(PlantNode, ItsPortsCountWhatTheyDrop) {
  const std::string run = unique_run_id();
  FakePeers peers(run);
  PlantNode node(options(run));
  ASSERT_EQ(node.configure(), NodeResult::kDone);
  ASSERT_TRUE(peers.wait_matched(10s));
  FakePeers rogue(run, "rogue", "rogue-switch");  // after configure(): a claimant before it would stop the run
  ASSERT_TRUE(rogue.wait_matched(10s));

  std::thread controller([&] {
    ASSERT_EQ(peers.observed_step(10s), 0);
    peers.command(run + "-other", 0, 0.9);
    rogue.command(run, 0, 0.8);
    std::this_thread::sleep_for(300ms);  // both in before the genuine one
    peers.command(run, 0, 0.25);
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  node.agents().exchange(first_step(observation, reward), actions);
  controller.join();
  node.after_episode();
  node.shutdown();

  EXPECT_EQ(actions[0], 0.25);
  const DropCounters& d = node.counters().drops;
  EXPECT_EQ(d.wrong_run, 1u);
  EXPECT_EQ(d.foreign_writer, 1u);
  EXPECT_EQ(d.total(), 2u);
  EXPECT_EQ(node.counters().steps, 1u);
  EXPECT_FALSE(node.interrupted());
}

TEST(PlantNode, ASignalEndsAPortsWaitForCommands) {
  deploy::testing::InstalledStop stop;  // before the node: its options take the token
  const std::string run = unique_run_id();
  FakePeers peers(run);
  PlantNode node(options(run));  // the step timeout is 10 s
  ASSERT_EQ(node.configure(), NodeResult::kDone);
  std::thread signal([] {
    std::this_thread::sleep_for(300ms);
    ::raise(SIGINT);
  });
  const std::vector<double> observation{0.5}, reward{0.0};
  std::vector<double> actions{0.0};
  std::string error;
  const auto started = std::chrono::steady_clock::now();
  try {
    node.agents().exchange(first_step(observation, reward), actions);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  signal.join();
  EXPECT_EQ(error, "interrupted");
  EXPECT_LT(std::chrono::steady_clock::now() - started, 8s);
  EXPECT_TRUE(node.interrupted());
  node.shutdown();
}

TEST(PlantNode, ASignalWhileWaitingForThePeersEndsConfigureWithInterrupted) {
  deploy::testing::InstalledStop stop;  // before the node: its options take the token
  PlantNode node(options(unique_run_id()));
  std::thread signal([] {
    std::this_thread::sleep_for(300ms);
    ::raise(SIGINT);
  });
  EXPECT_EQ(node.configure(), NodeResult::kInterrupted);
  signal.join();
}

}  // namespace
}  // namespace tdswitch::deploy
