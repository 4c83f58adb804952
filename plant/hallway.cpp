#include "plant/hallway.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tdswitch::plant {

HallwayGame::HallwayGame(HallwayParams params) : params_(params) {
  if (!(params_.start_max < params_.length))
    throw std::invalid_argument("hallway: start_max must be below the hallway length");
}

std::vector<ParameterRange> HallwayGame::environment_ranges() const {
  return {{"mass", 0.1, 3.0}, {"friction", 0.01, 0.5}};
}

void HallwayGame::reset(const Environment& env, facl::Rng& rng, std::span<double> observations) {
  mass_ = env.get("mass");
  friction_ = env.get("friction");
  std::uniform_real_distribution<double> start(0.0, params_.start_max);
  for (int i = 0; i < kAgents; ++i) {
    x_[i] = start(rng);
    v_[i] = 0.0;
  }
  steps_ = 0;
  observe(observations);
}

void HallwayGame::set_state(std::array<double, kAgents> x, std::array<double, kAgents> v, double mass,
                            double friction) {
  x_ = x;
  v_ = v;
  mass_ = mass;
  friction_ = friction;
  steps_ = 0;
}

void HallwayGame::observe(std::span<double> o) const {
  for (int i = 0; i < kAgents; ++i) {
    const int j = 1 - i;
    double* oi = o.data() + i * kObservationSize;
    oi[0] = params_.length - x_[i];
    oi[1] = v_[i];
    oi[2] = x_[j] - x_[i];
    oi[3] = v_[j];
  }
}

StepResult HallwayGame::step(std::span<const double> actions, std::span<double> observations,
                             std::span<double> rewards) {
  const double dt = params_.dt;
  const double gap_before = x_[1] - x_[0];
  std::array<double, kAgents> goal_before{};
  for (int i = 0; i < kAgents; ++i) {
    goal_before[i] = params_.length - x_[i];
    const double force = std::clamp(actions[i], -params_.force_max, params_.force_max);
    v_[i] += dt * (force - friction_ * v_[i]) / mass_;
    x_[i] += dt * v_[i];
    if (x_[i] < 0.0) {
      x_[i] = 0.0;
      if (v_[i] < 0.0) v_[i] = 0.0;
    }
  }
  ++steps_;
  // The partner term of (10) uses D_ij(t), the same for both agents up to sign, which the square drops.
  const double together = 0.01 * (1.0 - params_.w) * std::exp(-(gap_before / 0.1) * (gap_before / 0.1));
  for (int i = 0; i < kAgents; ++i)
    rewards[i] = params_.w * (goal_before[i] - (params_.length - x_[i])) + together;

  StepResult result;
  const bool reached = x_[0] >= params_.length || x_[1] >= params_.length;
  if (reached) {
    result.terminal = true;
    const double near = params_.length - params_.tolerance;
    if (x_[0] >= near && x_[1] >= near) {
      result.outcome = Outcome::kSuccess;
      for (int i = 0; i < kAgents; ++i) rewards[i] += params_.reward_success;
    } else {
      result.outcome = Outcome::kAlone;
      for (int i = 0; i < kAgents; ++i)
        if (x_[i] >= params_.length) rewards[i] += params_.reward_alone;
    }
  } else if (steps_ >= params_.max_steps) {
    result.outcome = Outcome::kTimeout;
  }
  observe(observations);
  return result;
}

}  // namespace tdswitch::plant
