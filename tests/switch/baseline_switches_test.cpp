// The baselines a learned switch is measured against: fixed on/off, and the threshold on the
// filtered TD std. Both report reward (18) of the episode they decided.
#include "switch/baseline_switches.hpp"

#include <gtest/gtest.h>

namespace tdswitch::learning_switch {
namespace {

SwitchParams reward_params() {
  SwitchParams p;  // a = 0.01, d = 0.05
  p.cost_on = 0.1;
  return p;
}

// td (0.01, 0.05): e^-1 + e^-1 = 0.7357588823428847; minus 0.1 when learning was on.
constexpr double kTwoOverE = 0.7357588823428847;
const facl::TdSummary kTd{0.01, 0.05, 20};

TEST(FixedSwitch, AlwaysTheSameDecisionAndTheRewardOfIt) {
  FixedSwitch on(true, reward_params());
  FixedSwitch off(false, reward_params());
  EXPECT_TRUE(on.first_decision().learning_on);
  EXPECT_FALSE(off.first_decision().learning_on);
  for (int e = 0; e < 3; ++e) {
    const SwitchStep a = on.after_episode(kTd, e == 1);
    const SwitchStep b = off.after_episode(kTd, e == 1);
    EXPECT_TRUE(a.next.learning_on);
    EXPECT_FALSE(b.next.learning_on);
    EXPECT_NEAR(a.reward, kTwoOverE - 0.1, 1e-15);  // the episode was played with learning on
    EXPECT_NEAR(b.reward, kTwoOverE, 1e-15);
  }
}

TEST(ThresholdSwitch, OnWhileTheStdExceedsTheLevel) {
  ThresholdSwitch sw(0.12, reward_params());
  const Decision first = sw.first_decision();
  EXPECT_FALSE(first.learning_on);
  // Episode 1 (played off): std 0.2 > 0.12 -> on; reward without the cost:
  // e^-(0.01/0.01)^2 + e^-(0.2/0.05)^2 = e^-1 + e^-16 = 0.36787944117144233 + 1.1253517471925912e-07
  const SwitchStep s1 = sw.after_episode(facl::TdSummary{0.01, 0.2, 20}, false);
  EXPECT_TRUE(s1.next.learning_on);
  EXPECT_DOUBLE_EQ(s1.next.output, 0.2);
  EXPECT_NEAR(s1.reward, 0.36787955370661707, 1e-15);
  // Episode 2 (played on): std 0.05 <= 0.12 -> off; reward 2/e - 0.1
  const SwitchStep s2 = sw.after_episode(kTd, false);
  EXPECT_FALSE(s2.next.learning_on);
  EXPECT_NEAR(s2.reward, kTwoOverE - 0.1, 1e-15);
  // Exactly at the level: not above it, stays off.
  EXPECT_FALSE(sw.after_episode(facl::TdSummary{0.0, 0.12, 20}, false).next.learning_on);
}

TEST(ThresholdSwitch, FilteredStd) {
  SwitchParams p = reward_params();
  p.filter = 0.75;
  ThresholdSwitch sw(0.12, p);
  sw.first_decision();
  // The first episode initialises the filter: f1 = 0.1 (not 0.25 * 0.1).
  const SwitchStep s1 = sw.after_episode(facl::TdSummary{0.0, 0.1, 20}, false);
  EXPECT_DOUBLE_EQ(s1.next.output, 0.1);
  EXPECT_FALSE(s1.next.learning_on);
  // f2 = 0.75 * 0.1 + 0.25 * 0.3 = 0.075 + 0.075 = 0.15 > 0.12: on
  const SwitchStep s2 = sw.after_episode(facl::TdSummary{0.0, 0.3, 20}, false);
  EXPECT_NEAR(s2.next.output, 0.15, 1e-15);
  EXPECT_TRUE(s2.next.learning_on);
  // f3 = 0.75 * 0.15 + 0.25 * 0.1 = 0.1125 + 0.025 = 0.1375 > 0.12: still on (the raw 0.1 is not)
  const SwitchStep s3 = sw.after_episode(facl::TdSummary{0.0, 0.1, 20}, false);
  EXPECT_NEAR(s3.next.output, 0.1375, 1e-15);
  EXPECT_TRUE(s3.next.learning_on);
}

TEST(ThresholdSwitch, MinOnHoldsLearningForASpan) {
  SwitchParams p = reward_params();
  p.min_on = 3;
  ThresholdSwitch sw(0.12, p);
  sw.first_decision();
  EXPECT_TRUE(sw.after_episode(facl::TdSummary{0.0, 0.2, 20}, false).next.learning_on);   // above: on, span of 3
  EXPECT_TRUE(sw.after_episode(facl::TdSummary{0.0, 0.05, 20}, false).next.learning_on);  // held
  EXPECT_TRUE(sw.after_episode(facl::TdSummary{0.0, 0.05, 20}, false).next.learning_on);  // held
  EXPECT_FALSE(sw.after_episode(facl::TdSummary{0.0, 0.05, 20}, false).next.learning_on);
}

TEST(ThresholdSwitch, ChangeInputComparesTheLargerZ) {
  SwitchParams p = reward_params();
  p.input = SwitchInputKind::kChange;
  p.filter = 0.5;
  p.baseline = 0.9;
  ThresholdSwitch sw(0.3, p);
  sw.first_decision();
  EXPECT_FALSE(sw.after_episode(facl::TdSummary{1.0, 0.1, 20}, false).next.learning_on);
  const SwitchStep s = sw.after_episode(facl::TdSummary{3.0, 0.1, 20}, false);  // z of the mean 0.4 (ChangeDetector test)
  EXPECT_NEAR(s.next.output, 0.4, 1e-15);
  EXPECT_TRUE(s.next.learning_on);
}

TEST(OracleSwitch, OnForTheFirstSpanEpisodesAfterEachChange) {
  SwitchParams p = reward_params();
  p.min_on = 5;  // the learned and threshold switches' span: not the oracle's
  OracleSwitch sw(2, p);
  EXPECT_FALSE(sw.first_decision().learning_on);
  EXPECT_FALSE(sw.after_episode(kTd, false).next.learning_on);
  EXPECT_TRUE(sw.after_episode(kTd, true).next.learning_on);  // the next episode starts a change
  EXPECT_TRUE(sw.after_episode(kTd, false).next.learning_on);
  const SwitchStep last = sw.after_episode(kTd, false);
  EXPECT_FALSE(last.next.learning_on);
  EXPECT_NEAR(last.reward, kTwoOverE - 0.1, 1e-15);  // played on
}

TEST(SuccessThresholdSwitch, OnWhileTheWindowsSuccessIsBelowTheLevel) {
  SuccessThresholdSwitch sw(0.7, 4, reward_params());  // on while fewer than 70 % of the last 4 succeeded
  EXPECT_FALSE(sw.first_decision().learning_on);
  EXPECT_FALSE(sw.after_episode({kTd, true}, false).next.learning_on);   // 1/1
  EXPECT_TRUE(sw.after_episode({kTd, false}, false).next.learning_on);   // 1/2 = 0.5
  EXPECT_TRUE(sw.after_episode({kTd, true}, false).next.learning_on);    // 2/3 < 0.7
  const SwitchStep s = sw.after_episode({kTd, true}, false);             // 3/4 = 0.75
  EXPECT_FALSE(s.next.learning_on);
  EXPECT_DOUBLE_EQ(s.next.output, 0.75);
  EXPECT_NEAR(s.reward, kTwoOverE - 0.1, 1e-15);  // reward (18) of an episode it had switched on
  EXPECT_TRUE(sw.after_episode({kTd, false}, false).next.learning_on);   // the window slid: 2/4
  EXPECT_FALSE(sw.after_episode({kTd, true}, false).next.learning_on);   // 3/4
}

TEST(SuccessThresholdSwitch, ResumesFromItsState) {
  SuccessThresholdSwitch a(0.7, 3, reward_params()), b(0.7, 3, reward_params());
  a.first_decision();
  b.first_decision();
  a.after_episode({kTd, false}, false);
  a.after_episode({kTd, true}, false);
  facl::StateWriter w;
  a.save_state(w);
  facl::StateReader r(w.bytes(), "test");
  b.load_state(r);
  for (const bool s : {true, true, false, true}) {
    const auto x = a.after_episode({kTd, s}, false), y = b.after_episode({kTd, s}, false);
    EXPECT_EQ(x.next.learning_on, y.next.learning_on);
    EXPECT_DOUBLE_EQ(x.next.output, y.next.output);
  }
}

}  // namespace
}  // namespace tdswitch::learning_switch
