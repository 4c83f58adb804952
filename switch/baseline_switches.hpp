#pragma once
// The switches a learned one is measured against: learning always off or always on
// (switch.mode=off|on), and switch.mode=threshold: learning on while the filtered TD std of the last
// episode exceeds a level. All report reward (18) for the episodes they decided, for comparison.
#include "switch/learning_switch.hpp"

namespace tdswitch::learning_switch {

class FixedSwitch final : public SwitchPolicy {
 public:
  FixedSwitch(bool learning_on, const SwitchParams& reward) : on_(learning_on), reward_(reward) {}
  Decision first_decision() override { return {on_, 0.0}; }
  SwitchStep after_episode(const facl::TdSummary& td, bool) override {
    return {switch_reward(td, on_, reward_), {on_, 0.0}};
  }

 private:
  bool on_;
  SwitchParams reward_;
};

class ThresholdSwitch final : public SwitchPolicy {
 public:
  // On iff f_e > level, f_e the TD std through the exponential filter of `reward.filter`.
  ThresholdSwitch(double level, const SwitchParams& reward) : level_(level), reward_(reward) {}
  Decision first_decision() override { return {false, 0.0}; }
  SwitchStep after_episode(const facl::TdSummary& td, bool) override {
    const double lambda = started_ ? reward_.filter : 0.0;
    started_ = true;
    filtered_ = lambda * filtered_ + (1.0 - lambda) * td.std;
    const double reward = switch_reward(td, on_, reward_);
    on_ = filtered_ > level_;
    return {reward, {on_, filtered_}};
  }

 private:
  double level_;
  SwitchParams reward_;
  bool started_ = false;
  bool on_ = false;
  double filtered_ = 0.0;
};

}  // namespace tdswitch::learning_switch
