#pragma once
// What decides, after each LLP episode, whether the LLP learns in the next one: the learned switch
// (HLP), or a baseline it is compared with (fixed on/off, a threshold on the TD std). One small
// interface, so that the in-process port and the switch process treat every mode alike.
#include <stdexcept>

#include "facl/checkpoint.hpp"
#include "facl/td_stats.hpp"

namespace tdswitch::learning_switch {

struct Decision {
  bool learning_on = false;
  double output = 0.0;  // what the decision was taken from: the HLP's u, or the filtered TD std
};

struct SwitchStep {
  double reward;  // R_e of the episode just played (reward (18), also reported by the baselines)
  Decision next;  // k_e+1
};

class SwitchPolicy {
 public:
  virtual ~SwitchPolicy() = default;
  // The decision for the first episode, before any was played.
  virtual Decision first_decision() = 0;
  // Episode e ended with `td` (learning was on in it or not); `period_ends` when episode e+1 starts a
  // scheduled change.
  virtual SwitchStep after_episode(const facl::TdSummary& td, bool period_ends) = 0;
  // Between episodes, for a checkpoint: everything after_episode's next call depends on (weights,
  // random stream, filters, spans). A switch that keeps nothing writes nothing.
  virtual void save_state(facl::StateWriter&) const {}
  virtual void load_state(facl::StateReader&) {}
};

}  // namespace tdswitch::learning_switch
