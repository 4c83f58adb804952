// The learning switch (HLP, docs/design.md 4): reward (18), one FACL update per LLP episode under the
// paper and the Bernoulli decision rules, terminal period ends, greedy deployment, the TD filter.
#include "switch/learning_switch.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "facl/normal.hpp"

namespace tdswitch::learning_switch {
namespace {

// Inputs: TD mean in [-1, 1] with 3 MFs (centres -1, 0, 1), TD std in [0, 1] with 2 MFs (centres 0, 1).
// Rule index l = k_mu + 3 k_sigma (6 rules).
//   s0 = (0, 0):       rule 1 fires with strength 1 (rules 2, 4, 5 are listed with strength 0)
//   s1 = (0.5, 0.25):  mu (0, 0.5, 0.5), sigma (0.75, 0.25):
//                      rule 1: 0.375, rule 2: 0.375, rule 4: 0.125, rule 5: 0.125
facl::RuleBase switch_rules() { return facl::RuleBase({{-1.0, 1.0, 3}, {0.0, 1.0, 2}}); }

// a = d = 0.5 and td1 = (0.5, 0.25) make reward (18) e^-1 + e^-0.25 - c_on k.
constexpr double kE1PlusE025 = 1.1466802242428473;  // 0.36787944117144233 + 0.7788007830714049
const facl::TdSummary kTd1{0.5, 0.25, 100};

// The second episode, td2 = s2 = (-0.25, 0.75): mu (0.25, 0.75, 0), sigma (0.25, 0.75):
//   rule 0: 0.0625, rule 1: 0.1875, rule 3: 0.1875, rule 4: 0.5625
// R_2 = e^-(0.25/0.5)^2 + e^-(0.75/0.5)^2 - 0.25 k2 = e^-0.25 + e^-2.25 - 0.25 k2
//     = 0.7788007830714049 + 0.10539922456186433 - 0.25 k2 = 0.8842000076332692 - 0.25 k2.
// After the first update only z1 is non-zero, so V(s1) = 0.375 z1 and V(s2) = 0.1875 z1, and with
// gamma = 1: delta_2 = R_2 + 0.1875 z1 - 0.375 z1 = R_2 - 0.1875 z1.
const facl::TdSummary kTd2{-0.25, 0.75, 100};
double second_delta(bool k2, double z1) { return 0.8842000076332692 - 0.25 * (k2 ? 1.0 : 0.0) - 0.1875 * z1; }

SwitchParams params(DecisionRule rule) {
  SwitchParams p;
  p.learning = {0.1, 0.05, 1.0, -5.0, 5.0};  // alpha, beta, gamma, actor clip
  p.rule = rule;
  p.sigma = 0.5;
  p.a = 0.5;
  p.d = 0.5;
  p.cost_on = 0.25;
  return p;
}

TEST(SwitchReward, HandValues) {
  SwitchParams p;  // a = 0.01, d = 0.05
  p.cost_on = 0.1;
  // mu = a, sigma = d: e^-1 + e^-1 = 0.7357588823428847
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.01, 0.05, 10}, false, p), 0.7357588823428847, 1e-15);
  // with learning on the cost is subtracted: 0.7357588823428847 - 0.1
  EXPECT_NEAR(switch_reward(facl::TdSummary{0.01, 0.05, 10}, true, p), 0.6357588823428847, 1e-15);
  // mu = -2a, sigma = d/2: e^-4 + e^-0.25 = 0.01831563888873418 + 0.7788007830714049
  EXPECT_NEAR(switch_reward(facl::TdSummary{-0.02, 0.025, 10}, false, p), 0.7971164219601391, 1e-15);
  // a perfect episode: 1 + 1
  EXPECT_DOUBLE_EQ(switch_reward(facl::TdSummary{0.0, 0.0, 10}, false, p), 2.0);
  p.cost_on = 0.0;
  EXPECT_NEAR(switch_reward(facl::TdSummary{-0.02, 0.025, 10}, true, p), 0.7971164219601391, 1e-15);
}

// A seed whose first draw gives the wanted decision at u = 0 (the draw is replicated).
std::uint64_t seed_for(DecisionRule rule, bool on) {
  for (std::uint64_t seed = 1;; ++seed) {
    facl::Rng r(seed);
    const bool k = rule == DecisionRule::kPaper ? facl::standard_normal()(r) > 0.0
                                                : std::uniform_real_distribution<double>(0.0, 1.0)(r) < 0.5;
    if (k == on) return seed;
  }
}

// Bernoulli rule, first episode: from s0 = (0, 0) with zero weights, u = 0 and p_on = 0.5;
// k ~ Bernoulli(0.5) from U[0, 1) < p_on; direction k - p_on = +-0.5. gamma = 1, V(s1) = 0:
// delta = R_1 + V(s1) - V(s0) = R_1.
TEST(LearningSwitch, BernoulliFirstUpdateByHand) {
  for (const bool on : {true, false}) {
    const std::uint64_t seed = seed_for(DecisionRule::kBernoulli, on);
    LearningSwitch sw(switch_rules(), params(DecisionRule::kBernoulli), facl::Rng(seed), true);
    facl::Rng replica(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const Decision first = sw.first_decision();
    EXPECT_EQ(first.output, 0.0);
    EXPECT_EQ(first.learning_on, uniform(replica) < 0.5);
    ASSERT_EQ(first.learning_on, on);

    const LearningSwitch::Step step = sw.after_episode(kTd1, false);
    const auto& z = sw.policy().critic();
    const auto& w = sw.policy().actor();
    if (on) {
      EXPECT_NEAR(step.reward, 0.8966802242428473, 1e-15);  // 1.1466802242428473 - 0.25
      EXPECT_NEAR(z[1], 0.08966802242428473, 1e-15);        // alpha R phi = 0.1 * 0.89668 * 1
      EXPECT_NEAR(w[1], 0.022417005606071183, 1e-15);       // beta R phi (k - p) = 0.05 * 0.89668 * 0.5
    } else {
      EXPECT_NEAR(step.reward, kE1PlusE025, 1e-15);
      EXPECT_NEAR(z[1], 0.11466802242428474, 1e-15);        // 0.1 * 1.14668
      EXPECT_NEAR(w[1], -0.028667005606071185, 1e-15);      // 0.05 * 1.14668 * (0 - 0.5)
    }
    for (int l : {0, 2, 3, 4, 5}) {  // phi_l(s0) = 0
      EXPECT_EQ(z[l], 0.0) << "rule " << l;
      EXPECT_EQ(w[l], 0.0) << "rule " << l;
    }
    // The next decision is made at s1: u = 0.375 w1; p_on = 1/(1 + e^-u); k = U < p_on.
    EXPECT_EQ(sw.state()[0], 0.5);
    EXPECT_EQ(sw.state()[1], 0.25);
    const double u = 0.375 * w[1];
    EXPECT_NEAR(step.next.output, u, 1e-15);
    const double p_on = 1.0 / (1.0 + std::exp(-u));
    const bool k2 = uniform(replica) < p_on;
    EXPECT_EQ(step.next.learning_on, k2);

    // Second episode, where p_on != 0.5: the direction is k2 - p_on, not k2 - 0.5.
    const double z1 = z[1], w1 = w[1];
    sw.after_episode(kTd2, false);
    const double delta2 = second_delta(k2, z1);
    EXPECT_NEAR(z[2], 0.1 * delta2 * 0.375, 1e-15);                                 // alpha delta phi_2(s1)
    EXPECT_NEAR(w[2], 0.05 * delta2 * 0.375 * ((k2 ? 1.0 : 0.0) - p_on), 1e-15);  // beta delta phi (k - p_on)
    EXPECT_NEAR(w[1], w1 + 0.05 * delta2 * 0.375 * ((k2 ? 1.0 : 0.0) - p_on), 1e-15);
    EXPECT_NEAR(z[5], 0.1 * delta2 * 0.125, 1e-15);
  }
}

// Paper rule, first episode: u = 0, explored u' = 0 + 0.5 n1 with n1 ~ N(0, 1), one
// facl::standard_normal() draw from the switch's generator; k = [u' > 0]; direction u' - u = 0.5 n1.
TEST(LearningSwitch, PaperFirstUpdateByHand) {
  for (const bool on : {true, false}) {
    const std::uint64_t seed = seed_for(DecisionRule::kPaper, on);
    LearningSwitch sw(switch_rules(), params(DecisionRule::kPaper), facl::Rng(seed), true);
    facl::Rng replica(seed);
    const double explored = 0.0 + 0.5 * facl::standard_normal()(replica);
    const Decision first = sw.first_decision();
    EXPECT_EQ(first.output, 0.0);
    ASSERT_EQ(first.learning_on, explored > 0.0);
    ASSERT_EQ(first.learning_on, on);

    const LearningSwitch::Step step = sw.after_episode(kTd1, false);
    const double reward = on ? 0.8966802242428473 : kE1PlusE025;  // 1.14668 - 0.25 k
    EXPECT_NEAR(step.reward, reward, 1e-15);
    EXPECT_NEAR(sw.policy().critic()[1], 0.1 * reward, 1e-15);                 // alpha delta phi, delta = R
    EXPECT_NEAR(sw.policy().actor()[1], 0.05 * reward * explored, 1e-15);    // beta delta phi (u' - u)
    EXPECT_EQ(sw.policy().actor()[2], 0.0);
    EXPECT_EQ(sw.policy().critic()[4], 0.0);
    // Next decision at s1: u = 0.375 w1, k = [u + 0.5 n2 > 0].
    const double u = 0.375 * sw.policy().actor()[1];
    EXPECT_NEAR(step.next.output, u, 1e-15);
    const double explored2 = u + 0.5 * facl::standard_normal()(replica);
    const bool k2 = explored2 > 0.0;
    EXPECT_EQ(step.next.learning_on, k2);

    // Second episode: direction u2' - u2 = explored2 - u.
    const double z1 = sw.policy().critic()[1];
    sw.after_episode(kTd2, false);
    const double delta2 = second_delta(k2, z1);
    EXPECT_NEAR(sw.policy().critic()[2], 0.1 * delta2 * 0.375, 1e-15);
    EXPECT_NEAR(sw.policy().actor()[2], 0.05 * delta2 * 0.375 * (explored2 - u), 1e-15);
  }
}

// A period end is terminal for the HLP: V(s1) = 0 instead of the critic's value there.
// Critic z = (0, 1, 2, 3, 4, 5), gamma 0.9, no learning cost: V(s0) = z1 = 1,
// V(s1) = 0.375*1 + 0.375*2 + 0.125*4 + 0.125*5 = 2.25, R = 1.1466802242428473.
TEST(LearningSwitch, PeriodEndIsTerminal) {
  for (const bool period_ends : {true, false}) {
    SwitchParams p = params(DecisionRule::kBernoulli);
    p.learning.gamma = 0.9;
    p.cost_on = 0.0;
    LearningSwitch sw(switch_rules(), p, facl::Rng(3), true);
    sw.policy().critic() << 0.0, 1.0, 2.0, 3.0, 4.0, 5.0;
    facl::Rng replica(3);
    const bool k = std::uniform_real_distribution<double>(0.0, 1.0)(replica) < 0.5;
    ASSERT_EQ(sw.first_decision().learning_on, k);
    const LearningSwitch::Step step = sw.after_episode(kTd1, period_ends);
    EXPECT_NEAR(step.reward, kE1PlusE025, 1e-15);
    // terminal:     delta = R - V(s0)              = 1.14668 - 1          = 0.14668022424284732
    // non-terminal: delta = R + 0.9 V(s1) - V(s0)  = 1.14668 + 2.025 - 1  = 2.1716802242428472
    const double delta = period_ends ? 0.14668022424284732 : 2.1716802242428472;
    EXPECT_NEAR(sw.policy().critic()[1], period_ends ? 1.0146680224242848 : 1.2171680224242847, 1e-14)
        << "period_ends = " << period_ends;  // 1 + 0.1 delta
    EXPECT_NEAR(sw.policy().actor()[1], 0.05 * delta * ((k ? 1.0 : 0.0) - 0.5), 1e-15);
    EXPECT_EQ(sw.policy().critic()[2], 2.0);  // phi_2(s0) = 0
    EXPECT_EQ(sw.policy().critic()[5], 5.0);
  }
}

// Deployed: greedy k = [u > 0], no draw, no update, whatever the rule and the seed.
TEST(LearningSwitch, DeployedIsGreedyAndFrozen) {
  for (const DecisionRule rule : {DecisionRule::kPaper, DecisionRule::kBernoulli}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      LearningSwitch sw(switch_rules(), params(rule), facl::Rng(seed), false);
      EXPECT_FALSE(sw.training());
      sw.policy().actor() << 0.0, 0.3, -0.4, 0.0, -0.2, 0.1;
      sw.policy().critic() << 0.0, 1.0, 2.0, 3.0, 4.0, 5.0;
      const Eigen::VectorXd actor = sw.policy().actor();
      const Eigen::VectorXd critic = sw.policy().critic();
      const Decision first = sw.first_decision();
      EXPECT_TRUE(first.learning_on);  // u(s0) = w1 = 0.3 > 0
      EXPECT_NEAR(first.output, 0.3, 1e-15);
      const LearningSwitch::Step step = sw.after_episode(kTd1, false);
      // u(s1) = 0.375*0.3 + 0.375*(-0.4) + 0.125*(-0.2) + 0.125*0.1 = 0.1125 - 0.15 - 0.025 + 0.0125
      EXPECT_NEAR(step.next.output, -0.05, 1e-15);
      EXPECT_FALSE(step.next.learning_on);
      // The reward is still computed, with the cost of the episode played with learning on.
      EXPECT_NEAR(step.reward, 0.8966802242428473, 1e-15);  // 1.14668 - 0.25
      EXPECT_EQ(sw.policy().actor(), actor);
      EXPECT_EQ(sw.policy().critic(), critic);
      const LearningSwitch::Step again = sw.after_episode(kTd1, true);
      EXPECT_EQ(again.next.learning_on, false);
      EXPECT_EQ(sw.policy().critic(), critic);
    }
  }
}

// The filter: the first episode initialises it to its value, then f_e = lambda f_e-1 + (1 - lambda) s_e.
// The reward stays on the raw statistics.
TEST(LearningSwitch, ExponentialTdFilter) {
  SwitchParams p = params(DecisionRule::kBernoulli);
  p.cost_on = 0.0;
  p.filter = 0.25;
  LearningSwitch sw(switch_rules(), p, facl::Rng(1), true);
  sw.first_decision();
  sw.after_episode(kTd1, false);
  EXPECT_EQ(sw.state()[0], 0.5);  // initialised to s1, not 0.75 * s1
  EXPECT_EQ(sw.state()[1], 0.25);
  const LearningSwitch::Step step = sw.after_episode(kTd2, false);
  EXPECT_NEAR(sw.state()[0], -0.0625, 1e-15);  // 0.25*0.5 + 0.75*(-0.25) = 0.125 - 0.1875
  EXPECT_NEAR(sw.state()[1], 0.625, 1e-15);    // 0.25*0.25 + 0.75*0.75 = 0.0625 + 0.5625
  // raw: e^-(0.25/0.5)^2 + e^-(0.75/0.5)^2 = e^-0.25 + e^-2.25 = 0.7788007830714049 + 0.10539922456186433
  EXPECT_NEAR(step.reward, 0.8842000076332692, 1e-15);

  // Without the filter the state is the raw statistics.
  p.filter = 0.0;
  LearningSwitch raw(switch_rules(), p, facl::Rng(1), true);
  raw.first_decision();
  raw.after_episode(kTd1, false);
  raw.after_episode(kTd2, false);
  EXPECT_EQ(raw.state()[0], -0.25);
  EXPECT_EQ(raw.state()[1], 0.75);
}

TEST(LearningSwitch, SameSeedSameDecisions) {
  for (const DecisionRule rule : {DecisionRule::kPaper, DecisionRule::kBernoulli}) {
    LearningSwitch a(switch_rules(), params(rule), facl::make_rng(9, "switch"), true);
    LearningSwitch b(switch_rules(), params(rule), facl::make_rng(9, "switch"), true);
    std::mt19937_64 world(4);
    std::uniform_real_distribution<double> mu(-1.0, 1.0), sd(0.0, 1.0);
    EXPECT_EQ(a.first_decision().learning_on, b.first_decision().learning_on);
    int on = 0;
    for (int e = 0; e < 200; ++e) {
      const facl::TdSummary td{mu(world), sd(world), 50};
      const auto sa = a.after_episode(td, e % 20 == 19);
      const auto sb = b.after_episode(td, e % 20 == 19);
      ASSERT_EQ(sa.next.learning_on, sb.next.learning_on);
      ASSERT_EQ(sa.next.output, sb.next.output);
      ASSERT_EQ(sa.reward, sb.reward);
      on += sa.next.learning_on;
    }
    EXPECT_EQ(a.policy().actor(), b.policy().actor());
    EXPECT_GT(on, 0);
    EXPECT_LT(on, 200);
  }
}

// min_on = K: a decision "on" holds for K episodes; the held ones are on whatever the actor says and
// carry no actor update (the critic still learns).
TEST(LearningSwitch, MinOnHoldsLearningForASpan) {
  SwitchParams p = params(DecisionRule::kBernoulli);
  p.min_on = 3;
  LearningSwitch sw(switch_rules(), p, facl::Rng(1), false);  // greedy: on iff u > 0
  sw.policy().actor().setConstant(1.0);
  EXPECT_TRUE(sw.first_decision().learning_on);
  sw.policy().actor().setConstant(-1.0);  // the actor now says off everywhere
  EXPECT_TRUE(sw.after_episode(kTd1, false).next.learning_on);   // held, 2nd of 3
  EXPECT_TRUE(sw.after_episode(kTd1, false).next.learning_on);   // held, 3rd of 3
  EXPECT_FALSE(sw.after_episode(kTd1, false).next.learning_on);  // the actor decides again

  LearningSwitch trained(switch_rules(), p, facl::Rng(1), true);
  trained.policy().actor().setConstant(5.0);  // p_on = 0.993
  int first_on = -1;
  if (trained.first_decision().learning_on) first_on = 0;
  for (int e = 1; first_on < 0 && e < 50; ++e)
    if (trained.after_episode(kTd1, false).next.learning_on) first_on = e;
  ASSERT_GE(first_on, 0);
  trained.policy().actor().setConstant(-5.0);
  // This update is the deciding episode's (direction 1 - p_on); the next one is held.
  EXPECT_TRUE(trained.after_episode(kTd1, false).next.learning_on);
  const Eigen::VectorXd actor = trained.policy().actor();
  const Eigen::VectorXd critic = trained.policy().critic();
  EXPECT_TRUE(trained.after_episode(kTd2, false).next.learning_on);  // held, the 3rd of 3
  EXPECT_EQ(trained.policy().actor(), actor);    // the held episode carried no actor update
  EXPECT_NE(trained.policy().critic(), critic);  // the critic learned from it
}

// switch.input=change: the state is the z-score (fast - slow filter) / spread of the TD mean and std.
TEST(ChangeDetector, ZeroWhileSteadyLargeAfterAStep) {
  ChangeDetector d(0.5, 0.9);
  EXPECT_EQ(d.update({0.1, 0.2, 10})[0], 0.0);  // the first episode initialises
  for (int e = 0; e < 50; ++e) {
    const auto z = d.update({0.1, 0.2, 10});
    EXPECT_EQ(z[0], 0.0);
    EXPECT_EQ(z[1], 0.0);
  }
  // Alternating noise, then a step of the mean: |z| of the mean rises, the std's stays small.
  ChangeDetector n(0.5, 0.99);
  for (int e = 0; e < 400; ++e) n.update({e % 2 ? 0.1 : -0.1, 0.2, 10});
  const double before = std::abs(n.update({0.1, 0.2, 10})[0]);
  std::array<double, 2> z{};
  for (int e = 0; e < 5; ++e) z = n.update({0.5, 0.2, 10});
  EXPECT_LT(before, 1.0);
  EXPECT_GT(z[0], 2.0);
  EXPECT_EQ(z[1], 0.0);
  // Hand values: x1 = 1 initialises f = b = 1; x2 = 3: v = 0.1 * 4, weight 0.1, b = 1.2, f = 2,
  // z = (2 - 1.2) / sqrt(0.4 / 0.1) = 0.4.
  ChangeDetector h(0.5, 0.9);
  h.update({1.0, 1.0, 10});
  EXPECT_NEAR(h.update({3.0, 1.0, 10})[0], 0.4, 1e-15);
}

TEST(LearningSwitch, ChangeInputFeedsTheDetectorsZ) {
  SwitchParams p = params(DecisionRule::kBernoulli);
  p.input = SwitchInputKind::kChange;
  p.filter = 0.5;
  p.baseline = 0.9;
  LearningSwitch sw(switch_rules(), p, facl::Rng(1), true);
  sw.first_decision();
  sw.after_episode(facl::TdSummary{1.0, 1.0, 10}, false);
  EXPECT_EQ(sw.state()[0], 0.0);
  sw.after_episode(facl::TdSummary{3.0, 1.0, 10}, false);
  EXPECT_NEAR(sw.state()[0], 0.4, 1e-15);
  EXPECT_EQ(sw.state()[1], 0.0);
}

TEST(LearningSwitch, InvalidConfigurationThrows) {
  const SwitchParams p = params(DecisionRule::kPaper);
  EXPECT_THROW(LearningSwitch(facl::RuleBase({{-1.0, 1.0, 3}}), p, facl::Rng(1), true), std::invalid_argument);
  SwitchParams bad = p;
  bad.a = 0.0;
  EXPECT_THROW(LearningSwitch(switch_rules(), bad, facl::Rng(1), true), std::invalid_argument);
  bad = p;
  bad.d = -1.0;
  EXPECT_THROW(LearningSwitch(switch_rules(), bad, facl::Rng(1), true), std::invalid_argument);
  bad = p;
  bad.filter = 1.0;
  EXPECT_THROW(LearningSwitch(switch_rules(), bad, facl::Rng(1), true), std::invalid_argument);
  bad.filter = -0.1;
  EXPECT_THROW(LearningSwitch(switch_rules(), bad, facl::Rng(1), true), std::invalid_argument);
  bad = p;
  bad.min_on = 0;
  EXPECT_THROW(LearningSwitch(switch_rules(), bad, facl::Rng(1), true), std::invalid_argument);
  bad = p;
  bad.baseline = 1.0;
  EXPECT_THROW(LearningSwitch(switch_rules(), bad, facl::Rng(1), true), std::invalid_argument);
}

TEST(OutcomeWindow, FailureRatioOverTheLastK) {
  OutcomeWindow w(3);
  EXPECT_DOUBLE_EQ(w.failure_ratio(), 0.0);  // nothing seen: no failure
  w.add(false);
  EXPECT_DOUBLE_EQ(w.failure_ratio(), 1.0);
  w.add(true);
  w.add(true);
  EXPECT_DOUBLE_EQ(w.failure_ratio(), 1.0 / 3);
  w.add(true);  // the failure leaves the window
  EXPECT_DOUBLE_EQ(w.failure_ratio(), 0.0);
  w.add(false);
  EXPECT_DOUBLE_EQ(w.success_ratio(), 2.0 / 3);
  facl::StateWriter out;
  w.save_state(out);
  OutcomeWindow v(3);
  facl::StateReader in(out.bytes(), "test");
  v.load_state(in);
  EXPECT_DOUBLE_EQ(v.failure_ratio(), 1.0 / 3);
  v.add(false);
  w.add(false);
  EXPECT_DOUBLE_EQ(v.failure_ratio(), w.failure_ratio());
  OutcomeWindow four(4);
  facl::StateReader again(out.bytes(), "test");
  EXPECT_THROW(four.load_state(again), facl::CheckpointError);
}

TEST(SwitchReward, OutcomeChargesAFailurePlayedGreedilyMoreThanOnePlayedLearning) {
  SwitchParams p;
  p.reward = SwitchRewardKind::kOutcome;
  p.cost_on = 0.1;
  p.failure_cost = 2.0;
  const facl::TdSummary loud{-0.5, 3.0, 10};  // the TD statistics play no part
  EXPECT_DOUBLE_EQ(switch_reward({loud, true}, false, p), 1.0);
  EXPECT_DOUBLE_EQ(switch_reward({loud, true}, true, p), 0.9);
  EXPECT_DOUBLE_EQ(switch_reward({loud, false}, false, p), -2.0);
  EXPECT_DOUBLE_EQ(switch_reward({loud, false}, true, p), -0.1);
}

TEST(LearningSwitch, OutcomeInputIsTheFailureRatioAndTheFilteredStd) {
  SwitchParams p;
  p.input = SwitchInputKind::kOutcome;
  p.outcome_window = 2;
  p.filter = 0.5;
  LearningSwitch sw(facl::RuleBase({facl::FuzzyPartition(0.0, 1.0, 3), facl::FuzzyPartition(0.0, 1.0, 3)}), p,
                    facl::Rng(1), false);
  sw.first_decision();
  sw.after_episode({facl::TdSummary{0.0, 0.4, 10}, false}, false);
  EXPECT_DOUBLE_EQ(sw.state()[0], 1.0);
  EXPECT_DOUBLE_EQ(sw.state()[1], 0.4);  // the filter starts at the first episode
  sw.after_episode({facl::TdSummary{0.0, 0.2, 10}, true}, false);
  EXPECT_DOUBLE_EQ(sw.state()[0], 0.5);
  EXPECT_DOUBLE_EQ(sw.state()[1], 0.3);
  sw.after_episode({facl::TdSummary{0.0, 0.2, 10}, true}, false);
  EXPECT_DOUBLE_EQ(sw.state()[0], 0.0);  // window of 2
  EXPECT_DOUBLE_EQ(sw.state()[1], 0.25);
}

// The LLP's calibration travels with the switch (HLP files, checkpoints): a spread of 0 is refused.
TEST(LearningSwitch, RefusesANonPositiveCalibratedSpread) {
  SwitchParams p;
  p.scale_on.std_spread = 0.0;
  EXPECT_THROW(LearningSwitch(facl::RuleBase({facl::FuzzyPartition(0.0, 1.0, 3), facl::FuzzyPartition(0.0, 1.0, 3)}),
                              p, facl::Rng(1), false),
               std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::learning_switch
