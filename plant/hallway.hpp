#pragma once
// Cooperative game: the continuous hallway (paper III-B, docs/design.md 2).
//
// Two agents on x in [0, length], each pushed by its own force F (the action, clipped to
// [-force_max, force_max]) through m x'' + b x' = F (9), integrated semi-implicitly:
//   v += dt (F - b v) / m;   x += dt v;   at the wall x = 0: x = 0 and an inward v is zeroed.
// Observation of agent i (4): (D_ig = length - x_i, v_i, D_ij = x_j - x_i, v_j).
// Reward (10): w (D_ig(t) - D_ig(t+1)) + 0.01 (1 - w) exp(-(D_ij(t)/0.1)^2).
// The episode ends in the first step in which an agent reaches x >= length (terminal), or after
// max_steps (timeout, not terminal: the critic bootstraps). Success: every agent within the
// tolerance of the end; then both get reward_success, otherwise each agent at the end alone gets
// reward_alone.
#include <array>

#include "plant/game.hpp"

namespace tdswitch::plant {

struct HallwayParams {
  double length = 15.0;
  double dt = 0.01;
  int max_steps = 3000;
  double force_max = 2.0;
  double start_max = 5.0;  // x_i ~ U[0, start_max], v_i = 0
  double tolerance = 0.25;
  double w = 0.98;
  double reward_success = 15.0;
  double reward_alone = 3.0;
};

class HallwayGame final : public Game {
 public:
  static constexpr int kAgents = 2;
  static constexpr int kObservationSize = 4;

  explicit HallwayGame(HallwayParams params = {});

  const std::vector<std::string>& agent_names() const override { return names_; }
  int observation_size() const override { return kObservationSize; }
  int max_steps() const override { return params_.max_steps; }
  std::vector<ParameterRange> environment_ranges() const override;

  void reset(const Environment& env, facl::Rng& rng, std::span<double> observations) override;
  StepResult step(std::span<const double> actions, std::span<double> observations,
                  std::span<double> rewards) override;
  bool succeeded(int, Outcome outcome) const override { return outcome == Outcome::kSuccess; }

  // For tests: place the agents directly.
  void set_state(std::array<double, kAgents> x, std::array<double, kAgents> v, double mass, double friction);
  double position(int i) const { return x_[i]; }
  double velocity(int i) const { return v_[i]; }

 private:
  void observe(std::span<double> observations) const;

  HallwayParams params_;
  std::vector<std::string> names_{"diana", "sharon"};
  double mass_ = 1.0;
  double friction_ = 0.1;
  int steps_ = 0;
  std::array<double, kAgents> x_{};
  std::array<double, kAgents> v_{};
};

}  // namespace tdswitch::plant
