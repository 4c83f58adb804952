#pragma once
// The lower-level policy (LLP) of one agent: a FACL actor-critic over the agent's observation,
// plus the TD statistics of the current episode (docs/design.md 1 and 4).
//
// While learning, the executed action is u' = clip(u + N(0, sigma), u_min, u_max) and both the
// actor (4) and critic (8) are updated with it; with learning off the action is the greedy clip(u),
// nothing is updated, and the TD is still computed with the frozen critic and recorded.
#include <array>
#include <random>
#include <span>

#include "controllers/span_review.hpp"
#include "facl/actor_critic.hpp"
#include "facl/checkpoint.hpp"
#include "facl/normal.hpp"
#include "facl/random.hpp"
#include "facl/td_stats.hpp"
#include "messages/driver_messages.hpp"

namespace tdswitch::controllers {

struct LlpParams {
  facl::ActorCriticParams learning;  // alpha, beta, gamma; the weight clip is set to the action range
  double sigma = 0.9;  // exploration noise
  double action_min = -1.0;
  double action_max = 1.0;
  SpanReviewParams review;  // undo a learning span that lowered the greedy return (off by default)
};

class LlpAgent final {
 public:
  LlpAgent(facl::RuleBase rules, const LlpParams& params, facl::Rng rng);

  // Before each episode; with the span review on, this is where a failed span is undone.
  void start_episode(bool learning);
  // One step of the control loop: `observation` was reached with `reward` (ignored when `status`
  // is kFirst). Computes the TD of that transition, learns if on, and returns the next action
  // (0 once the episode is over). Hot path: no allocation.
  double observe(std::span<const double> observation, double reward, msg::StepStatus status);
  facl::TdSummary td_summary() const { return td_.summary(); }
  double last_td() const { return last_td_; }
  bool learning() const { return learning_; }
  double action_min() const { return action_min_; }  // the actor's weights stay within [min, max]
  double action_max() const { return action_max_; }
  const SpanReview& review() const { return review_; }

  // Weights from outside (switch training's reset to the pretrained LLP): the span review starts over.
  void reset_weights(const Eigen::VectorXd& actor, const Eigen::VectorXd& critic);

  facl::ActorCritic& policy() { return policy_; }
  const facl::ActorCritic& policy() const { return policy_; }

  // Between episodes: the actor, the critic, the exploration stream and the span review (with the
  // weights it may restore) are all that carries over (the TD statistics and the firing buffers
  // restart with every episode).
  void save_state(facl::StateWriter& out) const;
  void load_state(facl::StateReader& in);

 private:
  facl::ActorCritic policy_;
  double sigma_;
  double action_min_;
  double action_max_;
  facl::Rng rng_;
  const facl::ZigguratNormal* noise_ = &facl::standard_normal();
  bool learning_ = false;
  std::array<facl::Firing, 2> firing_;
  int now_ = 0;  // firing_[now_] is the state the last action was taken in
  double greedy_ = 0.0;  // u at that state
  double executed_ = 0.0;  // u' at that state
  double last_td_ = 0.0;
  facl::TdStats td_;
  double return_ = 0.0;  // of the episode in play
  struct Weights {
    Eigen::VectorXd actor, critic;
  };
  Weights weights() const { return {policy_.actor(), policy_.critic()}; }
  void use(const Weights& w);
  void put(facl::StateWriter& out, const Weights& w) const;
  Weights get(facl::StateReader& in) const;
  SpanReview review_;
  Weights span_start_;  // the weights when the span under review began
  Weights anchor_;  // review.fallback: those of the first episode (or of the last reset)
};

}  // namespace tdswitch::controllers
