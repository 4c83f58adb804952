#include "controllers/llp_agent.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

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

void LlpAgent::use(const Weights& w) {
  policy_.actor() = w.actor;
  policy_.critic() = w.critic;
}

void LlpAgent::put(facl::StateWriter& out, const Weights& w) const {
  out.put_vector(w.actor);
  out.put_vector(w.critic);
}

LlpAgent::Weights LlpAgent::get(facl::StateReader& in) const {
  Weights w;
  w.actor = in.get_vector(policy_.actor().size());
  w.critic = in.get_vector(policy_.critic().size());
  return w;
}

void LlpAgent::start_episode(bool learning) {
  if (review_.keeps_first() && anchor_.actor.size() == 0) anchor_ = weights();
  switch (review_.start(learning)) {
    case SpanReview::Verdict::kSnapshot:
      span_start_ = weights();
      break;
    case SpanReview::Verdict::kUndo:
      use(span_start_);
      break;
    case SpanReview::Verdict::kToFirst:
      use(anchor_);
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
  use({actor, critic});
  review_.forget();
  if (review_.keeps_first()) anchor_ = weights();
}

void LlpAgent::save_state(facl::StateWriter& out) const {
  policy_.save_weights(out);
  out.put_rng(rng_);
  review_.save_state(out);
  if (review_.pending()) put(out, span_start_);
  if (review_.keeps_first()) {
    out.put<std::uint8_t>(anchor_.actor.size() ? 1 : 0);
    if (anchor_.actor.size()) put(out, anchor_);
  }
}

void LlpAgent::load_state(facl::StateReader& in) {
  policy_.load_weights(in);
  in.get_rng(rng_);
  review_.load_state(in);
  if (review_.pending()) span_start_ = get(in);
  if (review_.keeps_first()) anchor_ = in.get<std::uint8_t>() != 0 ? get(in) : Weights{};
}

}  // namespace tdswitch::controllers
