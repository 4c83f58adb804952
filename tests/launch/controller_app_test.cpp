// launch/controller_app (with launch/node_app's sequence) against a fake node: a completed run
// saves the last episode's weights and says "complete"; a stopped one says "interrupted", keeps
// its last episode's weights in a checkpoint and exits 130; a failed one writes the error and
// rethrows; a resumed one starts from the checkpoint the launcher chose; one resumed after the
// last episode makes no node.
#include "launch/controller_app.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "launch/node_app_support.hpp"

#include "assembly/cli.hpp"
#include "deploy/drop_counters.hpp"
#include "facl/checkpoint.hpp"

namespace tdswitch::launch {

using assembly::GameSetup;
using assembly::LearningPhase;
using assembly::kExitOk;
using assembly::kExitSignal;
using assembly::make_game_setup;
using experiments::NodeCheckpoints;
using experiments::config_hash;

namespace {

namespace fs = std::filesystem;
using testing::kEpisodes;

enum class End { kComplete, kStopped, kFails };

// The actor's weights all `e` / 100: each episode's checkpoint holds a state of its own.
void mark(controllers::LlpAgent& agent, int e) {
  agent.reset_weights(Eigen::VectorXd::Constant(agent.policy().actor().size(), e / 100.0), agent.policy().critic());
}

// A controller node without DDS: reports the episodes after resume_after up to `last`, marking the
// agent before each, then ends as told.
class FakeController final : public DeployedNode {
 public:
  FakeController(const ControllerNodeSpec& spec, int last, End end)
      : agent_(spec.agent), resume_after_(spec.resume_after), on_reported_(spec.on_reported), last_(last), end_(end) {}
  deploy::NodeResult configure() override { return deploy::NodeResult::kDone; }
  deploy::NodeResult run() override {
    for (int e = std::max(0, resume_after_) + 1; e <= last_; ++e) {
      mark(agent_, e);
      if (on_reported_) on_reported_(e);
    }
    if (end_ == End::kFails) throw std::runtime_error("the plant was lost");
    return end_ == End::kStopped ? deploy::NodeResult::kInterrupted : deploy::NodeResult::kDone;
  }
  void shutdown() override {}
  nlohmann::json drops() const override {
    deploy::DropCounters d;
    d.stale = 3;
    return d.to_json();
  }

 private:
  controllers::LlpAgent& agent_;
  int resume_after_;
  std::function<void(int)> on_reported_;
  int last_;
  End end_;
};

struct Made {
  int count = 0;
  int resume_after = -99;
  double first_weight = -1.0;  // the agent's first actor weight when the node was made
};

ControllerNodeFactory fake(Made& made, int last, End end) {
  return [&made, last, end](const ControllerNodeSpec& spec) -> std::unique_ptr<DeployedNode> {
    ++made.count;
    made.resume_after = spec.resume_after;
    made.first_weight = spec.agent.policy().actor()(0);
    return std::make_unique<FakeController>(spec, last, end);
  };
}

struct ControllerAppTest : ::testing::Test {
  experiments::testing::TempDir dir{"controller-app"};
  NodeFlags flags = testing::deploy_flags();
  assembly::Config config = flags.assemble("test");
  AgentNodeOptions served{.agent = testing::first_agent(config), .out = (dir.path / "out").string(), .idle_timeout_s = 30};
  ControllerFiles files{.llp = testing::write_llp(config, dir.path).string(), .policy_out = {}};

  int run(int last, End end, Made& made) {
    ControllerApp app("test", flags, served, files, config);
    return app.run(fake(made, last, end));
  }
  fs::path policy() const { return fs::path(served.out) / "policies" / ("llp_" + served.agent + ".tdp"); }
  nlohmann::json summary() const { return testing::node_summary(served.out, "controller-" + served.agent); }
  std::string checkpoint(int e) const {
    NodeCheckpoints c(served.out, {flags.experiment, config_hash(config.to_yaml()), "controller/" + served.agent}, 1,
                      kEpisodes);
    return c.load(e);
  }
  // The actor weights the saved policy file holds for the served agent.
  Eigen::VectorXd saved_actor() const {
    return facl::read_policy_file(policy()).entry(served.agent + "/actor", policy().string()).params;
  }
  // The actor weights of episode e's checkpoint, loaded into a fresh agent as a resume would.
  Eigen::VectorXd checkpointed_actor(int e) const {
    const GameSetup setup = make_game_setup(config.game(), config, LearningPhase::kDeployment);
    auto agents = assembly::make_agents(setup, {served.agent}, 1);
    const std::string bytes = checkpoint(e);
    facl::StateReader in(bytes, "checkpoint " + std::to_string(e));
    agents[0].load_state(in);
    return agents[0].policy().actor();
  }
};

// Every weight equal to the mark of episode e (see mark()).
void expect_marked(const Eigen::VectorXd& actor, int e) {
  ASSERT_GT(actor.size(), 0);
  EXPECT_DOUBLE_EQ(actor.minCoeff(), e / 100.0);
  EXPECT_DOUBLE_EQ(actor.maxCoeff(), e / 100.0);
}

TEST_F(ControllerAppTest, ACompletedRunSavesThePolicyAndSaysComplete) {
  Made made;
  EXPECT_EQ(run(kEpisodes, End::kComplete, made), kExitOk);
  EXPECT_EQ(made.resume_after, -1);
  ASSERT_TRUE(fs::exists(policy()));
  expect_marked(saved_actor(), kEpisodes);  // the last episode's weights, not the LLP file's
  EXPECT_EQ(summary()["status"], "complete");
  EXPECT_EQ(summary()["role"], "controller/" + served.agent);
  EXPECT_EQ(summary()["dropped"]["stale"], 3);
  EXPECT_FALSE(summary().contains("error"));
}

TEST_F(ControllerAppTest, AStoppedNodeSaysInterruptedKeepsItsLastEpisodeAndExits130) {
  Made made;
  EXPECT_EQ(run(3, End::kStopped, made), kExitSignal);
  EXPECT_EQ(summary()["status"], "interrupted");
  EXPECT_FALSE(fs::exists(policy()));
  expect_marked(checkpointed_actor(3), 3);
}

TEST_F(ControllerAppTest, AFailedNodeWritesTheErrorAndRethrows) {
  Made made;
  EXPECT_THROW(run(2, End::kFails, made), std::runtime_error);
  EXPECT_EQ(summary()["status"], "failed");
  EXPECT_EQ(summary()["error"], "the plant was lost");
  EXPECT_FALSE(fs::exists(policy()));
}

TEST_F(ControllerAppTest, AResumedControllerStartsFromTheCheckpointTheLauncherChose) {
  Made first;
  ASSERT_EQ(run(3, End::kStopped, first), kExitSignal);
  flags.resume_from = 2;
  Made resumed;
  EXPECT_EQ(run(kEpisodes, End::kComplete, resumed), kExitOk);
  EXPECT_EQ(resumed.resume_after, 2);
  EXPECT_DOUBLE_EQ(resumed.first_weight, 0.02);  // episode 2's state, not 3's nor the file's
  EXPECT_EQ(summary()["status"], "complete");
}

TEST_F(ControllerAppTest, ResumedAfterTheLastEpisodeItMakesNoNodeAndSavesThePolicy) {
  Made first;
  ASSERT_EQ(run(kEpisodes, End::kComplete, first), kExitOk);
  fs::remove(policy());
  flags.resume_from = kEpisodes;
  Made resumed;
  EXPECT_EQ(run(kEpisodes, End::kComplete, resumed), kExitOk);
  EXPECT_EQ(resumed.count, 0);
  EXPECT_TRUE(fs::exists(policy()));
  EXPECT_EQ(summary()["status"], "complete");
}

TEST_F(ControllerAppTest, WithoutAnOutFolderItNeedsPolicyOutAndCannotResume) {
  served.out.clear();
  Made made;
  EXPECT_THROW(run(kEpisodes, End::kComplete, made), std::invalid_argument);
  files.policy_out = (dir.path / "mine.tdp").string();
  EXPECT_EQ(run(kEpisodes, End::kComplete, made), kExitOk);
  EXPECT_TRUE(fs::exists(files.policy_out));
  flags.resume_from = 1;
  EXPECT_THROW(run(kEpisodes, End::kComplete, made), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::launch
