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
//   reward  kOutcome (instead of (18)): R_e = 1 - c_on k_e for a success; for a failure,
//           -failure_cost played with learning off, -c_on played learning (the switch acts on it).
//   span    with min_on = K > 1, a decision "on" holds for K episodes: the K - 1 episodes after it are
//           on whatever the actor says, and carry no actor update (the critic still learns from them).
// Deployed (not training) it acts greedily: k = [u > 0] under both rules, and nothing is updated.
#include <array>
#include <random>

#include "facl/actor_critic.hpp"
#include "facl/normal.hpp"
#include "facl/random.hpp"
#include "facl/td_stats.hpp"
#include "switch/outcome_window.hpp"
#include "switch/switch_policy.hpp"

namespace tdswitch::learning_switch {

enum class DecisionRule { kPaper, kBernoulli };

// What the HLP sees: the (filtered) TD mean and std (kLevel), their z-scores against a slow
// baseline, i.e. how far they moved lately (kChange), or the failure ratio of the last
// outcome_window episodes and the filtered TD std (kOutcome), which tells a loud LLP that still
// succeeds from one that fails. The numbers are those an HLP file stores in its "input" meta field:
// 2 (scaled) and 4 (outcome-span) were removed (CHANGES.md), and a file of either is refused by name.
enum class SwitchInputKind { kLevel = 0, kChange = 1, kOutcome = 3 };
// The name of a stored input number, the removed ones included; "unknown" for any other.
const char* input_kind_name(int stored);
// Whether this build runs a stored input number.
bool input_kind_runs(int stored);

// What the HLP is paid: reward (18) on the raw TD statistics (scales a, d), or kOutcome, the
// episode's outcome (see the header).
enum class SwitchRewardKind { kTd, kOutcome };

// The TD statistics of one LLP in the environment it was trained for, with learning off or on:
// robust centre (median) and spread (1.4826 x MAD) of the per-episode TD mean and std, from
// calibration episodes (calibrate_td in change_detectors.hpp). The change detectors standardise by
// the learning-off one. The learned switch no longer reads either (its scaled input and reward were
// removed), but both still travel with it, into HLP files and checkpoints, whose fields stay as they
// were so that old files load.
struct TdCalibration {
  double std_median = 0.0, std_spread = 1.0, mean_median = 0.0, mean_spread = 1.0;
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
  TdCalibration scale_off, scale_on;  // the LLP's calibration per mode (carried, see TdCalibration)
  int outcome_window = 10;  // input kOutcome: the failure ratio's window, in episodes
  double failure_cost = 1.0;  // reward kOutcome: charge of a failed episode played with learning off
  double normal_failure = 0.0;  // the LLP's calibrated greedy failure rate (carried into HLP files)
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
};

}  // namespace tdswitch::learning_switch
