#pragma once
// The learning switch (higher-level policy, HLP) of docs/design.md 4: FACL over the TD statistics
// of the LLP's last episode, deciding whether the LLP learns in the next one.
//
//   state   s_e = (mu_e, sigma_e): mean (16) and std (17) of episode e's TDs, optionally smoothed
//           by an exponential filter f_e = lambda f_e-1 + (1 - lambda) s_e ("a filter on TD").
//   reward  (18) R_e = exp(-mu_e^2 / a^2) + exp(-sigma_e^2 / d^2) - c_on k_e, on the raw statistics.
//   update  once per LLP episode with the transition (s_e-1, k_e, R_e, s_e); terminal when episode
//           e+1 starts a scheduled change (the HLP's episode is one environment period).
//   rule    paper:     k = [u + N(0, sigma) > 0],            actor direction u' - u
//           bernoulli: k ~ Bernoulli(p_on = 1/(1 + e^-u)),   actor direction k - p_on
//   input   kLevel: s_e as above; kChange: the z-scores of a ChangeDetector instead; kOutcome:
//           s_e = (failure ratio over the last outcome_window episodes, filtered sigma_e).
//   reward  kOutcome (instead of (18)): R_e = s - (1 - s)(failure_cost (1 - k_e) + learning_failure_cost k_e)
//           - c_on k_e, with s = 1 when episode e succeeded: a success played learning pays c_on less
//           than one played greedily; with learning_failure_cost below failure_cost, a failure played
//           learning is charged less than one played with learning off.
//   span    with min_on = K > 1, a decision "on" holds for K episodes: the K - 1 episodes after it are
//           on whatever the actor says, and carry no actor update (the critic still learns from them).
// Deployed (not training) it acts greedily: k = [u > 0] under both rules, and nothing is updated.
#include <array>
#include <optional>
#include <random>

#include "facl/actor_critic.hpp"
#include "facl/normal.hpp"
#include "facl/random.hpp"
#include "facl/td_stats.hpp"
#include "switch/outcome_window.hpp"
#include "switch/switch_policy.hpp"

namespace tdswitch::learning_switch {

enum class DecisionRule { kPaper, kBernoulli };

// What the HLP sees of the TD statistics: their (filtered) level, how far they moved lately, or
// their level in units of the LLP's own calibrated spread (scale-free across LLPs).
// kOutcome: the failure ratio of the last episodes and the filtered TD std, which tells a loud LLP
// that still succeeds from one that fails.
// kOutcomeSpan: the failure ratio and the share of the last span_window episodes played learning
// (the config sets 5 x outcome_window), which tells a switch that has been learning for a while with the failures still there (learning
// does not help this LLP) from one that has just started.
enum class SwitchInputKind { kLevel, kChange, kScaled, kOutcome, kOutcomeSpan };
// The inputs whose first component is the failure ratio of the last outcome_window episodes.
constexpr bool sees_outcome(SwitchInputKind k) { return k == SwitchInputKind::kOutcome || k == SwitchInputKind::kOutcomeSpan; }

// What reward (18) is computed on: the raw TD statistics (scales a, d), or the standardised ones of
// TdCalibration (scales scaled_a, scaled_d, in units of the calibrated spread). kAnomaly is kScaled, except
// that an episode played with learning on is not charged for its TD std: the std term's shortfall
// 1 - exp(-z^2/d^2) is what learning is there to remove, so learning pays (net of cost_on) while the
// statistics are anomalous and costs cost_on while they are normal.
// kOutcome pays for the episode's outcome instead of the TD statistics (see the header).
enum class SwitchRewardKind { kTd, kScaled, kAnomaly, kOutcome };

// Where the outcome overrides the HLP (a shield around the learned decision; "window" and "level"
// are those of the success-threshold yardstick: its k, and the LLP's calibrated greedy success minus
// its margin):
//   kNone   the HLP decides every episode;
//   kFloor  learning is on while the success ratio of the last window episodes is below the level,
//           as the yardstick would have it; the HLP decides elsewhere;
//   kFloorQuiet  kFloor, and learning is off while none of those episodes failed: the HLP decides
//           only where the outcome is ambiguous (some failures, not enough for the floor).
//   kFloorHold  learning starts only by the floor; once the floor lets go, the HLP decides whether
//           it goes on (and off is then off until the floor fires again): the HLP learns how long
//           to keep learning, the one thing the rule decides blindly.
//   kFloorVeto  learning is off wherever the floor is not; inside it the HLP decides (it may veto the
//           rule's learning where learning has not paid).
// A decision the guard takes carries no actor update (the critic still learns from it), as in a
// min_on span.
enum class SwitchGuard { kNone, kFloor, kFloorQuiet, kFloorHold, kFloorVeto };

// The TD statistics of one LLP in the environment it was trained for, with learning off or on:
// robust centre (median) and spread (1.4826 x MAD) of the per-episode TD mean and std, from
// calibration episodes (calibrate_td in change_detectors.hpp). Standardising by the scale of the episode's own mode removes both the
// LLP's TD scale (it differs 8x between pretraining seeds) and the exploration noise of learning
// episodes (which would otherwise make every learning episode look like a broken environment).
struct TdCalibration {
  double std_median = 0.0, std_spread = 1.0, mean_median = 0.0, mean_spread = 1.0;
  facl::TdSummary standardise(const facl::TdSummary& td) const {
    return {(td.mean - mean_median) / mean_spread, (td.std - std_median) / std_spread, td.count};
  }
};

struct SwitchParams {
  facl::ActorCriticParams learning;  // alpha, beta, gamma, actor weight clip
  DecisionRule rule = DecisionRule::kPaper;
  double sigma = 0.5;  // exploration of the paper rule
  double a = 0.01;  // reward (18) scale of the TD mean
  double d = 0.05;  // reward (18) scale of the TD std
  double cost_on = 0.0;  // subtracted from the reward of an episode played with learning on
  double filter = 0.0;  // lambda of the exponential TD filter; 0 = off
  int min_on = 1;  // once learning is switched on it stays on for at least this many episodes
  SwitchInputKind input = SwitchInputKind::kLevel;
  double baseline = 0.995;  // input kChange: lambda of the slow baseline filter
  SwitchRewardKind reward = SwitchRewardKind::kTd;
  double explore_floor = 0.0;  // bernoulli rule in training: p_on kept within [f, 1 - f], so that
                               // both decisions keep being tried in every state
  double scaled_a = 3.0;  // reward kScaled: scale of the standardised TD mean
  double scaled_d = 3.0;  // reward kScaled: scale of the standardised TD std (above its centre)
  TdCalibration scale_off, scale_on;  // input or reward kScaled: the LLP's calibration per mode
  int outcome_window = 10;  // input kOutcome: the failure ratio's window, in episodes
  int span_window = 50;  // input kOutcomeSpan: the learning share's window, in episodes
  double failure_cost = 1.0;  // reward kOutcome: charge of a failed episode played with learning off
  // reward kOutcome: charge of a failed episode played learning, beside cost_on (0: a failure the
  // switch is acting on costs only the learning; failure_cost: the outcome alone is paid for)
  double learning_failure_cost = 0.0;
  // input kOutcome: the actor starts at u = prior x (2 f - 1) over the failure ratio f instead of 0,
  // so that a rule training never reached decides "learn while failing" (0: start at zero, as the
  // paper does).
  double outcome_prior = 0.0;
  // input kOutcome with outcome_excess: the failure ratio above the LLP's own calibrated greedy
  // failure rate (normal_failure), clamped at 0, so that an LLP that fails now and then when fit
  // does not look broken.
  bool outcome_excess = false;
  double normal_failure = 0.0;
  SwitchGuard guard = SwitchGuard::kNone;
  int guard_window = 10;  // the guard's k (switch.success_window)
  double guard_margin = 0.2;  // its level: 1 - normal_failure - this (switch.success_margin)
};

// Input kChange: for the TD mean and std each, z = (f - b) / s, with f the statistic through the
// fast filter (lambda = SwitchParams::filter), b through the slow one (lambda = baseline), and s the
// slowly filtered standard deviation of the statistic about b (bias-corrected). |z| rises for some
// tens of episodes after the statistics move (an environment change, or the LLP adapting), and is
// near 0 while they are steady; it is scale-free, so it needs no calibration.
class ChangeDetector {
 public:
  ChangeDetector(double fast, double slow) : fast_(fast), slow_(slow) {}
  void reset() { n_ = 0; }
  std::array<double, 2> update(const facl::TdSummary& td);
  void save_state(facl::StateWriter& out) const;
  void load_state(facl::StateReader& in);

 private:
  double fast_, slow_;
  int n_ = 0;
  double weight_ = 0.0;  // 1 - slow^n, the variance's bias correction
  std::array<double, 2> f_{}, b_{}, v_{};
};

// Reward (18) minus the learning cost; with reward kOutcome, the outcome reward of the header.
double switch_reward(const EpisodeSummary& episode, bool learning_was_on, const SwitchParams& p);

class LearningSwitch final : public SwitchPolicy {
 public:
  // `rules` has two inputs: TD mean, TD std.
  LearningSwitch(facl::RuleBase rules, const SwitchParams& params, facl::Rng rng, bool training);

  using Step = SwitchStep;
  // The decision for the first episode, from the state (0, 0); `output` is the actor's u.
  Decision first_decision() override;
  // Episode e ended with `td`; `period_ends` when episode e+1 starts a scheduled change.
  SwitchStep after_episode(const EpisodeSummary& episode, bool period_ends) override;
  void save_state(facl::StateWriter& out) const override;
  void load_state(facl::StateReader& in) override;

  // The LLP it watches changed (deployed with another LLP than it was trained with, or switch
  // training over several LLPs): its calibration, and the reward scales a, d.
  void set_calibration(double a, double d, const TdCalibration& off, const TdCalibration& on) {
    params_.a = a;
    params_.d = d;
    params_.scale_off = off;
    params_.scale_on = on;
  }

  bool training() const { return training_; }
  void set_training(bool on) { training_ = on; }
  const std::array<double, 2>& state() const { return state_; }
  facl::ActorCritic& policy() { return policy_; }
  const facl::ActorCritic& policy() const { return policy_; }

 private:
  Decision decide();
  // What switch.guard decides for the next episode (on or off), or nothing where the HLP decides.
  std::optional<bool> guard_decision();

  facl::ActorCritic policy_;
  SwitchParams params_;
  facl::Rng rng_;
  bool training_;
  const facl::ZigguratNormal* noise_ = &facl::standard_normal();
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::array<double, 2> state_{0.0, 0.0};
  bool filter_started_ = false;
  facl::Firing firing_;  // of state_
  bool learning_on_ = false;  // k of the episode being played
  double direction_ = 0.0;  // its actor direction
  int held_ = 0;  // episodes still to be played on because of min_on
  ChangeDetector detector_;
  OutcomeWindow outcomes_;  // input kOutcome
  OutcomeWindow guarded_;  // the guard's window
  OutcomeWindow learned_;  // input kOutcomeSpan: a "failure" here is an episode played learning
  bool engaged_ = false;  // guard kFloorHold: learning went on by the floor and has not gone off since
};

}  // namespace tdswitch::learning_switch
