// ActorCritic (docs/design.md 1.3-1.4): TD (7), critic (8), actor (4) with the weight clip; hand-computed on
// a tiny system, and sparse == dense on random systems.
#include "facl/actor_critic.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "facl/dense_reference.hpp"

namespace tdswitch::facl {
namespace {

// 1 input, 3 MFs on [0, 2]: centres 0, 1, 2, spacing 1.
//   x = 0.25: mu = (0.75, 0.25, 0)
//   x = 1.5:  mu = (0, 0.5, 0.5)
// Actor w = (0.5, -0.2, 0.8), critic z = (1, 2, 4); alpha 0.5, beta 0.25, gamma 0.9, clip [-1, 1].
class TinyActorCritic : public ::testing::Test {
 protected:
  TinyActorCritic() : ac_(RuleBase({FuzzyPartition(0.0, 2.0, 3)}), {0.5, 0.25, 0.9, -1.0, 1.0}) {
    ac_.actor() << 0.5, -0.2, 0.8;
    ac_.critic() << 1.0, 2.0, 4.0;
    const double x_now[] = {0.25};
    const double x_next[] = {1.5};
    ac_.rules().fire(x_now, now_);
    ac_.rules().fire(x_next, next_);
  }
  ActorCritic ac_;
  Firing now_;
  Firing next_;
};

TEST_F(TinyActorCritic, ValuesAndAction) {
  EXPECT_NEAR(ac_.value(now_), 1.25, 1e-15);   // V_t   = 0.75*1 + 0.25*2
  EXPECT_NEAR(ac_.value(next_), 3.0, 1e-15);   // V_t+1 = 0.5*2 + 0.5*4
  EXPECT_NEAR(ac_.action(now_), 0.325, 1e-15); // u     = 0.75*0.5 + 0.25*(-0.2) = 0.375 - 0.05
}

TEST_F(TinyActorCritic, TemporalDifferenceNonTerminalAndTerminal) {
  // Non-terminal: delta = r + gamma V_t+1 - V_t = 0.5 + 0.9*3 - 1.25 = 1.95
  EXPECT_NEAR(ac_.temporal_difference(0.5, now_, &next_), 1.95, 1e-12);
  // Terminal: V_t+1 = 0, delta = 0.5 - 1.25 = -0.75
  EXPECT_NEAR(ac_.temporal_difference(0.5, now_, nullptr), -0.75, 1e-12);
}

TEST_F(TinyActorCritic, UpdateWithoutClip) {
  const double delta = ac_.temporal_difference(0.5, now_, &next_);  // 1.95
  ac_.update(now_, delta, 0.5);  // direction u' - u = 0.5, e.g. u' = 0.825
  // critic (8): z_l += alpha delta phi_l
  EXPECT_NEAR(ac_.critic()[0], 1.73125, 1e-12);  // 1 + 0.5*1.95*0.75 = 1 + 0.73125
  EXPECT_NEAR(ac_.critic()[1], 2.24375, 1e-12);  // 2 + 0.5*1.95*0.25 = 2 + 0.24375
  EXPECT_EQ(ac_.critic()[2], 4.0);               // phi_2 = 0: untouched
  // actor (4): w_l += beta delta phi_l (u' - u)
  EXPECT_NEAR(ac_.actor()[0], 0.6828125, 1e-12);   // 0.5 + 0.25*1.95*0.75*0.5 = 0.5 + 0.1828125
  EXPECT_NEAR(ac_.actor()[1], -0.1390625, 1e-12);  // -0.2 + 0.25*1.95*0.25*0.5 = -0.2 + 0.0609375
  EXPECT_EQ(ac_.actor()[2], 0.8);
}

TEST_F(TinyActorCritic, UpdateWhereTheUpperClipBites) {
  const double delta = ac_.temporal_difference(0.5, now_, &next_);  // 1.95
  ac_.update(now_, delta, 2.0);
  EXPECT_EQ(ac_.actor()[0], 1.0);                 // 0.5 + 0.25*1.95*0.75*2 = 1.23125 -> clipped to 1
  EXPECT_NEAR(ac_.actor()[1], 0.04375, 1e-12);    // -0.2 + 0.25*1.95*0.25*2 = -0.2 + 0.24375
  EXPECT_EQ(ac_.actor()[2], 0.8);
  EXPECT_NEAR(ac_.critic()[0], 1.73125, 1e-12);   // the critic is never clipped
}

TEST_F(TinyActorCritic, TerminalUpdateWhereTheLowerClipBites) {
  ac_.actor() << 0.5, -0.9, 0.8;
  const double delta = ac_.temporal_difference(0.5, now_, nullptr);  // -0.75
  ac_.update(now_, delta, 4.0);
  EXPECT_NEAR(ac_.actor()[0], -0.0625, 1e-12);   // 0.5 + 0.25*(-0.75)*0.75*4 = 0.5 - 0.5625
  EXPECT_EQ(ac_.actor()[1], -1.0);               // -0.9 + 0.25*(-0.75)*0.25*4 = -1.0875 -> clipped to -1
  EXPECT_EQ(ac_.actor()[2], 0.8);
  EXPECT_NEAR(ac_.critic()[0], 0.71875, 1e-12);  // 1 + 0.5*(-0.75)*0.75 = 1 - 0.28125
  EXPECT_NEAR(ac_.critic()[1], 1.90625, 1e-12);  // 2 + 0.5*(-0.75)*0.25 = 2 - 0.09375
  EXPECT_EQ(ac_.critic()[2], 4.0);
}

// Only the updated weights are clipped: a weight outside the clip range that does not fire stays.
TEST_F(TinyActorCritic, NonFiringWeightsAreNotTouched) {
  ac_.actor()[2] = 7.0;
  ac_.update(now_, 1.0, 0.1);
  EXPECT_EQ(ac_.actor()[2], 7.0);
}

TEST(ActorCritic, StartsAtZeroAndRejectsAnInvertedClip) {
  const ActorCritic ac(RuleBase({FuzzyPartition(0.0, 1.0, 3), FuzzyPartition(0.0, 1.0, 4)}), {});
  ASSERT_EQ(ac.actor().size(), 12);
  ASSERT_EQ(ac.critic().size(), 12);
  EXPECT_TRUE(ac.actor().isZero(0.0));
  EXPECT_TRUE(ac.critic().isZero(0.0));
  EXPECT_THROW(ActorCritic(RuleBase({FuzzyPartition(0.0, 1.0, 3)}), {0.1, 0.1, 1.0, 1.0, -1.0}),
               std::invalid_argument);
}

// One update (8) + (4) with the clip, sparse vs dense over all rules, on random parameters.
TEST(ActorCritic, SparseUpdateEqualsDenseUpdate) {
  const std::vector<std::vector<FuzzyPartition>> shapes = {
      {{0.0, 15.0, 7}, {-1.0, 3.0, 7}, {-5.0, 5.0, 7}, {-1.0, 3.0, 7}},
      {{-3.14159, 3.14159, 11}, {0.0, 14.142, 11}},
      {{0.0, 1.0, 2}, {-2.0, 2.0, 5}, {10.0, 13.0, 3}},
      {{-0.02, 0.02, 6}},
  };
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> weight(-1.0, 1.0);  // inside the clip range
  int clipped = 0;
  for (const auto& inputs : shapes) {
    for (int trial = 0; trial < 40; ++trial) {
      // A large beta and direction so that the clip often bites.
      const ActorCriticParams params{0.7, 3.0, 0.95, -1.0, 1.0};
      ActorCritic ac(RuleBase(inputs), params);
      for (Eigen::Index l = 0; l < ac.actor().size(); ++l) {
        ac.actor()[l] = weight(rng);
        ac.critic()[l] = 10.0 * weight(rng);
      }
      std::vector<double> x_now, x_next;
      for (const auto& p : inputs) {
        const double width = p.hi() - p.lo();
        x_now.push_back(p.lo() - 0.5 * width + 2.0 * width * unit(rng));  // sometimes out of range
        x_next.push_back(p.lo() - 0.5 * width + 2.0 * width * unit(rng));
      }
      const bool terminal = trial % 3 == 0;
      const double reward = 4.0 * weight(rng);
      const double direction = 2.0 * weight(rng);

      Eigen::VectorXd dense_actor = ac.actor();
      Eigen::VectorXd dense_critic = ac.critic();
      const Eigen::VectorXd phi_now = testing::dense_strengths(inputs, x_now);
      const Eigen::VectorXd phi_next = testing::dense_strengths(inputs, x_next);
      const double dense_delta = testing::dense_update(dense_actor, dense_critic, params, phi_now,
                                                       terminal ? nullptr : &phi_next, reward, direction);
      Firing now, next;
      ac.rules().fire(x_now, now);
      ac.rules().fire(x_next, next);
      const double delta = ac.temporal_difference(reward, now, terminal ? nullptr : &next);
      ASSERT_NEAR(delta, dense_delta, 1e-12);
      ac.update(now, delta, direction);
      for (Eigen::Index l = 0; l < ac.actor().size(); ++l) {
        ASSERT_NEAR(ac.actor()[l], dense_actor[l], 1e-12) << "actor rule " << l;
        ASSERT_NEAR(ac.critic()[l], dense_critic[l], 1e-12) << "critic rule " << l;
        if (std::abs(dense_actor[l]) == 1.0) ++clipped;
      }
    }
  }
  EXPECT_GT(clipped, 0) << "the clip never bit: the comparison did not exercise it";
}

}  // namespace
}  // namespace tdswitch::facl
