// The scale-free learning switch: statistics standardised by the LLP's calibration of the episode's
// own mode (learning on or off), the scaled and anomaly rewards, and the exploration floor.
#include <cmath>

#include <gtest/gtest.h>

#include "switch/learning_switch.hpp"

namespace tdswitch::learning_switch {
namespace {

// off: std 0.02 +- 0.01, mean 0 +- 0.001; on: std 0.04 +- 0.02, mean 0 +- 0.002.
SwitchParams scaled_params(SwitchRewardKind reward) {
  SwitchParams p;
  p.learning = {0.1, 0.3, 0.9, -5.0, 5.0};
  p.rule = DecisionRule::kBernoulli;
  p.input = SwitchInputKind::kScaled;
  p.reward = reward;
  p.scaled_a = 2.0;
  p.scaled_d = 3.0;
  p.cost_on = 0.5;
  p.scale_off = {0.02, 0.01, 0.0, 0.001};
  p.scale_on = {0.04, 0.02, 0.0, 0.002};
  return p;
}

TEST(TdCalibration, StandardisesBothStatistics) {
  const TdCalibration c{0.02, 0.01, 0.001, 0.002};  // std median, spread, mean median, spread
  const facl::TdSummary z = c.standardise({-0.003, 0.08, 50});
  EXPECT_DOUBLE_EQ(z.mean, -2.0);  // (-0.003 - 0.001) / 0.002
  EXPECT_NEAR(z.std, 6.0, 1e-12);  // (0.08 - 0.02) / 0.01
  EXPECT_EQ(z.count, 50);
}

TEST(ScaledReward, UsesTheCalibrationOfTheEpisodesMode) {
  const SwitchParams p = scaled_params(SwitchRewardKind::kScaled);
  // Off: z = (mean 0.002 / 0.001 = 2, std (0.05 - 0.02) / 0.01 = 3): e^-(2/2)^2 + e^-(3/3)^2 = 2 e^-1.
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.002, 0.05, 10}, false, p), 2 * std::exp(-1.0), 1e-14);
  // On, the same statistics: z = (1, 0.5): e^-0.25 + e^-(0.5/3)^2 - 0.5.
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.002, 0.05, 10}, true, p), std::exp(-0.25) + std::exp(-1.0 / 36) - 0.5, 1e-14);
  // A std below its centre is no penalty: z_std = -1 counts as 0.
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.0, 0.01, 10}, false, p), 2.0, 1e-14);
}

TEST(AnomalyReward, LearningIsNotChargedForTheStd) {
  const SwitchParams p = scaled_params(SwitchRewardKind::kAnomaly);
  // Off it is the scaled reward: z_std = (0.11 - 0.02) / 0.01 = 9: e^0 + e^-9.
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.0, 0.11, 10}, false, p), 1.0 + std::exp(-9.0), 1e-14);
  // On the std term is 1 whatever the std; the cost is charged: 1 + 1 - 0.5.
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.0, 0.11, 10}, true, p), 1.5, 1e-14);
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.0, 0.04, 10}, true, p), 1.5, 1e-14);
  // So learning pays exactly when the off std term falls below 1 - cost_on: e^-(z/3)^2 < 0.5.
}

// The HLP's state is the filtered standardised statistics, each episode in the units of its mode.
TEST(ScaledInput, StateIsTheFilteredStandardisedStatistics) {
  SwitchParams p = scaled_params(SwitchRewardKind::kScaled);
  p.filter = 0.5;
  p.learning.beta = 0.0;  // a frozen actor at u = 0: the Bernoulli draws do not matter here
  facl::RuleBase rules({{-10.0, 10.0, 7}, {-10.0, 10.0, 7}});
  LearningSwitch sw(rules, p, facl::Rng(3), false);  // greedy: u = 0 -> off, every episode
  sw.first_decision();
  sw.after_episode(facl::TdSummary{0.001, 0.05, 10}, false);  // off: z = (1, 3); the filter starts here
  EXPECT_NEAR(sw.state()[0], 1.0, 1e-12);
  EXPECT_NEAR(sw.state()[1], 3.0, 1e-12);
  sw.after_episode(facl::TdSummary{-0.003, 0.01, 10}, false);  // off: z = (-3, -1) -> 0.5 (1, 3) + 0.5 (-3, -1)
  EXPECT_NEAR(sw.state()[0], -1.0, 1e-12);
  EXPECT_NEAR(sw.state()[1], 1.0, 1e-12);
}

TEST(ScaledInput, AnEpisodeWithLearningOnIsStandardisedByTheOnCalibration) {
  SwitchParams p = scaled_params(SwitchRewardKind::kScaled);
  facl::RuleBase rules({{-10.0, 10.0, 7}, {-10.0, 10.0, 7}});
  LearningSwitch sw(rules, p, facl::Rng(3), false);
  sw.policy().actor().setConstant(5.0);  // greedy u = 5 > 0: learning on
  ASSERT_TRUE(sw.first_decision().learning_on);
  sw.after_episode(facl::TdSummary{0.002, 0.08, 10}, false);  // on: z = (0.002 / 0.002, (0.08 - 0.04) / 0.02) = (1, 2)
  EXPECT_NEAR(sw.state()[0], 1.0, 1e-12);
  EXPECT_NEAR(sw.state()[1], 2.0, 1e-12);
}

TEST(ExploreFloor, BothDecisionsKeepBeingTried) {
  SwitchParams p = scaled_params(SwitchRewardKind::kScaled);
  p.learning.alpha = p.learning.beta = 0.0;  // nothing moves: u stays at the clip
  p.explore_floor = 0.2;
  facl::RuleBase rules({{-10.0, 10.0, 7}, {-10.0, 10.0, 7}});
  LearningSwitch sw(rules, p, facl::Rng(11), true);
  sw.policy().actor().setConstant(-5.0);  // p_on = 1 / (1 + e^5) = 0.0067 without the floor
  int on = sw.first_decision().learning_on;
  const int n = 20000;
  for (int e = 1; e < n; ++e) on += sw.after_episode(facl::TdSummary{0.0, 0.02, 10}, false).next.learning_on;
  // Bernoulli(0.2) over 20,000 draws: sd 0.0028; without the floor the share would be 0.0067.
  EXPECT_NEAR(static_cast<double>(on) / n, 0.2, 0.012);
}

TEST(ScaledSwitch, RefusesBadCalibrationAndFloor) {
  facl::RuleBase rules({{-10.0, 10.0, 7}, {-10.0, 10.0, 7}});
  SwitchParams p = scaled_params(SwitchRewardKind::kScaled);
  p.scale_on.std_spread = 0.0;
  EXPECT_THROW(LearningSwitch(rules, p, facl::Rng(1), true), std::invalid_argument);
  p = scaled_params(SwitchRewardKind::kScaled);
  p.explore_floor = 0.5;
  EXPECT_THROW(LearningSwitch(rules, p, facl::Rng(1), true), std::invalid_argument);
}

TEST(ScaledSwitch, SetCalibrationChangesTheUnits) {
  SwitchParams p = scaled_params(SwitchRewardKind::kScaled);
  facl::RuleBase rules({{-10.0, 10.0, 7}, {-10.0, 10.0, 7}});
  LearningSwitch sw(rules, p, facl::Rng(3), false);
  sw.set_calibration(p.a, p.d, {0.1, 0.05, 0.0, 0.01}, p.scale_on);
  sw.first_decision();
  sw.after_episode(facl::TdSummary{0.01, 0.2, 10}, false);  // z = (0.01 / 0.01, (0.2 - 0.1) / 0.05) = (1, 2)
  EXPECT_NEAR(sw.state()[0], 1.0, 1e-12);
  EXPECT_NEAR(sw.state()[1], 2.0, 1e-12);
}

}  // namespace
}  // namespace tdswitch::learning_switch
