// launch/plant_app against in-process peers (the agents and fixed switches called directly, as
// `tdswitch run` does): a completed run writes episodes.csv and summary.json with the transport's
// "dds" section; a run a signal stopped writes summary.failed.json with the error and throws
// Interrupted (exit 130); a lost peer's error is thrown as it is; a plant resumed after the last
// episode makes no peers.
#include "launch/plant_app.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "launch/node_app_support.hpp"

#include "assembly/cli.hpp"
#include "experiments/in_process_ports.hpp"
#include "switch/baseline_switches.hpp"

namespace tdswitch::launch {

using assembly::Config;
using assembly::kExitOk;

namespace {

namespace fs = std::filesystem;
using testing::kEpisodes;

// The agents, failing (as a port does when the shutdown guard fires) when episode `fail_at` starts.
class FailingAgents final : public plant::AgentPort {
 public:
  FailingAgents(plant::AgentPort& inner, int fail_at) : inner_(inner), fail_at_(fail_at) {}
  void start_episode(const plant::EpisodeStart& start) override {
    if (++started_ == fail_at_) throw std::runtime_error("stopped while waiting for the commands");
    inner_.start_episode(start);
  }
  void exchange(const plant::StepMessage& m, std::span<double> actions) override { inner_.exchange(m, actions); }
  void finish_episode(int e, std::span<facl::TdSummary> td) override { inner_.finish_episode(e, td); }

 private:
  plant::AgentPort& inner_;
  int fail_at_;
  int started_ = 0;
};

// What a test learns of its peers, which the application destroys before it returns.
struct Seen {
  int episodes = 0;
  bool shut_down = false;
};

class InProcessPeers final : public PlantPeers {
 public:
  InProcessPeers(const Config& config, const PlantPeersSpec& spec, int fail_at, bool signalled, Seen& seen)
      : seen_(seen),
        setup_(assembly::make_game_setup(config.game(), config, assembly::LearningPhase::kDeployment)),
        llps_(assembly::make_agents(setup_, spec.link.agents, 1)),
        agents_(llps_, spec.link.observation_size),
        failing_(agents_, fail_at),
        switches_(fixed_off(config, spec.link.units.size()), static_cast<int>(spec.link.agents.size())),
        signalled_(signalled) {}
  deploy::NodeResult configure() override { return deploy::NodeResult::kDone; }
  plant::AgentPort& agents() override { return failing_; }
  plant::SwitchPort& switches() override { return switches_; }
  void after_episode() override { ++seen_.episodes; }
  void drive(const std::function<void()>& body) override { body(); }
  void shutdown() override { seen_.shut_down = true; }
  bool interrupted() const override { return signalled_; }
  const deploy::PortCounters& counters() const override { return counters_; }
  const runtime::LoopRecorder& ticks() const override { return ticks_; }
 private:
  static std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> fixed_off(const Config& config, size_t units) {
    std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> s;
    for (size_t u = 0; u < units; ++u)
      s.push_back(std::make_unique<learning_switch::FixedSwitch>(false, assembly::switch_params_from(config)));
    return s;
  }
  Seen& seen_;
  assembly::GameSetup setup_;
  std::vector<controllers::LlpAgent> llps_;
  experiments::InProcessAgents agents_;
  FailingAgents failing_;
  experiments::InProcessSwitches switches_;
  bool signalled_;
  deploy::PortCounters counters_;
  runtime::LoopRecorder ticks_;
};

struct PlantAppTest : ::testing::Test {
  experiments::testing::TempDir dir{"plant-app"};
  NodeOptions node = [] {
    NodeOptions n;
    static_cast<NodeFlags&>(n) = testing::deploy_flags();
    return n;
  }();
  Config config = node.assemble("test");
  PlantFlags flags{.out = (dir.path / "out").string(), .step_timeout_s = 2, .episode_timeout_s = 5, .quiet = true};
  Seen seen;
  int made = 0;

  int run(int fail_at = -1, bool signalled = false) {
    PlantApp app(node, flags, config);
    return app.run([&](const PlantPeersSpec& spec) -> std::unique_ptr<PlantPeers> {
      ++made;
      return std::make_unique<InProcessPeers>(config, spec, fail_at, signalled, seen);
    });
  }
  nlohmann::json json(const std::string& name) const {
    return nlohmann::json::parse(experiments::testing::bytes(fs::path(flags.out) / name));
  }
};

TEST_F(PlantAppTest, ACompletedRunWritesItsEpisodesAndTheTransportsSummary) {
  EXPECT_EQ(run(), kExitOk);
  EXPECT_EQ(seen.episodes, kEpisodes);
  EXPECT_TRUE(seen.shut_down);
  EXPECT_TRUE(fs::exists(fs::path(flags.out) / "episodes.csv"));
  EXPECT_EQ(json("summary.json")["dds"]["run"], "unit");
  EXPECT_FALSE(fs::exists(fs::path(flags.out) / "summary.failed.json"));
}

TEST_F(PlantAppTest, AStoppedRunWritesTheFailedSummaryAndThrowsInterrupted) {
  EXPECT_THROW(run(2, true), facl::Interrupted);
  EXPECT_TRUE(seen.shut_down);
  EXPECT_EQ(json("summary.failed.json")["error"], "stopped while waiting for the commands");
}

TEST_F(PlantAppTest, ALostPeersErrorIsThrownAsItIs) {
  try {
    run(2, false);
    FAIL() << "the run did not fail";
  } catch (const facl::Interrupted&) {
    FAIL() << "a failure was reported as a stop";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "stopped while waiting for the commands");
  }
  EXPECT_TRUE(fs::exists(fs::path(flags.out) / "summary.failed.json"));
}

TEST_F(PlantAppTest, ResumedAfterTheLastEpisodeItMakesNoPeers) {
  ASSERT_EQ(run(), kExitOk);
  node.resume_from = kEpisodes;
  made = 0;
  EXPECT_EQ(run(), kExitOk);
  EXPECT_EQ(made, 0);
  EXPECT_EQ(json("summary.json")["dds"]["run"], "unit");
}

}  // namespace
}  // namespace tdswitch::launch
