#pragma once
// Competitive game: guarding a territory (paper III-C, docs/design.md 3).
//
// Two car-like agents, the invader (agent 0) and the defender (agent 1), on the square field
// [0, field_size]^2, and a fixed circular target (the territory) of centre g. Each agent steers with
// phi (its action, clipped to [-steer_max, steer_max]; positive turns left) at its own speed v and
// axle distance L (environment parameters). Kinematics (11), integrated by explicit Euler:
//   x  += dt v cos(th);   y += dt v sin(th);   th += dt v tan(phi) / L   (all on the old th),
// then the position is clamped to the field (the heading is kept: no bounce) and th is wrapped to
// [-pi, pi).
// Observation of agent i against its opponent j (4), (14),(15):
//   (alpha_i, d_iG, beta_i, d_ij), alpha_i = wrap(atan2(g - p_i) - th_i),
//   beta_i = wrap(atan2(p_j - p_i) - th_i): bearing minus heading, positive to the left.
// Rewards over one step, divided by the fixed nominal 2 dt v_nominal (not by the speeds in force):
//   (12) invader:  W_I (d_IG(t) - d_IG(t+1)) + (1 - W_I)(d_ID(t+1) - d_ID(t))
//   (13) defender: W_D (d_DI(t) - d_DI(t+1)) + (1 - W_D)(d_DG(t) - d_DG(t+1))
// End: capture d_ID <= capture_radius (defender wins, terminal), else the invader at the target
// d_IG <= goal_radius (invader wins, terminal), else after max_steps a timeout: not terminal (the
// critic bootstraps) and counted as the defender keeping the territory. No terminal rewards.
// Start: invader, defender and target uniform in the field, pairwise at least min_separation apart
// (rejection sampling), headings uniform in [-pi, pi).
#include <array>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plant/game.hpp"

namespace tdswitch::plant {

// a wrapped to [-pi, pi): pi itself maps to -pi. NaN stays NaN.
double wrap_angle(double a);

struct TerritoryParams {
  double field_size = 10.0;  // the field is [0, field_size]^2
  double dt = 0.1;
  int max_steps = 1000;  // 100 s
  double steer_max = std::numbers::pi / 4.0;  // in (0, pi/2)
  double capture_radius = 0.5;
  double goal_radius = 0.5;
  double min_separation = 2.0;  // between any two of invader, defender, target at the start
  double w_invader = 0.5;  // W_I of (12), in [0, 1]
  double w_defender = 0.5;  // W_D of (13), in [0, 1]
  // Rewards are divided by 2 dt nominal_speed: fixed, so that a speed change shows in the TDs.
  double nominal_speed = 1.0;
};

class TerritoryGame final : public Game {
 public:
  static constexpr int kAgents = 2;
  static constexpr int kInvader = 0;
  static constexpr int kDefender = 1;
  static constexpr int kObservationSize = 4;
  // Layout of one agent's observation.
  static constexpr int kAngleToGoal = 0;
  static constexpr int kDistanceToGoal = 1;
  static constexpr int kAngleToOpponent = 2;
  static constexpr int kDistanceToOpponent = 3;

  // Throws std::invalid_argument naming the offending field.
  explicit TerritoryGame(TerritoryParams params = {});

  const std::vector<std::string>& agent_names() const override { return names_; }
  int observation_size() const override { return kObservationSize; }
  int max_steps() const override { return params_.max_steps; }
  // v_invader, v_defender in [0.6, 1.4]; l_invader, l_defender in [0.25, 1.5].
  std::vector<ParameterRange> environment_ranges() const override;
  // v = L = 1 for both agents (docs/design.md 3.6, nominal environment).
  static Environment nominal_environment();

  // Reads v_* and l_* from `env` (std::out_of_range if missing, std::invalid_argument if a speed is
  // negative or an L not positive), then draws the start from `rng`.
  void reset(const Environment& env, facl::Rng& rng, std::span<double> observations) override;
  // Hot path: no allocation.
  StepResult step(std::span<const double> actions, std::span<double> observations,
                  std::span<double> rewards) override;
  bool succeeded(int agent, Outcome outcome) const override;

  // For tests: place both agents and the target (inside the field) in `env`; restarts the step count.
  void set_state(const Eigen::Vector2d& invader, double invader_heading, const Eigen::Vector2d& defender,
                 double defender_heading, const Eigen::Vector2d& target,
                 const Environment& env = nominal_environment());
  // Writes the observations of the current state (what reset() and step() write).
  void observe(std::span<double> observations) const;
  const Eigen::Vector2d& position(int agent) const { return position_[agent]; }
  double heading(int agent) const { return heading_[agent]; }
  const Eigen::Vector2d& target() const { return target_; }
  double speed(int agent) const { return speed_[agent]; }
  double axle_distance(int agent) const { return axle_[agent]; }
  int steps() const { return steps_; }
  const TerritoryParams& params() const { return params_; }

 private:
  void read_environment(const Environment& env);

  TerritoryParams params_;
  std::vector<std::string> names_{"invader", "defender"};
  std::array<Eigen::Vector2d, kAgents> position_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<double, kAgents> heading_{};
  std::array<double, kAgents> speed_{1.0, 1.0};
  std::array<double, kAgents> axle_{1.0, 1.0};
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();
  int steps_ = 0;
};

}  // namespace tdswitch::plant
