#include "controllers/llp_agent.hpp"

#include <algorithm>
#include <stdexcept>

namespace tdswitch::controllers {
namespace {

facl::ActorCriticParams with_action_clip(facl::ActorCriticParams p, const LlpParams& llp) {
  p.weight_min = llp.action_min;
  p.weight_max = llp.action_max;
  return p;
}

}  // namespace

LlpAgent::LlpAgent(facl::RuleBase rules, const LlpParams& params, facl::Rng rng)
    : policy_(std::move(rules), with_action_clip(params.learning, params)),
      sigma_(params.sigma),
      action_min_(params.action_min),
      action_max_(params.action_max),
      rng_(rng) {
  if (!(params.sigma >= 0.0)) throw std::invalid_argument("LLP: exploration sigma must be >= 0");
}

void LlpAgent::start_episode(bool learning) {
  learning_ = learning;
  td_.clear();
}

double LlpAgent::observe(std::span<const double> observation, double reward, msg::StepStatus status) {
  const int next = 1 - now_;
  policy_.rules().fire(observation, firing_[next]);
  if (status != msg::StepStatus::kFirst) {
    const facl::Firing& now = firing_[now_];
    const bool terminal = status == msg::StepStatus::kTerminal;
    const double delta = policy_.temporal_difference(reward, now, terminal ? nullptr : &firing_[next]);
    last_td_ = delta;
    td_.add(delta);
    if (learning_) policy_.update(now, delta, executed_ - greedy_);
    if (msg::episode_over(status)) return 0.0;
  }
  now_ = next;
  greedy_ = policy_.action(firing_[now_]);
  double u = greedy_;
  if (learning_ && sigma_ > 0.0) u += sigma_ * (*noise_)(rng_);
  executed_ = std::clamp(u, action_min_, action_max_);
  return executed_;
}

void LlpAgent::save_state(facl::StateWriter& out) const {
  policy_.save_weights(out);
  out.put_rng(rng_);
}

void LlpAgent::load_state(facl::StateReader& in) {
  policy_.load_weights(in);
  in.get_rng(rng_);
}

}  // namespace tdswitch::controllers
