#include "plant/scripted_opponents.hpp"

#include <algorithm>
#include <cassert>

#include "plant/territory.hpp"

namespace tdswitch::plant {
namespace {

double steer_toward(double angle, double gain, double steer_max) {
  assert(steer_max > 0.0);
  return std::clamp(gain * angle, -steer_max, steer_max);
}

}  // namespace

double pure_pursuit_defender(std::span<const double> observation, double gain, double steer_max) {
  assert(observation.size() == TerritoryGame::kObservationSize);
  return steer_toward(observation[TerritoryGame::kAngleToOpponent], gain, steer_max);
}

double straight_to_goal_invader(std::span<const double> observation, double gain, double steer_max) {
  assert(observation.size() == TerritoryGame::kObservationSize);
  return steer_toward(observation[TerritoryGame::kAngleToGoal], gain, steer_max);
}

}  // namespace tdswitch::plant
