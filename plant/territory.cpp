#include "plant/territory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace tdswitch::plant {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void bad_param(const char* field, double value, const char* range) {
  std::ostringstream msg;
  msg << "territory: " << field << " = " << value << " is out of range, must be " << range;
  throw std::invalid_argument(msg.str());
}

void validate(const TerritoryParams& p) {
  // Written as !(ok) so that NaN is refused too.
  if (!(p.field_size > 0.0 && std::isfinite(p.field_size))) bad_param("field_size", p.field_size, "> 0");
  if (!(p.dt > 0.0 && std::isfinite(p.dt))) bad_param("dt", p.dt, "> 0");
  if (!(p.max_steps >= 1)) bad_param("max_steps", p.max_steps, ">= 1");
  if (!(p.steer_max > 0.0 && p.steer_max < kPi / 2.0)) bad_param("steer_max", p.steer_max, "in (0, pi/2)");
  if (!(p.capture_radius > 0.0)) bad_param("capture_radius", p.capture_radius, "> 0");
  if (!(p.goal_radius > 0.0)) bad_param("goal_radius", p.goal_radius, "> 0");
  // Beyond half the field, rejection sampling of three separated points gets slow, then impossible.
  if (!(p.min_separation >= 0.0 && p.min_separation <= p.field_size / 2.0))
    bad_param("min_separation", p.min_separation, "in [0, field_size / 2]");
  if (!(p.w_invader >= 0.0 && p.w_invader <= 1.0)) bad_param("w_invader", p.w_invader, "in [0, 1]");
  if (!(p.w_defender >= 0.0 && p.w_defender <= 1.0)) bad_param("w_defender", p.w_defender, "in [0, 1]");
  if (!(p.nominal_speed > 0.0 && std::isfinite(p.nominal_speed)))
    bad_param("nominal_speed", p.nominal_speed, "> 0");
}

// Bearing of `to` seen from `from`, minus `heading`: positive when `to` is to the left.
double relative_angle(const Eigen::Vector2d& from, double heading, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return wrap_angle(std::atan2(d.y(), d.x()) - heading);
}

}  // namespace

double wrap_angle(double a) {
  // remainder() is exact for the double 2 pi and lands in [-pi, pi]; only +pi needs moving. A
  // floor-based formula can round nextbelow(pi) to just below -pi.
  double r = std::remainder(a, 2.0 * kPi);
  if (r >= kPi) r -= 2.0 * kPi;
  return r;
}

TerritoryGame::TerritoryGame(TerritoryParams params) : params_(params) { validate(params_); }

std::vector<ParameterRange> TerritoryGame::environment_ranges() const {
  return {{"v_invader", 0.6, 1.4}, {"v_defender", 0.6, 1.4}, {"l_invader", 0.25, 1.5}, {"l_defender", 0.25, 1.5}};
}

Environment TerritoryGame::nominal_environment() {
  return Environment({{"v_invader", 1.0}, {"v_defender", 1.0}, {"l_invader", 1.0}, {"l_defender", 1.0}});
}

void TerritoryGame::read_environment(const Environment& env) {
  static constexpr const char* kSpeed[kAgents] = {"v_invader", "v_defender"};
  static constexpr const char* kAxle[kAgents] = {"l_invader", "l_defender"};
  for (int i = 0; i < kAgents; ++i) {
    const double v = env.get(kSpeed[i]);
    const double l = env.get(kAxle[i]);
    if (!(v >= 0.0 && std::isfinite(v))) bad_param(kSpeed[i], v, ">= 0");
    if (!(l > 0.0 && std::isfinite(l))) bad_param(kAxle[i], l, "> 0");
    speed_[i] = v;
    axle_[i] = l;
  }
}

void TerritoryGame::reset(const Environment& env, facl::Rng& rng, std::span<double> observations) {
  read_environment(env);
  // Draw order (part of the determinism contract): invader x, y, defender x, y, target x, y, redrawn
  // together until pairwise separated; then the invader's and the defender's headings.
  std::uniform_real_distribution<double> coordinate(0.0, params_.field_size);
  const double sep2 = params_.min_separation * params_.min_separation;
  for (;;) {
    for (auto& p : position_) p = Eigen::Vector2d(coordinate(rng), coordinate(rng));
    target_ = Eigen::Vector2d(coordinate(rng), coordinate(rng));
    if ((position_[kInvader] - position_[kDefender]).squaredNorm() >= sep2 &&
        (position_[kInvader] - target_).squaredNorm() >= sep2 &&
        (position_[kDefender] - target_).squaredNorm() >= sep2)
      break;
  }
  std::uniform_real_distribution<double> direction(-kPi, kPi);
  // wrap_angle: the distribution may round up to its upper bound.
  for (double& th : heading_) th = wrap_angle(direction(rng));
  steps_ = 0;
  observe(observations);
}

void TerritoryGame::set_state(const Eigen::Vector2d& invader, double invader_heading,
                              const Eigen::Vector2d& defender, double defender_heading,
                              const Eigen::Vector2d& target, const Environment& env) {
  const double f = params_.field_size;
  for (const Eigen::Vector2d* p : {&invader, &defender, &target})
    if (!(p->x() >= 0.0 && p->x() <= f && p->y() >= 0.0 && p->y() <= f))
      throw std::invalid_argument("territory: set_state position outside the field");
  read_environment(env);
  position_ = {invader, defender};
  heading_ = {wrap_angle(invader_heading), wrap_angle(defender_heading)};
  target_ = target;
  steps_ = 0;
}

void TerritoryGame::observe(std::span<double> o) const {
  for (int i = 0; i < kAgents; ++i) {
    const int j = 1 - i;
    double* oi = o.data() + i * kObservationSize;
    oi[kAngleToGoal] = relative_angle(position_[i], heading_[i], target_);
    oi[kDistanceToGoal] = (target_ - position_[i]).norm();
    oi[kAngleToOpponent] = relative_angle(position_[i], heading_[i], position_[j]);
    oi[kDistanceToOpponent] = (position_[j] - position_[i]).norm();
  }
}

StepResult TerritoryGame::step(std::span<const double> actions, std::span<double> observations,
                               std::span<double> rewards) {
  const double dt = params_.dt;
  const double f = params_.field_size;
  const double d_id_before = (position_[kInvader] - position_[kDefender]).norm();
  const double d_ig_before = (position_[kInvader] - target_).norm();
  const double d_dg_before = (position_[kDefender] - target_).norm();
  for (int i = 0; i < kAgents; ++i) {
    const double phi = std::clamp(actions[i], -params_.steer_max, params_.steer_max);
    const double th = heading_[i];
    const double v = speed_[i];
    Eigen::Vector2d& p = position_[i];
    p += dt * v * Eigen::Vector2d(std::cos(th), std::sin(th));
    p = p.cwiseMax(0.0).cwiseMin(f);
    heading_[i] = wrap_angle(th + dt * v * std::tan(phi) / axle_[i]);
  }
  ++steps_;
  const double d_id = (position_[kInvader] - position_[kDefender]).norm();
  const double d_ig = (position_[kInvader] - target_).norm();
  const double d_dg = (position_[kDefender] - target_).norm();

  const double scale = 1.0 / (2.0 * dt * params_.nominal_speed);
  const double wi = params_.w_invader;
  const double wd = params_.w_defender;
  rewards[kInvader] = scale * (wi * (d_ig_before - d_ig) + (1.0 - wi) * (d_id - d_id_before));  // (12)
  rewards[kDefender] = scale * (wd * (d_id_before - d_id) + (1.0 - wd) * (d_dg_before - d_dg));  // (13)

  StepResult result;
  if (d_id <= params_.capture_radius) {  // checked first: a capture beats reaching the target
    result.outcome = Outcome::kDefenderWin;
    result.terminal = true;
  } else if (d_ig <= params_.goal_radius) {
    result.outcome = Outcome::kInvaderWin;
    result.terminal = true;
  } else if (steps_ >= params_.max_steps) {
    result.outcome = Outcome::kTimeout;
  }
  observe(observations);
  return result;
}

bool TerritoryGame::succeeded(int agent, Outcome outcome) const {
  if (agent == kInvader) return outcome == Outcome::kInvaderWin;
  return outcome == Outcome::kDefenderWin || outcome == Outcome::kTimeout;
}

}  // namespace tdswitch::plant
