#pragma once
// Dense reference inference, for tests only: the textbook form of docs/design.md 1.2 that evaluates
// ALL L rules, so that the sparse hot path (RuleBase::fire, evaluate, ActorCritic::update) can be
// checked against it. Deliberately naive and independent of the sparse code: memberships come from
// FuzzyPartition::membership (the reference definition), the rule index is decoded mixed-radix with
// the first input fastest, and the firing strength (3) divides by the explicit normalising sum.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "facl/actor_critic.hpp"
#include "facl/fuzzy_partition.hpp"

namespace tdswitch::facl::testing {

inline int dense_rule_count(const std::vector<FuzzyPartition>& inputs) {
  int l = 1;
  for (const auto& p : inputs) l *= p.count();
  return l;
}

// phi_l = prod_i mu_i,k_i(l)(x_i) / sum_l' prod_i mu_i,k_i(l')(x_i), with
// l = k_0 + K_0 (k_1 + K_1 (k_2 + ...)).
inline Eigen::VectorXd dense_strengths(const std::vector<FuzzyPartition>& inputs, std::span<const double> x) {
  const int rules = dense_rule_count(inputs);
  Eigen::VectorXd phi(rules);
  double sum = 0.0;
  for (int l = 0; l < rules; ++l) {
    int rest = l;
    double product = 1.0;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const int k = rest % inputs[i].count();
      rest /= inputs[i].count();
      product *= inputs[i].membership(k, x[i]);
    }
    phi[l] = product;
    sum += product;
  }
  return phi / sum;
}

// (1), (5), (6): sum over all rules.
inline double dense_evaluate(const Eigen::VectorXd& w, const Eigen::VectorXd& phi) {
  double sum = 0.0;
  for (Eigen::Index l = 0; l < w.size(); ++l) sum += phi[l] * w[l];
  return sum;
}

// One transition, dense: delta (7) from the parameters before the update (V_t+1 = 0 when
// `phi_next` is null), critic (8) over all rules, actor (4) over all rules with each updated weight
// (phi_l != 0) clipped to [weight_min, weight_max]. Returns delta.
inline double dense_update(Eigen::VectorXd& actor, Eigen::VectorXd& critic, const ActorCriticParams& p,
                           const Eigen::VectorXd& phi_now, const Eigen::VectorXd* phi_next, double reward,
                           double direction) {
  const double v_now = dense_evaluate(critic, phi_now);
  const double v_next = phi_next ? dense_evaluate(critic, *phi_next) : 0.0;
  const double delta = reward + p.gamma * v_next - v_now;
  for (Eigen::Index l = 0; l < critic.size(); ++l) critic[l] += p.alpha * delta * phi_now[l];
  for (Eigen::Index l = 0; l < actor.size(); ++l) {
    if (phi_now[l] == 0.0) continue;
    double w = actor[l] + p.beta * delta * phi_now[l] * direction;
    if (w < p.weight_min) w = p.weight_min;
    if (w > p.weight_max) w = p.weight_max;
    actor[l] = w;
  }
  return delta;
}

}  // namespace tdswitch::facl::testing
