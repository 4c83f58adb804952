#include "facl/actor_critic.hpp"

#include <stdexcept>

namespace tdswitch::facl {

ActorCritic::ActorCritic(RuleBase rules, ActorCriticParams params)
    : rules_(std::move(rules)),
      params_(params),
      actor_(Eigen::VectorXd::Zero(rules_.rule_count())),
      critic_(Eigen::VectorXd::Zero(rules_.rule_count())) {
  if (!(params.weight_min <= params.weight_max))
    throw std::invalid_argument("actor-critic: weight_min must not exceed weight_max");
}

}  // namespace tdswitch::facl
