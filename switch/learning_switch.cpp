#include "switch/learning_switch.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tdswitch::learning_switch {

const char* input_kind_name(int stored) {
  switch (stored) {
    case 0: return "level";
    case 1: return "change";
    case 2: return "scaled";
    case 3: return "outcome";
    case 4: return "outcome-span";
    default: return "unknown";
  }
}

bool input_kind_runs(int stored) {
  for (const SwitchInputKind k : {SwitchInputKind::kLevel, SwitchInputKind::kChange, SwitchInputKind::kOutcome})
    if (stored == static_cast<int>(k)) return true;
  return false;
}

double switch_reward(const EpisodeSummary& episode, bool learning_was_on, const SwitchParams& p) {
  const facl::TdSummary& td = episode.td;
  if (p.reward == SwitchRewardKind::kOutcome) {
    if (episode.success) return 1.0 - (learning_was_on ? p.cost_on : 0.0);
    return learning_was_on ? -p.cost_on : -p.failure_cost;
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
      outcomes_(params.outcome_window) {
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
  if (!(params.failure_cost >= 0.0)) throw std::invalid_argument("learning switch: failure_cost must be >= 0");
  if (!(params.baseline > 0.0 && params.baseline < 1.0))
    throw std::invalid_argument("learning switch: baseline must be in (0, 1)");
}

Decision LearningSwitch::first_decision() {
  state_ = {0.0, 0.0};
  filter_started_ = false;
  held_ = 0;
  detector_.reset();
  outcomes_.clear();
  policy_.rules().fire(state_, firing_);
  return decide();
}

SwitchStep LearningSwitch::after_episode(const EpisodeSummary& episode, bool period_ends) {
  const facl::TdSummary& td = episode.td;
  const double reward = switch_reward(episode, learning_on_, params_);
  const double lambda = filter_started_ ? params_.filter : 0.0;
  filter_started_ = true;
  std::array<double, 2> next_state;
  if (params_.input == SwitchInputKind::kChange) {
    next_state = detector_.update(td);
  } else if (params_.input == SwitchInputKind::kOutcome) {
    outcomes_.add(episode.success);
    next_state = {outcomes_.failure_ratio(), lambda * state_[1] + (1.0 - lambda) * td.std};
  } else {
    next_state = {lambda * state_[0] + (1.0 - lambda) * td.mean, lambda * state_[1] + (1.0 - lambda) * td.std};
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
  if (params_.input == SwitchInputKind::kOutcome) outcomes_.save_state(out);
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
  if (params_.input == SwitchInputKind::kOutcome) outcomes_.load_state(in);
  policy_.rules().fire(state_, firing_);  // firing_ is always that of state_
}

Decision LearningSwitch::decide() {
  const double u = policy_.action(firing_);
  if (held_ > 0) {  // inside a learning span of min_on episodes
    --held_;
    learning_on_ = true;
    direction_ = 0.0;
    return {true, u};
  }
  if (!training_) {
    learning_on_ = u > 0.0;
    direction_ = 0.0;
  } else if (params_.rule == DecisionRule::kPaper) {
    const double explored = u + params_.sigma * (*noise_)(rng_);
    learning_on_ = explored > 0.0;
    direction_ = explored - u;
  } else {
    const double p_on = 1.0 / (1.0 + std::exp(-u));
    learning_on_ = uniform_(rng_) < p_on;
    direction_ = (learning_on_ ? 1.0 : 0.0) - p_on;
  }
  if (learning_on_) held_ = params_.min_on - 1;
  return {learning_on_, u};
}

}  // namespace tdswitch::learning_switch
