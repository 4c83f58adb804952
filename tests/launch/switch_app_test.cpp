// launch/switch_app against a fake node: each decision checkpoints the switch's episode, counted
// from the episode it resumed after; a stopped node says "interrupted" and exits 130; a failed one
// writes the error; a switch of a fixed mode saves no policy file.
#include "launch/switch_app.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "launch/node_app_support.hpp"

#include "assembly/cli.hpp"
#include "deploy/drop_counters.hpp"

namespace tdswitch::launch {

using assembly::kExitOk;
using assembly::kExitSignal;
using experiments::NodeCheckpoints;
using experiments::config_hash;

namespace {

namespace fs = std::filesystem;
using testing::kEpisodes;

enum class End { kComplete, kStopped, kFails };

// A switch node without DDS: the decisions of the episodes after resume_after up to `last`.
class FakeSwitch final : public DeployedNode {
 public:
  FakeSwitch(const SwitchNodeSpec& spec, int last, End end)
      : policy_(spec.policy), resume_after_(spec.resume_after), last_(last), end_(end) {}
  deploy::NodeResult configure() override { return deploy::NodeResult::kDone; }
  deploy::NodeResult run() override {
    (void)policy_.first_decision();
    for (int e = resume_after_ + 1; e <= last_; ++e) (void)policy_.after_episode(facl::TdSummary{}, false);
    if (end_ == End::kFails) throw std::runtime_error("no report for 60 s");
    return end_ == End::kStopped ? deploy::NodeResult::kInterrupted : deploy::NodeResult::kDone;
  }
  void shutdown() override {}
  nlohmann::json drops() const override { return deploy::DropCounters{}.to_json(); }

 private:
  learning_switch::SwitchPolicy& policy_;
  int resume_after_;
  int last_;
  End end_;
};

struct SwitchAppTest : ::testing::Test {
  experiments::testing::TempDir dir{"switch-app"};
  NodeFlags flags = [] {
    NodeFlags f = testing::deploy_flags();
    f.config.sets.push_back("switch.mode=off");
    return f;
  }();
  assembly::Config config = flags.assemble("test");
  // hallway's switch.scope is team: one switch decides for both agents.
  AgentNodeOptions served{.agent = "team", .out = (dir.path / "out").string(), .idle_timeout_s = 60};
  int made = 0;
  int resume_after = -99;

  int run(int last, End end) {
    SwitchApp app(flags, served, "", "", config);
    return app.run([&](const SwitchNodeSpec& spec) -> std::unique_ptr<DeployedNode> {
      ++made;
      resume_after = spec.resume_after;
      EXPECT_EQ(spec.served, assembly::make_game_setup(config.game(), config).game->agent_names());
      EXPECT_EQ(spec.episodes, kEpisodes);
      return std::make_unique<FakeSwitch>(spec, last, end);
    });
  }
  nlohmann::json summary() const { return testing::node_summary(served.out, "switch-" + served.agent); }
  bool has_checkpoint(int e) const {
    NodeCheckpoints c(served.out, {flags.experiment, config_hash(config.to_yaml()), "switch/" + served.agent}, 1,
                      kEpisodes);
    try {
      (void)c.load(e);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
};

TEST_F(SwitchAppTest, ACompletedRunCheckpointsEveryEpisodeAndSaysComplete) {
  EXPECT_EQ(run(kEpisodes, End::kComplete), kExitOk);
  EXPECT_EQ(resume_after, 0);
  EXPECT_TRUE(has_checkpoint(kEpisodes));
  EXPECT_EQ(summary()["status"], "complete");
  EXPECT_FALSE(fs::exists(fs::path(served.out) / "policies"));  // switch.mode=off has no policy file
}

TEST_F(SwitchAppTest, AResumedSwitchCountsItsEpisodesFromTheChosenOne) {
  ASSERT_EQ(run(2, End::kStopped), kExitSignal);
  flags.resume_from = 2;
  EXPECT_EQ(run(3, End::kStopped), kExitSignal);
  EXPECT_EQ(resume_after, 2);
  EXPECT_TRUE(has_checkpoint(3));  // the decision after episode 3, not a second episode 1
  EXPECT_EQ(summary()["status"], "interrupted");
}

TEST_F(SwitchAppTest, AFailedNodeWritesTheErrorAndRethrows) {
  EXPECT_THROW(run(1, End::kFails), std::runtime_error);
  EXPECT_EQ(summary()["status"], "failed");
  EXPECT_EQ(summary()["error"], "no report for 60 s");
}

TEST_F(SwitchAppTest, ResumedAfterTheLastEpisodeItMakesNoNode) {
  ASSERT_EQ(run(kEpisodes, End::kComplete), kExitOk);
  flags.resume_from = kEpisodes;
  made = 0;
  EXPECT_EQ(run(kEpisodes, End::kComplete), kExitOk);
  EXPECT_EQ(made, 0);
  EXPECT_EQ(summary()["status"], "complete");
}

TEST_F(SwitchAppTest, AnAgentThatIsNoSwitchUnitIsRefused) {
  served.agent = "nobody";
  EXPECT_THROW(run(kEpisodes, End::kComplete), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::launch
