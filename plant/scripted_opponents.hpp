#pragma once
// Scripted opponents for the territory game (docs/design.md 3.7, 6.5): fixed policies to evaluate a
// learned agent against. Each maps its own agent's 4-value observation (TerritoryGame layout:
// angle to the goal, distance to the goal, angle to the opponent, distance to the opponent) to a
// steering angle. Angles are positive to the left and positive steering turns left, so a positive
// gain steers toward the aimed point:
//   pure pursuit defender:    phi = clip(k * beta_D,  -steer_max, steer_max)   (toward the invader)
//   straight-to-goal invader: phi = clip(k * alpha_I, -steer_max, steer_max)   (toward the target)
// Pure functions: no state, no randomness, no allocation. A NaN angle gives a NaN action.
#include <numbers>
#include <span>

namespace tdswitch::plant {

inline constexpr double kScriptedGain = 1.0;
inline constexpr double kScriptedSteerMax = std::numbers::pi / 4.0;  // TerritoryParams' default

// `observation` is one agent's 4 values (the defender's own slice, not the whole vector).
double pure_pursuit_defender(std::span<const double> observation, double gain = kScriptedGain,
                             double steer_max = kScriptedSteerMax);
double straight_to_goal_invader(std::span<const double> observation, double gain = kScriptedGain,
                                double steer_max = kScriptedSteerMax);

}  // namespace tdswitch::plant
