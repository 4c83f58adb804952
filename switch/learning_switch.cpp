#include "switch/learning_switch.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace tdswitch::learning_switch {

double switch_reward(const EpisodeSummary& episode, bool learning_was_on, const SwitchParams& p) {
  const facl::TdSummary& td = episode.td;
  if (p.reward == SwitchRewardKind::kOutcome) {
    if (episode.success) return 1.0 - (learning_was_on ? p.cost_on : 0.0);
    return learning_was_on ? -p.learning_failure_cost - p.cost_on : -p.failure_cost;
  }
  if (p.reward != SwitchRewardKind::kTd) {
    const facl::TdSummary z = (learning_was_on ? p.scale_on : p.scale_off).standardise(td);
    const double m = z.mean / p.scaled_a;
    const double s = std::max(0.0, z.std) / p.scaled_d;  // a std below its usual level is no penalty
    const double std_term = p.reward == SwitchRewardKind::kAnomaly && learning_was_on ? 1.0 : std::exp(-s * s);
    return std::exp(-m * m) + std_term - (learning_was_on ? p.cost_on : 0.0);
  }
  const double m = td.mean / p.a;
  const double s = td.std / p.d;
  return std::exp(-m * m) + std::exp(-s * s) - (learning_was_on ? p.cost_on : 0.0);
}

std::array<double, 2> ChangeDetector::update(const facl::TdSummary& td) {
  const std::array<double, 2> x{td.mean, td.std};
  std::array<double, 2> z{0.0, 0.0};
  if (n_++ == 0) {
    f_ = x;
    b_ = x;
    v_ = {0.0, 0.0};
    weight_ = 0.0;
    return z;
  }
  weight_ = slow_ * weight_ + (1.0 - slow_);
  for (int j = 0; j < 2; ++j) {
    const double d = x[j] - b_[j];
    v_[j] = slow_ * v_[j] + (1.0 - slow_) * d * d;
    f_[j] = fast_ * f_[j] + (1.0 - fast_) * x[j];
    b_[j] = slow_ * b_[j] + (1.0 - slow_) * x[j];
    const double var = v_[j] / weight_;
    z[j] = var > 0.0 ? (f_[j] - b_[j]) / std::sqrt(var) : 0.0;
  }
  return z;
}

void ChangeDetector::save_state(facl::StateWriter& out) const {
  out.put(n_);
  out.put(weight_);
  for (const auto* a : {&f_, &b_, &v_})
    for (const double x : *a) out.put(x);
}

void ChangeDetector::load_state(facl::StateReader& in) {
  n_ = in.get<int>();
  weight_ = in.get<double>();
  for (auto* a : {&f_, &b_, &v_})
    for (double& x : *a) x = in.get<double>();
}

LearningSwitch::LearningSwitch(facl::RuleBase rules, const SwitchParams& params, facl::Rng rng, bool training)
    : policy_(std::move(rules), params.learning),
      params_(params),
      rng_(rng),
      training_(training),
      detector_(params.filter, params.baseline),
      outcomes_(params.outcome_window),
      guarded_(params.guard_window),
      learned_(params.span_window) {
  if (policy_.rules().input_count() != 2)
    throw std::invalid_argument("learning switch: the rule base must have 2 inputs (TD mean, TD std)");
  if (!(params.a > 0.0) || !(params.d > 0.0))
    throw std::invalid_argument("learning switch: reward scales a and d must be > 0");
  if (!(params.filter >= 0.0 && params.filter < 1.0))
    throw std::invalid_argument("learning switch: filter must be in [0, 1)");
  if (params.min_on < 1) throw std::invalid_argument("learning switch: min_on must be >= 1");
  for (const TdCalibration* t : {&params.scale_off, &params.scale_on})
    if (!(t->mean_spread > 0.0) || !(t->std_spread > 0.0))
      throw std::invalid_argument("learning switch: calibrated TD spreads must be > 0");
  if (!(params.explore_floor >= 0.0 && params.explore_floor < 0.5))
    throw std::invalid_argument("learning switch: explore_floor must be in [0, 0.5)");
  if (!(params.scaled_a > 0.0) || !(params.scaled_d > 0.0))
    throw std::invalid_argument("learning switch: scaled reward scales must be > 0");
  if (!(params.failure_cost >= 0.0)) throw std::invalid_argument("learning switch: failure_cost must be >= 0");
  if (!(params.learning_failure_cost >= 0.0))
    throw std::invalid_argument("learning switch: learning_failure_cost must be >= 0");
  if (sees_outcome(params.input) && params.outcome_prior != 0.0) {
    // Rule l's failure-ratio MF is l mod K0 (the first input varies fastest).
    const facl::FuzzyPartition& failure = policy_.rules().inputs()[0];
    auto& w = policy_.actor();
    for (Eigen::Index l = 0; l < w.size(); ++l)
      w[l] = params.outcome_prior * (2.0 * failure.centre(static_cast<int>(l % failure.count())) - 1.0);
  }
  if (params.guard_window < 1) throw std::invalid_argument("learning switch: the guard's window must be >= 1");
  if (!(params.baseline > 0.0 && params.baseline < 1.0))
    throw std::invalid_argument("learning switch: baseline must be in (0, 1)");
}

Decision LearningSwitch::first_decision() {
  state_ = {0.0, 0.0};
  filter_started_ = false;
  held_ = 0;
  detector_.reset();
  outcomes_.clear();
  guarded_.clear();
  learned_.clear();
  engaged_ = false;
  policy_.rules().fire(state_, firing_);
  return decide();
}

SwitchStep LearningSwitch::after_episode(const EpisodeSummary& episode, bool period_ends) {
  const facl::TdSummary& td = episode.td;
  const double reward = switch_reward(episode, learning_on_, params_);
  const double lambda = filter_started_ ? params_.filter : 0.0;
  filter_started_ = true;
  if (params_.guard != SwitchGuard::kNone) guarded_.add(episode.success);
  std::array<double, 2> next_state;
  if (params_.input == SwitchInputKind::kChange) {
    next_state = detector_.update(td);
  } else if (sees_outcome(params_.input)) {
    outcomes_.add(episode.success);
    const double f = outcomes_.failure_ratio();
    double second = lambda * state_[1] + (1.0 - lambda) * td.std;
    if (params_.input == SwitchInputKind::kOutcomeSpan) {
      learned_.add(!learning_on_);
      second = learned_.failure_ratio();
    }
    next_state = {params_.outcome_excess ? std::max(0.0, f - params_.normal_failure) : f, second};
  } else {
    const facl::TdSummary x =
        params_.input == SwitchInputKind::kScaled ? (learning_on_ ? params_.scale_on : params_.scale_off).standardise(td) : td;
    next_state = {lambda * state_[0] + (1.0 - lambda) * x.mean, lambda * state_[1] + (1.0 - lambda) * x.std};
  }
  facl::Firing next;
  policy_.rules().fire(next_state, next);
  if (training_) {
    const double delta = policy_.temporal_difference(reward, firing_, period_ends ? nullptr : &next);
    policy_.update(firing_, delta, direction_);
  }
  state_ = next_state;
  firing_ = next;
  return {reward, decide()};
}

void LearningSwitch::save_state(facl::StateWriter& out) const {
  policy_.save_weights(out);
  out.put_rng(rng_);
  // The calibration may have changed since construction (switch training over several LLPs).
  for (const double x : {params_.a, params_.d}) out.put(x);
  for (const TdCalibration* t : {&params_.scale_off, &params_.scale_on})
    for (const double x : {t->std_median, t->std_spread, t->mean_median, t->mean_spread}) out.put(x);
  out.put(training_);
  out.put(state_[0]);
  out.put(state_[1]);
  out.put(filter_started_);
  out.put(learning_on_);
  out.put(direction_);
  out.put(held_);
  detector_.save_state(out);
  if (sees_outcome(params_.input)) outcomes_.save_state(out);
  if (params_.input == SwitchInputKind::kOutcomeSpan) learned_.save_state(out);
  if (params_.guard != SwitchGuard::kNone) {
    guarded_.save_state(out);
    out.put(engaged_);
  }
}

void LearningSwitch::load_state(facl::StateReader& in) {
  policy_.load_weights(in);
  in.get_rng(rng_);
  params_.a = in.get<double>();
  params_.d = in.get<double>();
  for (TdCalibration* t : {&params_.scale_off, &params_.scale_on}) {
    t->std_median = in.get<double>();
    t->std_spread = in.get<double>();
    t->mean_median = in.get<double>();
    t->mean_spread = in.get<double>();
  }
  training_ = in.get<bool>();
  state_[0] = in.get<double>();
  state_[1] = in.get<double>();
  filter_started_ = in.get<bool>();
  learning_on_ = in.get<bool>();
  direction_ = in.get<double>();
  held_ = in.get<int>();
  detector_.load_state(in);
  if (sees_outcome(params_.input)) outcomes_.load_state(in);
  if (params_.input == SwitchInputKind::kOutcomeSpan) learned_.load_state(in);
  if (params_.guard != SwitchGuard::kNone) {
    guarded_.load_state(in);
    engaged_ = in.get<bool>();
  }
  policy_.rules().fire(state_, firing_);  // firing_ is always that of state_
}

std::optional<bool> LearningSwitch::guard_decision() {
  if (params_.guard == SwitchGuard::kNone) return std::nullopt;
  const double success = guarded_.success_ratio();  // 1 before the first episode
  const bool floor = success < 1.0 - params_.normal_failure - params_.guard_margin;
  if (floor) engaged_ = true;
  switch (params_.guard) {
    case SwitchGuard::kNone: break;
    case SwitchGuard::kFloor:
      if (floor) return true;
      break;
    case SwitchGuard::kFloorQuiet:
      if (floor) return true;
      if (success == 1.0) return false;
      break;
    case SwitchGuard::kFloorHold:
      if (floor) return true;
      if (!engaged_) return false;
      break;
    case SwitchGuard::kFloorVeto:
      if (!floor) return false;
      break;
  }
  return std::nullopt;
}

Decision LearningSwitch::decide() {
  const double u = policy_.action(firing_);
  if (held_ > 0) {  // inside a learning span of min_on episodes
    --held_;
    learning_on_ = true;
    direction_ = 0.0;
    return {true, u};
  }
  if (const std::optional<bool> forced = guard_decision()) {
    learning_on_ = *forced;
    direction_ = 0.0;
    if (learning_on_) held_ = params_.min_on - 1;
    return {learning_on_, u};
  }
  if (!training_) {
    learning_on_ = u > 0.0;
    direction_ = 0.0;
  } else if (params_.rule == DecisionRule::kPaper) {
    const double explored = u + params_.sigma * (*noise_)(rng_);
    learning_on_ = explored > 0.0;
    direction_ = explored - u;
  } else {
    const double p_on = std::clamp(1.0 / (1.0 + std::exp(-u)), params_.explore_floor, 1.0 - params_.explore_floor);
    learning_on_ = uniform_(rng_) < p_on;
    direction_ = (learning_on_ ? 1.0 : 0.0) - p_on;
  }
  if (learning_on_) held_ = params_.min_on - 1;
  else engaged_ = false;
  return {learning_on_, u};
}

}  // namespace tdswitch::learning_switch
