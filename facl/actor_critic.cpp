#include "facl/actor_critic.hpp"

#include <stdexcept>

#include "facl/checkpoint.hpp"

namespace tdswitch::facl {

void ActorCritic::save_weights(StateWriter& out) const {
  out.put_vector(actor_);
  out.put_vector(critic_);
}

void ActorCritic::load_weights(StateReader& in) {
  Eigen::VectorXd actor = in.get_vector(rules_.rule_count());
  Eigen::VectorXd critic = in.get_vector(rules_.rule_count());
  actor_ = std::move(actor);
  critic_ = std::move(critic);
}

ActorCritic::ActorCritic(RuleBase rules, ActorCriticParams params)
    : rules_(std::move(rules)),
      params_(params),
      actor_(Eigen::VectorXd::Zero(rules_.rule_count())),
      critic_(Eigen::VectorXd::Zero(rules_.rule_count())) {
  if (!(params.weight_min <= params.weight_max))
    throw std::invalid_argument("actor-critic: weight_min must not exceed weight_max");
}

}  // namespace tdswitch::facl
