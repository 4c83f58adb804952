// LlpAgent (docs/design.md 1 and 4): greedy clipped action and frozen parameters with learning off
// (TD still recorded), exploration and updates with learning on, terminal vs timeout TDs, determinism.
#include "controllers/llp_agent.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "facl/normal.hpp"

namespace tdswitch::controllers {
namespace {

using msg::StepStatus;

// 1 input, 3 MFs on [0, 2] (centres 0, 1, 2):
//   x = 0.25: (0.75, 0.25, 0)   x = 0.9: (0.1, 0.9, 0)   x = 1.5: (0, 0.5, 0.5)   x = 2: (0, 0, 1)
// Actor w = (3, -0.2, -4) (set directly, outside the action range so that the greedy clip shows),
// critic z = (1, 2, 4). alpha 0.5, beta 0.25, gamma 0.9; actions in [-1, 1].
//   u(0.25) = 0.75*3 + 0.25*(-0.2) = 2.2 -> clipped to 1     u(0.9) = 0.1*3 + 0.9*(-0.2) = 0.12
//   u(2) = -4 -> clipped to -1
//   V(0.25) = 0.75 + 0.5 = 1.25   V(0.9) = 0.1 + 1.8 = 1.9   V(1.5) = 1 + 2 = 3
LlpAgent tiny_agent(double sigma, std::uint64_t seed = 1) {
  LlpParams p;
  p.learning.alpha = 0.5;
  p.learning.beta = 0.25;
  p.learning.gamma = 0.9;
  p.sigma = sigma;
  p.action_min = -1.0;
  p.action_max = 1.0;
  LlpAgent agent(facl::RuleBase({facl::FuzzyPartition(0.0, 2.0, 3)}), p, facl::Rng(seed));
  agent.policy().actor() << 3.0, -0.2, -4.0;
  agent.policy().critic() << 1.0, 2.0, 4.0;
  return agent;
}

double obs(LlpAgent& a, double x, double reward, StepStatus status) {
  const double o[] = {x};
  return a.observe(o, reward, status);
}

TEST(LlpAgent, LearningOffActsGreedilyFreezesParametersAndRecordsTd) {
  LlpAgent agent = tiny_agent(0.9);
  const Eigen::VectorXd actor = agent.policy().actor();
  const Eigen::VectorXd critic = agent.policy().critic();
  agent.start_episode(false);
  EXPECT_FALSE(agent.learning());
  EXPECT_EQ(obs(agent, 0.25, 0.0, StepStatus::kFirst), 1.0);  // clip(2.2), no noise
  EXPECT_EQ(agent.td_summary().count, 0);                      // no transition yet
  EXPECT_NEAR(obs(agent, 0.9, 0.5, StepStatus::kRunning), 0.12, 1e-15);
  // delta = 0.5 + 0.9 * V(0.9) - V(0.25) = 0.5 + 1.71 - 1.25 = 0.96
  EXPECT_NEAR(agent.last_td(), 0.96, 1e-12);
  // Terminal: V_t+1 = 0, delta = -0.2 - V(0.9) = -2.1; no action once the episode is over.
  EXPECT_EQ(obs(agent, 1.5, -0.2, StepStatus::kTerminal), 0.0);
  EXPECT_NEAR(agent.last_td(), -2.1, 1e-12);
  const facl::TdSummary s = agent.td_summary();
  EXPECT_EQ(s.count, 2);
  EXPECT_NEAR(s.mean, -0.57, 1e-12);               // (0.96 - 2.1) / 2
  EXPECT_NEAR(s.std, 2.1637467504308354, 1e-12);   // |0.96 + 2.1| / sqrt(2) = 3.06 / 1.41421
  EXPECT_EQ(agent.policy().actor(), actor);
  EXPECT_EQ(agent.policy().critic(), critic);
  // The lower clip: u(2) = -4 -> -1.
  agent.start_episode(false);
  EXPECT_EQ(obs(agent, 2.0, 0.0, StepStatus::kFirst), -1.0);
}

TEST(LlpAgent, TimeoutBootstrapsTerminalDoesNot) {
  for (const bool terminal : {true, false}) {
    LlpAgent agent = tiny_agent(0.0);
    agent.start_episode(false);
    obs(agent, 0.25, 0.0, StepStatus::kFirst);
    obs(agent, 0.9, 0.5, StepStatus::kRunning);  // delta 0.96
    obs(agent, 1.5, -0.2, terminal ? StepStatus::kTerminal : StepStatus::kTimeout);
    if (terminal) {
      EXPECT_NEAR(agent.last_td(), -2.1, 1e-12);  // -0.2 + 0 - 1.9
    } else {
      EXPECT_NEAR(agent.last_td(), 0.6, 1e-12);   // -0.2 + 0.9 * 3 - 1.9
      EXPECT_NEAR(agent.td_summary().mean, 0.78, 1e-12);               // (0.96 + 0.6) / 2
      EXPECT_NEAR(agent.td_summary().std, 0.2545584412271571, 1e-12);  // 0.36 / sqrt(2)
    }
  }
}

// sigma = 0 and learning on: the executed action is clip(u), so the direction u' - u is non-zero
// exactly where the clip acted, and the whole update is deterministic.
TEST(LlpAgent, LearningOnUpdatesByHand) {
  LlpAgent agent = tiny_agent(0.0);
  agent.start_episode(true);
  EXPECT_TRUE(agent.learning());
  EXPECT_EQ(obs(agent, 0.25, 0.0, StepStatus::kFirst), 1.0);  // u = 2.2, u' = 1, u' - u = -1.2
  const double a2 = obs(agent, 0.9, 0.5, StepStatus::kRunning);
  EXPECT_NEAR(agent.last_td(), 0.96, 1e-12);
  // critic (8): z0 = 1 + 0.5*0.96*0.75 = 1.36, z1 = 2 + 0.5*0.96*0.25 = 2.12
  EXPECT_NEAR(agent.policy().critic()[0], 1.36, 1e-12);
  EXPECT_NEAR(agent.policy().critic()[1], 2.12, 1e-12);
  EXPECT_EQ(agent.policy().critic()[2], 4.0);
  // actor (4): w0 = 3 + 0.25*0.96*0.75*(-1.2) = 3 - 0.216 = 2.784 -> clipped to 1
  //            w1 = -0.2 + 0.25*0.96*0.25*(-1.2) = -0.2 - 0.072 = -0.272;  w2 not firing: stays -4
  EXPECT_EQ(agent.policy().actor()[0], 1.0);
  EXPECT_NEAR(agent.policy().actor()[1], -0.272, 1e-12);
  EXPECT_EQ(agent.policy().actor()[2], -4.0);
  // The next action uses the updated actor: 0.1*1 + 0.9*(-0.272) = 0.1 - 0.2448 = -0.1448
  EXPECT_NEAR(a2, -0.1448, 1e-12);
  // Terminal: delta = -0.2 - V'(0.9) = -0.2 - (0.1*1.36 + 0.9*2.12) = -0.2 - 2.044 = -2.244
  EXPECT_EQ(obs(agent, 1.5, -0.2, StepStatus::kTerminal), 0.0);
  EXPECT_NEAR(agent.last_td(), -2.244, 1e-12);
  EXPECT_NEAR(agent.policy().critic()[0], 1.2478, 1e-12);  // 1.36 + 0.5*(-2.244)*0.1 = 1.36 - 0.1122
  EXPECT_NEAR(agent.policy().critic()[1], 1.1102, 1e-12);  // 2.12 + 0.5*(-2.244)*0.9 = 2.12 - 1.0098
  EXPECT_NEAR(agent.policy().actor()[1], -0.272, 1e-12);   // u' - u = 0: the actor does not move
  EXPECT_EQ(agent.td_summary().count, 2);
  EXPECT_NEAR(agent.td_summary().mean, -0.642, 1e-12);             // (0.96 - 2.244) / 2
  EXPECT_NEAR(agent.td_summary().std, 2.2655701269216983, 1e-12);  // 3.204 / sqrt(2)
}

// With exploration, the executed action is clip(u + sigma N(0, 1)) from the agent's own generator
// (one facl::standard_normal() draw per step), and the actor update (4) uses that executed u'. The
// draw is replicated from the same seed.
TEST(LlpAgent, ExplorationUsesTheAgentsGeneratorAndTheExecutedAction) {
  constexpr std::uint64_t kSeed = 2718;
  LlpAgent agent = tiny_agent(0.9, kSeed);
  facl::Rng replica(kSeed);
  agent.start_episode(true);
  const double u = 0.12;  // u(0.9)
  const double executed = std::clamp(u + 0.9 * facl::standard_normal()(replica), -1.0, 1.0);
  EXPECT_NEAR(obs(agent, 0.9, 0.0, StepStatus::kFirst), executed, 1e-12);
  // Transition 0.9 -> 1.5 with r = 0.5: delta = 0.5 + 0.9*3 - 1.9 = 1.3
  obs(agent, 1.5, 0.5, StepStatus::kRunning);
  EXPECT_NEAR(agent.last_td(), 1.3, 1e-12);
  const double d = executed - u;
  EXPECT_NEAR(agent.policy().actor()[0], std::clamp(3.0 + 0.25 * 1.3 * 0.1 * d, -1.0, 1.0), 1e-12);
  EXPECT_NEAR(agent.policy().actor()[1], std::clamp(-0.2 + 0.25 * 1.3 * 0.9 * d, -1.0, 1.0), 1e-12);
  EXPECT_NEAR(agent.policy().critic()[0], 1.0 + 0.5 * 1.3 * 0.1, 1e-12);  // 1.065
  EXPECT_NEAR(agent.policy().critic()[1], 2.0 + 0.5 * 1.3 * 0.9, 1e-12);  // 2.585
}

TEST(LlpAgent, StartEpisodeClearsTheTdStatistics) {
  LlpAgent agent = tiny_agent(0.0);
  agent.start_episode(false);
  obs(agent, 0.25, 0.0, StepStatus::kFirst);
  obs(agent, 0.9, 0.5, StepStatus::kTimeout);
  EXPECT_EQ(agent.td_summary().count, 1);
  agent.start_episode(false);
  EXPECT_EQ(agent.td_summary().count, 0);
  obs(agent, 0.9, 0.0, StepStatus::kFirst);
  obs(agent, 1.5, 0.5, StepStatus::kTimeout);  // 0.5 + 2.7 - 1.9 = 1.3
  EXPECT_EQ(agent.td_summary().count, 1);
  EXPECT_NEAR(agent.td_summary().mean, 1.3, 1e-12);
}

facl::RuleBase hallway_rules() {
  return facl::RuleBase({{0.0, 15.0, 7}, {-1.0, 3.0, 7}, {-5.0, 5.0, 7}, {-1.0, 3.0, 7}});
}

// Plays `steps` steps of a fake stream of observations, with learning on, and returns the actions.
std::vector<double> play(LlpAgent& agent, int steps) {
  std::mt19937_64 world(5);  // the same observations for every agent
  std::uniform_real_distribution<double> pos(0.0, 15.0), vel(-1.0, 3.0), gap(-5.0, 5.0), r(-0.1, 0.1);
  std::vector<double> actions;
  agent.start_episode(true);
  for (int n = 0; n < steps; ++n) {
    const double o[] = {pos(world), vel(world), gap(world), vel(world)};
    const StepStatus s = n == 0 ? StepStatus::kFirst : (n == steps - 1 ? StepStatus::kTerminal : StepStatus::kRunning);
    actions.push_back(agent.observe(o, r(world), s));
  }
  return actions;
}

TEST(LlpAgent, SameSeedSameActionsOtherSeedOtherActions) {
  LlpParams p;
  p.learning = {0.5, 0.3, 0.995};
  p.sigma = 0.9;
  p.action_min = -2.0;
  p.action_max = 2.0;
  LlpAgent a(hallway_rules(), p, facl::make_rng(1, "diana"));
  LlpAgent b(hallway_rules(), p, facl::make_rng(1, "diana"));
  LlpAgent c(hallway_rules(), p, facl::make_rng(2, "diana"));
  const auto xa = play(a, 400), xb = play(b, 400), xc = play(c, 400);
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xc);
  EXPECT_EQ(a.policy().actor(), b.policy().actor());
  EXPECT_EQ(a.policy().critic(), b.policy().critic());
  EXPECT_FALSE(a.policy().actor().isZero(0.0)) << "learning on did not change the actor";
  EXPECT_FALSE(a.policy().critic().isZero(0.0)) << "learning on did not change the critic";
  for (double u : xa) {
    EXPECT_GE(u, -2.0);
    EXPECT_LE(u, 2.0);
  }
  // Weight clip = action range.
  EXPECT_LE(a.policy().actor().maxCoeff(), 2.0);
  EXPECT_GE(a.policy().actor().minCoeff(), -2.0);
}

TEST(LlpAgent, NegativeSigmaIsRejected) {
  LlpParams p;
  p.sigma = -0.1;
  EXPECT_THROW(LlpAgent(facl::RuleBase({facl::FuzzyPartition(0.0, 1.0, 2)}), p, facl::Rng(1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::controllers
