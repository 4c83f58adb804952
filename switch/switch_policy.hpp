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

// What a switch learns of one LLP episode: the LLP's TD statistics (the controller's) and whether
// the episode succeeded (the plant's: for a team switch, every agent succeeded). A TD-only caller
// may pass the statistics alone; the episode then counts as a success.
struct EpisodeSummary {
  EpisodeSummary(const facl::TdSummary& td_in, bool success_in = true) : td(td_in), success(success_in) {}  // NOLINT: implicit on purpose
  facl::TdSummary td;
  bool success;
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
  // Episode e ended as `episode` says (learning was on in it or not); `period_ends` when episode e+1
  // starts a scheduled change.
  virtual SwitchStep after_episode(const EpisodeSummary& episode, bool period_ends) = 0;
  // Between episodes, for a checkpoint: everything after_episode's next call depends on (weights,
  // random stream, filters, spans). A switch that keeps nothing writes nothing.
  virtual void save_state(facl::StateWriter&) const {}
  virtual void load_state(facl::StateReader&) {}
};

}  // namespace tdswitch::learning_switch
