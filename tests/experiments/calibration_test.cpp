// The LLP calibration (a function of the LLP alone) and the pretrained-weight resets of switch
// training over several LLPs.
#include "experiments/calibration.hpp"

#include <gtest/gtest.h>

#include "assembly/components.hpp"
#include "experiments/in_process_ports.hpp"

namespace tdswitch::experiments {

using assembly::make_game_setup;

namespace {

struct Fixture {
  assembly::Config config{"hallway"};
  assembly::GameSetup setup;
  Fixture() : setup((config.set("switch.calibration_episodes", "20", "test"), make_game_setup("hallway", config))) {}
  std::vector<controllers::LlpAgent> agents(std::uint64_t seed, double actor_weight) {
    auto a = assembly::make_agents(setup, setup.game->agent_names(), seed);
    for (auto& x : a) x.policy().actor().setConstant(actor_weight);  // push right: the agents reach the end
    return a;
  }
};

TEST(CalibrateLlp, DependsOnTheWeightsNotOnTheAgentsStreams) {
  Fixture f;
  const auto a = f.agents(1, 1.0), b = f.agents(2, 1.0);
  const LlpCalibration ca = calibrate_llp(f.setup, a, f.config), cb = calibrate_llp(f.setup, b, f.config);
  EXPECT_EQ(ca.episodes, 20);
  EXPECT_GT(ca.median_td_std, 0.0);
  EXPECT_EQ(ca.median_td_std, cb.median_td_std);  // bit for bit
  EXPECT_EQ(ca.off.std_median, cb.off.std_median);
  EXPECT_EQ(ca.on.std_spread, cb.on.std_spread);
  EXPECT_EQ(ca.on.mean_median, cb.on.mean_median);
  // Other weights, another calibration.
  const LlpCalibration cc = calibrate_llp(f.setup, f.agents(1, 2.0), f.config);
  EXPECT_NE(ca.off.std_median, cc.off.std_median);
}

TEST(CalibrateLlp, LeavesTheAgentsAlone) {
  Fixture f;
  const auto a = f.agents(1, 1.0);
  auto copy = a;
  calibrate_llp(f.setup, copy, f.config);  // takes them by const reference; learning runs on copies
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(copy[i].policy().actor(), a[i].policy().actor());
    EXPECT_EQ(copy[i].policy().critic(), a[i].policy().critic());
  }
}

TEST(CalibrateLlp, CalibratesTheTwoModesApart) {
  // Learning episodes explore and update the critic, so their TD statistics differ from greedy ones.
  Fixture f;
  const LlpCalibration c = calibrate_llp(f.setup, f.agents(1, 1.0), f.config);
  EXPECT_NE(c.on.std_median, c.off.std_median);
  EXPECT_GT(c.on.std_spread, 0.0);
  EXPECT_GT(c.off.std_spread, 0.0);
}

TEST(InProcessAgents, ResetsCycleThroughThePretrainedSets) {
  Fixture f;
  auto agents = f.agents(1, 0.0);
  InProcessAgents port(agents, f.setup.game->observation_size());
  std::vector<InProcessAgents::Weights> sets(2);
  for (int s = 0; s < 2; ++s)
    for (const auto& a : agents)
      sets[s].emplace_back(Eigen::VectorXd::Constant(a.policy().actor().size(), s + 1.0),
                           Eigen::VectorXd::Constant(a.policy().critic().size(), -(s + 1.0)));
  std::vector<size_t> told;
  port.reset_at_changes(sets, [&](size_t s) { told.push_back(s); });
  const std::vector<std::uint8_t> learning(agents.size(), 0);
  auto start = [&](int episode, bool changed) {
    port.start_episode({episode, &f.setup.nominal, changed, learning});
  };
  start(1, false);
  EXPECT_EQ(agents[0].policy().actor()[0], 0.0);  // no change yet: the agents keep their weights
  start(2, true);
  EXPECT_EQ(agents[0].policy().actor()[0], 2.0);  // first change: set 1
  EXPECT_EQ(agents[1].policy().critic()[5], -2.0);
  start(3, false);
  start(4, true);
  EXPECT_EQ(agents[1].policy().actor()[7], 1.0);  // second change: set 0
  start(5, true);
  EXPECT_EQ((std::vector<size_t>{1, 0, 1}), told);
}

}  // namespace
}  // namespace tdswitch::experiments
