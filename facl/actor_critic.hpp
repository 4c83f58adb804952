#pragma once
// Fuzzy Actor-Critic Learning (FACL), docs/design.md 1: a Takagi-Sugeno actor w and critic z over one
// shared rule base.
//
//   actor  (1)     u = sum_l phi_l w_l
//   critic (5,6)   V_t = sum_l phi_t,l z_l,  V_t+1 = sum_l phi_t+1,l z_l  (V_t+1 = 0 if terminal)
//   TD     (7)     delta = r_t+1 + gamma V_t+1 - V_t
//   critic (8)     z_l += alpha delta phi_t,l
//   actor  (4)     w_l += beta delta phi_t,l d, then w_l clipped to [w_min, w_max]
//
// `d` is the direction of the executed action: u' - u for the continuous actor (4), k - p_on for the
// Bernoulli switch (docs/design.md 4.4). Exploration is the caller's: it owns the random generator.
#include <Eigen/Core>

#include "facl/rule_base.hpp"

namespace tdswitch::facl {

struct ActorCriticParams {
  double alpha = 0.0;  // critic rate
  double beta = 0.0;   // actor rate
  double gamma = 1.0;  // discount
  double weight_min = -1e300;  // actor weights are clipped to [weight_min, weight_max] after (4)
  double weight_max = 1e300;
};

class StateWriter;  // facl/checkpoint.hpp
class StateReader;

class ActorCritic final {
 public:
  ActorCritic(RuleBase rules, ActorCriticParams params);

  const RuleBase& rules() const { return rules_; }
  const ActorCriticParams& params() const { return params_; }
  Eigen::VectorXd& actor() { return actor_; }
  Eigen::VectorXd& critic() { return critic_; }
  const Eigen::VectorXd& actor() const { return actor_; }
  const Eigen::VectorXd& critic() const { return critic_; }

  // Checkpoints: both weight vectors; a load replaces them only once both read back whole and
  // of this rule base's size (else CheckpointError).
  void save_weights(StateWriter& out) const;
  void load_weights(StateReader& in);

  double action(const Firing& f) const { return evaluate(actor_, f); }
  double value(const Firing& f) const { return evaluate(critic_, f); }

  // (7) with the parameters before any update; `next` is null on a terminal transition.
  double temporal_difference(double reward, const Firing& now, const Firing* next) const {
    const double v_next = next ? value(*next) : 0.0;
    return reward + params_.gamma * v_next - value(now);
  }

  // (8) and (4) for one transition out of `now`.
  void update(const Firing& now, double delta, double direction) {
    const double critic_scale = params_.alpha * delta;
    const double actor_scale = params_.beta * delta * direction;
    double* z = critic_.data();
    double* w = actor_.data();
    for (int j = 0; j < now.count; ++j) {  // one pass: both systems share the firing rules
      const int l = now.rule[j];
      const double phi = now.strength[j];
      z[l] += critic_scale * phi;
      const double v = w[l] + actor_scale * phi;
      w[l] = v < params_.weight_min ? params_.weight_min : (v > params_.weight_max ? params_.weight_max : v);
    }
  }

 private:
  RuleBase rules_;
  ActorCriticParams params_;
  Eigen::VectorXd actor_;
  Eigen::VectorXd critic_;
};

}  // namespace tdswitch::facl
