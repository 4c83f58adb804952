// The change-detector baselines: the calibration's median and MAD, the detectors' update laws on
// hand-computed sequences, ADWIN's cut bound on seeded streams, and DetectorSwitch's learning span.
#include "switch/change_detectors.hpp"
#include "switch/switch_modes.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace tdswitch::learning_switch {
namespace {

std::vector<facl::TdSummary> summaries(const std::vector<double>& means, const std::vector<double>& stds) {
  std::vector<facl::TdSummary> out;
  for (size_t i = 0; i < stds.size(); ++i) out.push_back({means[i], stds[i], 10});
  return out;
}

TEST(TdCalibration, MedianAndScaledMadOfAKnownVector) {
  // stds: median 0.3, |deviations| {0.2, 0.1, 0, 0.1, 0.7}, their median 0.1 -> spread 0.14826.
  // means: median 1, |deviations| {2, 1, 0, 1, 9}, median 1 -> spread 1.4826.
  const auto td = summaries({-1, 0, 1, 2, 10}, {0.1, 0.2, 0.3, 0.4, 1.0});
  const TdCalibration c = calibrate_td(td);
  EXPECT_DOUBLE_EQ(c.std_median, 0.3);
  EXPECT_NEAR(c.std_spread, 0.14826, 1e-15);
  EXPECT_DOUBLE_EQ(c.mean_median, 1.0);
  EXPECT_NEAR(c.mean_spread, 1.4826, 1e-15);
}

TEST(TdCalibration, EvenCountMedianIsTheMeanOfTheMiddleTwo) {
  EXPECT_DOUBLE_EQ(median_of({0.4, 0.1, 0.3, 0.2}), 0.25);
  EXPECT_DOUBLE_EQ(median_of({5.0}), 5.0);
  EXPECT_THROW(median_of({}), std::invalid_argument);
}

TEST(TdCalibration, SpreadIsFlooredAtAFractionOfTheMedianStd) {
  // Constant statistics: MAD 0; both spreads are kSpreadFloor x the median std, 0.05 x 0.2 = 0.01.
  const TdCalibration c = calibrate_td(summaries({0, 0, 0}, {0.2, 0.2, 0.2}));
  EXPECT_DOUBLE_EQ(c.std_spread, 0.01);
  EXPECT_DOUBLE_EQ(c.mean_spread, 0.01);
  EXPECT_THROW(calibrate_td(summaries({0, 0}, {0.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(calibrate_td(std::vector<facl::TdSummary>{}), std::invalid_argument);
}

TEST(ScaledThresholdDetector, FilteredStdAboveKTimesTheMedian) {
  ScaledThresholdDetector d(4.0, 0.03, 0.5);  // level 0.12
  EXPECT_DOUBLE_EQ(d.level(), 0.12);
  EXPECT_FALSE(d.update(0.1));   // f1 = 0.1 (the first value starts the filter)
  EXPECT_TRUE(d.update(0.2));    // f2 = 0.05 + 0.1 = 0.15 > 0.12
  EXPECT_DOUBLE_EQ(d.statistic(), 0.15);
  EXPECT_TRUE(d.update(0.1));    // f3 = 0.075 + 0.05 = 0.125: the filter holds it above
  EXPECT_FALSE(d.update(0.1));   // f4 = 0.0625 + 0.05 = 0.1125
  d.reset();
  EXPECT_FALSE(d.update(0.12));  // restarted: f = 0.12, at the level, not above
  EXPECT_TRUE(d.update(0.2));    // 0.06 + 0.1 = 0.16
}

TEST(CusumDetector, HandComputedSequence) {
  CusumDetector d(0.5, 2.0);
  // S: 0.5, max(0, 0.5 - 3 - 0.5) = 0, 1.0, 1.5, 2.0 (= h: no alarm), 2.25 > h: alarm at the 6th.
  const std::vector<double> z{1, -3, 1.5, 1, 1, 0.75};
  const std::vector<double> s{0.5, 0, 1.0, 1.5, 2.0, 2.25};
  for (size_t i = 0; i < z.size(); ++i) {
    EXPECT_EQ(d.update(z[i]), i == 5) << "value " << i + 1;
    EXPECT_DOUBLE_EQ(d.statistic(), s[i]);
  }
  d.reset();
  EXPECT_DOUBLE_EQ(d.statistic(), 0.0);
  EXPECT_FALSE(d.update(2.5));  // 2.0, not > 2
}

TEST(PageHinkleyDetector, HandComputedUpwardChange) {
  PageHinkleyDetector d(0.5, 3.0);
  // x = 0, 0, 0: mean 0, U = -0.5, -1, -1.5 (its own minimum), L = 0.5, 1, 1.5 (its maximum): 0.
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(d.update(0.0));
    EXPECT_DOUBLE_EQ(d.statistic(), 0.0);
  }
  // x = 4: mean 1, U = -1.5 + 3 - 0.5 = 1, U - min U = 2.5 <= 3.
  EXPECT_FALSE(d.update(4.0));
  EXPECT_DOUBLE_EQ(d.statistic(), 2.5);
  // x = 4: mean 1.6, U = 1 + 2.4 - 0.5 = 2.9, U - min U = 4.4 > 3: alarm at the 5th value.
  EXPECT_TRUE(d.update(4.0));
  EXPECT_NEAR(d.statistic(), 4.4, 1e-12);
}

TEST(PageHinkleyDetector, HandComputedDownwardChange) {
  PageHinkleyDetector d(0.5, 3.0);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(d.update(0.0));
  // x = -4: mean -1, L = 1.5 - 3 + 0.5 = -1, max L - L = 2.5; then mean -1.6, L = -2.9: 4.4 > 3.
  EXPECT_FALSE(d.update(-4.0));
  EXPECT_DOUBLE_EQ(d.statistic(), 2.5);
  EXPECT_TRUE(d.update(-4.0));
  EXPECT_NEAR(d.statistic(), 4.4, 1e-12);
}

TEST(PageHinkleyDetector, ALevelIsNotAChange) {
  // Its reference is the running mean: a stream that is high from the start never alarms.
  PageHinkleyDetector d(0.5, 3.0);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(d.update(7.0));
}

TEST(AdwinDetector, NoAlarmOnALongStationaryStream) {
  // 5,000 N(0, 1) values at delta 0.002, for three seeds. Without the union over the splits
  // (delta' = delta, not delta / (2 ln n)) or without the factor 2 under the root, seed 1 alarms
  // (checked when the test was written).
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    AdwinDetector d(0.002);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    int alarms = 0;
    for (int i = 0; i < 5000; ++i) alarms += d.update(noise(rng));
    EXPECT_EQ(alarms, 0) << "seed " << seed;
    EXPECT_EQ(d.width(), static_cast<size_t>(kAdwinMaxWindow));  // nothing cut, the window full
  }
}

TEST(AdwinDetector, DetectsAMeanShiftWithinABoundedNumberOfSamples) {
  // 1,000 values N(0, 1), then N(1, 1). After n1 shifted values the bound is about
  // sqrt(2 v dd / (n1 - 4)) + 2/3 dd / (n1 - 4) with dd = ln(2 ln n / 0.002) ~ 8.8 and v ~ 1: above 1.8
  // for n1 <= 15, about 1.06 at n1 = 30: detection expected after some 30 shifted values. On these
  // seeds it comes after 35-47; with the bound weakened (no 2/3 term, no union over the splits, or no
  // factor 2 under the root) after 18-38, so the lower limit checks the bound's size too.
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    AdwinDetector d(0.002);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int i = 0; i < 1000; ++i) ASSERT_FALSE(d.update(noise(rng)));
    int detected = 0;
    for (int i = 1; i <= 200 && !detected; ++i)
      if (d.update(1.0 + noise(rng))) detected = i;
    EXPECT_GE(detected, 30) << "seed " << seed;
    EXPECT_LE(detected, 60) << "seed " << seed;
    EXPECT_LT(d.width(), 200u) << "seed " << seed;  // the old part of the window was dropped
  }
}

TEST(AdwinDetector, ConstantStreamNeverCutsAndTheWindowIsBounded) {
  AdwinDetector d(0.002, 100);
  for (int i = 0; i < 500; ++i) EXPECT_FALSE(d.update(0.03));
  EXPECT_EQ(d.width(), 100u);
  d.reset();
  EXPECT_EQ(d.width(), 0u);
  EXPECT_THROW(AdwinDetector(0.0), std::invalid_argument);
}

// A detector that alarms when x > 1 and counts what it was asked.
struct Counts {
  int updates = 0, resets = 0;
  double last = 0.0;
};
class FakeDetector final : public DriftDetector {
 public:
  explicit FakeDetector(Counts& c) : c_(c) {}
  bool update(double x) override {
    ++c_.updates;
    c_.last = x;
    return x > 1.0;
  }
  void reset() override { ++c_.resets; }
  double statistic() const override { return c_.last; }

 private:
  Counts& c_;
};

SwitchParams reward_params() {
  SwitchParams p;  // a = 0.01, d = 0.05
  p.cost_on = 0.1;
  return p;
}

// A detector mode's switch, built by the mode table's factory.
std::unique_ptr<SwitchPolicy> make_detector_switch(SwitchMode mode, const TdCalibration& c, const DetectorParams& dp,
                                                   const SwitchParams& reward) {
  SwitchInputs in;
  in.params = reward;
  in.td = c;
  in.detector = dp;
  return make_switch_policy(mode, in);
}

TEST(DetectorSwitch, SpanExactDetectorFrozenThenRearmedRewardAsTheBaselines) {
  Counts counts;
  const SwitchParams p = reward_params();
  // x = (std - 0.1) / 0.2: std 0.5 -> 2 (alarm), std 0.1 -> 0.
  DetectorSwitch sw(std::make_unique<FakeDetector>(counts), 0.1, 0.2, 3, p);
  EXPECT_FALSE(sw.first_decision().learning_on);
  const facl::TdSummary broken{-0.02, 0.5, 10}, fine{0.0, 0.1, 10}, wild{0.0, 5.0, 10};

  // Episode 1, played off: alarm.
  SwitchStep s = sw.after_episode(broken, false);
  EXPECT_TRUE(s.next.learning_on);
  EXPECT_DOUBLE_EQ(s.next.output, 2.0);
  EXPECT_DOUBLE_EQ(s.reward, switch_reward(broken, false, p));
  EXPECT_EQ(counts.updates, 1);
  // Episodes 2-4 are the span (played on); the detector sees none of them, however wild.
  for (int e = 2; e <= 4; ++e) {
    s = sw.after_episode(wild, false);
    EXPECT_DOUBLE_EQ(s.reward, switch_reward(wild, true, p)) << "episode " << e;
    EXPECT_EQ(counts.updates, 1) << "episode " << e;
    EXPECT_EQ(s.next.learning_on, e < 4) << "episode " << e;  // on for exactly 3 episodes
    EXPECT_EQ(counts.resets, e < 4 ? 0 : 1) << "episode " << e;
  }
  // Episode 5, played off: the detector is fed again (re-armed) and a still-broken policy re-triggers.
  s = sw.after_episode(fine, false);
  EXPECT_DOUBLE_EQ(s.reward, switch_reward(fine, false, p));
  EXPECT_EQ(counts.updates, 2);
  EXPECT_FALSE(s.next.learning_on);
  EXPECT_DOUBLE_EQ(s.next.output, 0.0);
  s = sw.after_episode(broken, true);
  EXPECT_TRUE(s.next.learning_on);
  EXPECT_EQ(counts.updates, 3);
}

TEST(DetectorSwitch, CusumRestartsFromScratchAfterTheSpan) {
  // z = (0.75 - 0.25) / 0.5 = 1 in every episode (exact in binary), k 0.5, h 2: S = 0.5, 1, 1.5, 2,
  // 2.5 -> alarm after the 5th fed episode. Restarted after the span, it needs 5 again (without the
  // restart: 1).
  TdCalibration c{0.25, 0.5, 0.0, 0.5};
  DetectorParams dp;
  dp.span = 2;
  dp.cusum_k = 0.5;
  dp.cusum_h = 2.0;
  auto sw = make_detector_switch(SwitchMode::kCusum, c, dp, reward_params());
  sw->first_decision();
  const facl::TdSummary td{0.0, 0.75, 10};
  std::vector<int> on;
  for (int e = 1; e <= 14; ++e)
    if (sw->after_episode(td, false).next.learning_on) on.push_back(e + 1);
  EXPECT_EQ(on, (std::vector<int>{6, 7, 13, 14}));
}

TEST(DetectorSwitch, ModesAndTheirScales) {
  EXPECT_TRUE(switch_mode_info(SwitchMode::kScaledThreshold).detector);
  EXPECT_TRUE(switch_mode_info(SwitchMode::kAdwin).detector);
  EXPECT_FALSE(switch_mode_info(SwitchMode::kThreshold).detector);
  const TdCalibration c{0.03, 0.01, 0.0, 0.01};
  const DetectorParams dp;
  for (const auto m : {SwitchMode::kScaledThreshold, SwitchMode::kCusum, SwitchMode::kPageHinkley, SwitchMode::kAdwin})
    EXPECT_NE(make_detector_switch(m, c, dp, reward_params()), nullptr) << switch_mode_name(m);
  // scaled-threshold at k = 4: 0.12 is not above 4 x 0.03, 0.13 is.
  auto sw = make_detector_switch(SwitchMode::kScaledThreshold, c, dp, reward_params());
  EXPECT_FALSE(sw->after_episode(facl::TdSummary{0.0, 0.12, 10}, false).next.learning_on);
  auto sw2 = make_detector_switch(SwitchMode::kScaledThreshold, c, dp, reward_params());
  EXPECT_TRUE(sw2->after_episode(facl::TdSummary{0.0, 0.13, 10}, false).next.learning_on);
}

TEST(DetectorSwitch, ScaledAdwinSeesTheStdInUnitsOfTheMedian) {
  // 200 episodes at std 0.03, then 0.06. Raw, the shift (0.03) is small against the bound's 2/3
  // term (about 6 / n1): no alarm within 60 episodes. In units of the median (1 -> 2) it is found.
  const TdCalibration c{0.03, 0.01, 0.0, 0.01};
  for (const bool scaled : {false, true}) {
    DetectorParams dp;
    dp.adwin_scaled = scaled;
    auto sw = make_detector_switch(SwitchMode::kAdwin, c, dp, reward_params());
    for (int e = 0; e < 200; ++e) ASSERT_FALSE(sw->after_episode(facl::TdSummary{0.0, 0.03, 10}, false).next.learning_on);
    int alarm = 0;
    for (int e = 1; e <= 60 && !alarm; ++e)
      if (sw->after_episode(facl::TdSummary{0.0, 0.06, 10}, false).next.learning_on) alarm = e;
    if (scaled) {
      EXPECT_GT(alarm, 0);
      EXPECT_LE(alarm, 20);
    } else {
      EXPECT_EQ(alarm, 0);
    }
  }
}

}  // namespace
}  // namespace tdswitch::learning_switch
