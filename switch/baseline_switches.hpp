#pragma once
// The switches a learned one is measured against: learning always off or always on
// (switch.mode=off|on), switch.mode=threshold: learning on while the filtered TD std of the last
// episode exceeds a level (and, with min_on = K, for at least K episodes once on), and
// switch.mode=oracle: learning on for the first `span` episodes after each scheduled change, a
// reference that knows the schedule (no TD-based switch can), and switch.mode=success-threshold:
// learning on while the success ratio of the last k episodes is below a level (calibrated from the
// LLP's own greedy success). All report reward (18) for the episodes they decided, for comparison.
#include <algorithm>
#include <cmath>

#include "switch/learning_switch.hpp"

namespace tdswitch::learning_switch {

class FixedSwitch final : public SwitchPolicy {
 public:
  FixedSwitch(bool learning_on, const SwitchParams& reward) : on_(learning_on), reward_(reward) {}
  Decision first_decision() override { return {on_, 0.0}; }
  SwitchStep after_episode(const EpisodeSummary& episode, bool) override {
    return {switch_reward(episode, on_, reward_), {on_, 0.0}};
  }

 private:
  bool on_;
  SwitchParams reward_;
};

class ThresholdSwitch final : public SwitchPolicy {
 public:
  // On iff f_e > level, f_e the TD std through the exponential filter of `reward.filter`; with
  // input kChange, f_e the larger |z| of a ChangeDetector.
  ThresholdSwitch(double level, const SwitchParams& reward)
      : level_(level), reward_(reward), detector_(reward.filter, reward.baseline) {}
  Decision first_decision() override { return {false, 0.0}; }
  SwitchStep after_episode(const EpisodeSummary& episode, bool) override {
    const facl::TdSummary& td = episode.td;
    const double lambda = started_ ? reward_.filter : 0.0;
    started_ = true;
    if (reward_.input == SwitchInputKind::kChange) {
      const auto z = detector_.update(td);
      filtered_ = std::max(std::abs(z[0]), std::abs(z[1]));
    } else {
      filtered_ = lambda * filtered_ + (1.0 - lambda) * td.std;
    }
    const double reward = switch_reward(episode, on_, reward_);
    if (held_ > 0) {
      --held_;
      on_ = true;
    } else {
      on_ = filtered_ > level_;
      if (on_) held_ = reward_.min_on - 1;
    }
    return {reward, {on_, filtered_}};
  }
  void save_state(facl::StateWriter& out) const override {
    out.put(started_);
    out.put(on_);
    out.put(held_);
    out.put(filtered_);
    detector_.save_state(out);
  }
  void load_state(facl::StateReader& in) override {
    started_ = in.get<bool>();
    on_ = in.get<bool>();
    held_ = in.get<int>();
    filtered_ = in.get<double>();
    detector_.load_state(in);
  }

 private:
  double level_;
  SwitchParams reward_;
  bool started_ = false;
  bool on_ = false;
  int held_ = 0;
  double filtered_ = 0.0;
  ChangeDetector detector_;
};

class SuccessThresholdSwitch final : public SwitchPolicy {
 public:
  // On iff the success ratio over the last `window` episodes is below `level` (off until the first
  // episode has been played).
  SuccessThresholdSwitch(double level, int window, const SwitchParams& reward)
      : level_(level), reward_(reward), outcomes_(window) {}
  Decision first_decision() override { return {false, 1.0}; }
  SwitchStep after_episode(const EpisodeSummary& episode, bool) override {
    const double reward = switch_reward(episode, on_, reward_);
    outcomes_.add(episode.success);
    on_ = outcomes_.success_ratio() < level_;
    return {reward, {on_, outcomes_.success_ratio()}};
  }
  void save_state(facl::StateWriter& out) const override {
    out.put(on_);
    outcomes_.save_state(out);
  }
  void load_state(facl::StateReader& in) override {
    on_ = in.get<bool>();
    outcomes_.load_state(in);
  }

 private:
  double level_;
  SwitchParams reward_;
  OutcomeWindow outcomes_;
  bool on_ = false;
};

class OracleSwitch final : public SwitchPolicy {
 public:
  // On for the first `span` episodes of every period after a scheduled change (switch.oracle_span).
  OracleSwitch(int span, const SwitchParams& reward) : span_(span), reward_(reward) {}
  Decision first_decision() override { return {false, 0.0}; }
  SwitchStep after_episode(const EpisodeSummary& episode, bool period_ends) override {
    const double reward = switch_reward(episode, on_, reward_);
    if (period_ends) left_ = span_;
    on_ = left_ > 0;
    if (left_ > 0) --left_;
    return {reward, {on_, 0.0}};
  }
  void save_state(facl::StateWriter& out) const override {
    out.put(on_);
    out.put(left_);
  }
  void load_state(facl::StateReader& in) override {
    on_ = in.get<bool>();
    left_ = in.get<int>();
  }

 private:
  int span_;
  SwitchParams reward_;
  bool on_ = false;
  int left_ = 0;
};

}  // namespace tdswitch::learning_switch
