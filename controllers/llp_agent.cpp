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
      rng_(rng),
      review_(params.review) {
  if (!(params.sigma >= 0.0)) throw std::invalid_argument("LLP: exploration sigma must be >= 0");
}

void LlpAgent::start_episode(bool learning) {
  if (review_.restarts() && anchor_actor_.size() == 0) {
    anchor_actor_ = policy_.actor();
    anchor_critic_ = policy_.critic();
  }
  switch (review_.start(learning)) {
    case SpanReview::Verdict::kSnapshot:
      span_actor_ = policy_.actor();
      span_critic_ = policy_.critic();
      if (review_.restarts()) {
        policy_.actor() = anchor_actor_;
        policy_.critic() = anchor_critic_;
      }
      break;
    case SpanReview::Verdict::kUndo:
      policy_.actor() = span_actor_;
      policy_.critic() = span_critic_;
      break;
    case SpanReview::Verdict::kNone:
    case SpanReview::Verdict::kKeep:
      break;
  }
  learning_ = learning;
  return_ = 0.0;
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
    return_ += reward;
    if (msg::episode_over(status)) {
      review_.finish(learning_, return_);
      return 0.0;
    }
  }
  now_ = next;
  greedy_ = policy_.action(firing_[now_]);
  double u = greedy_;
  if (learning_ && sigma_ > 0.0) u += sigma_ * (*noise_)(rng_);
  executed_ = std::clamp(u, action_min_, action_max_);
  return executed_;
}

void LlpAgent::reset_weights(const Eigen::VectorXd& actor, const Eigen::VectorXd& critic) {
  policy_.actor() = actor;
  policy_.critic() = critic;
  review_.forget();
  if (review_.restarts()) {
    anchor_actor_ = actor;
    anchor_critic_ = critic;
  }
}

void LlpAgent::save_state(facl::StateWriter& out) const {
  policy_.save_weights(out);
  out.put_rng(rng_);
  review_.save_state(out);
  if (review_.pending()) {
    out.put_vector(span_actor_);
    out.put_vector(span_critic_);
  }
  if (review_.restarts()) {
    out.put<std::uint8_t>(anchor_actor_.size() ? 1 : 0);
    if (anchor_actor_.size()) {
      out.put_vector(anchor_actor_);
      out.put_vector(anchor_critic_);
    }
  }
}

void LlpAgent::load_state(facl::StateReader& in) {
  policy_.load_weights(in);
  in.get_rng(rng_);
  review_.load_state(in);
  if (review_.pending()) {
    span_actor_ = in.get_vector(policy_.actor().size());
    span_critic_ = in.get_vector(policy_.critic().size());
  }
  if (review_.restarts()) {
    anchor_actor_.resize(0);
    anchor_critic_.resize(0);
    if (in.get<std::uint8_t>() != 0) {
      anchor_actor_ = in.get_vector(policy_.actor().size());
      anchor_critic_ = in.get_vector(policy_.critic().size());
    }
  }
}

}  // namespace tdswitch::controllers
