// Scripted territory opponents: the steering law phi = clip(k * angle) on hand observations (sign,
// gain, clipping), and closed loops in the territory game.
#include "plant/scripted_opponents.hpp"

#include <cmath>
#include <numbers>
#include <span>

#include <gtest/gtest.h>

#include "plant/territory.hpp"

namespace tdswitch::plant {
namespace {

using Eigen::Vector2d;

constexpr double kPi = std::numbers::pi;
constexpr int kObs = TerritoryGame::kObservationSize;

// Observation layout: (angle to goal, distance to goal, angle to opponent, distance to opponent).
TEST(ScriptedOpponents, SteerTowardTheirAimWithTheRightSign) {
  const double obs[kObs] = {0.3, 5.0, -0.2, 3.0};
  // The invader aims at the goal (+0.3: to the left, steer left), the defender at the opponent (-0.2).
  EXPECT_EQ(straight_to_goal_invader(obs), 0.3);
  EXPECT_EQ(pure_pursuit_defender(obs), -0.2);
  const double mirrored[kObs] = {-0.3, 5.0, 0.2, 3.0};
  EXPECT_EQ(straight_to_goal_invader(mirrored), -0.3);
  EXPECT_EQ(pure_pursuit_defender(mirrored), 0.2);
  // Straight ahead: no steering. Distances play no part.
  const double ahead[kObs] = {0.0, 1.0, 0.0, 9.0};
  EXPECT_EQ(straight_to_goal_invader(ahead), 0.0);
  EXPECT_EQ(pure_pursuit_defender(ahead), 0.0);
}

TEST(ScriptedOpponents, GainScalesAndSteerMaxClips) {
  const double obs[kObs] = {0.3, 5.0, -0.2, 3.0};
  EXPECT_DOUBLE_EQ(straight_to_goal_invader(obs, 2.0), 0.6);   // 2 * 0.3 < pi/4
  EXPECT_DOUBLE_EQ(pure_pursuit_defender(obs, 2.0), -0.4);     // 2 * -0.2
  EXPECT_DOUBLE_EQ(straight_to_goal_invader(obs, 0.5), 0.15);  // 0.5 * 0.3
  EXPECT_EQ(straight_to_goal_invader(obs, 3.0), kPi / 4.0);    // 0.9 > pi/4 = 0.785
  EXPECT_EQ(pure_pursuit_defender(obs, 5.0), -kPi / 4.0);      // -1.0 < -pi/4
  // Behind: |angle| up to pi, always clipped at k = 1.
  const double behind[kObs] = {-kPi, 5.0, 3.0, 3.0};
  EXPECT_EQ(straight_to_goal_invader(behind), -kPi / 4.0);
  EXPECT_EQ(pure_pursuit_defender(behind), kPi / 4.0);
  // A different steering limit.
  EXPECT_EQ(straight_to_goal_invader(obs, 1.0, 0.1), 0.1);
  EXPECT_EQ(pure_pursuit_defender(obs, 1.0, 0.1), -0.1);
}

// Plays to the end with the given per-agent controllers; returns the outcome, and the steps taken.
template <class Invader, class Defender>
StepResult play(TerritoryGame& game, Invader invader, Defender defender, int& steps) {
  double obs[2 * kObs], rewards[2], actions[2];
  game.observe(obs);
  const std::span<const double> all(obs);
  for (steps = 1; steps <= game.max_steps(); ++steps) {
    actions[TerritoryGame::kInvader] = invader(all.subspan(0, kObs));
    actions[TerritoryGame::kDefender] = defender(all.subspan(kObs, kObs));
    const StepResult r = game.step(actions, obs, rewards);
    if (r.over()) return r;
  }
  ADD_FAILURE() << "the game did not end within max_steps";
  return {};
}

auto to_goal = [](std::span<const double> o) { return straight_to_goal_invader(o); };
auto pursue = [](std::span<const double> o) { return pure_pursuit_defender(o); };
auto straight = [](std::span<const double>) { return 0.0; };

TEST(ScriptedOpponents, StraightToGoalInvaderReachesAFarTarget) {
  const Environment env({{"v_invader", 1.0}, {"v_defender", 0.6}, {"l_invader", 1.0}, {"l_defender", 1.0}});
  struct Start {
    Vector2d invader;
    double heading;
    Vector2d target;
  };
  // Target ahead-left, and one behind (the invader must turn around, radius L / tan(pi/4) = 1).
  for (const Start& s : {Start{{1.0, 1.0}, 0.0, {8.0, 5.0}}, Start{{5.0, 5.0}, 0.0, {2.0, 6.0}},
                         Start{{8.0, 8.0}, kPi / 2.0, {3.0, 2.0}}}) {
    TerritoryGame game;
    // The defender drives straight (action 0) at 0.6 into the corner (10, 0) and stays there, far from
    // every path.
    game.set_state(s.invader, s.heading, {9.5, 0.5}, -kPi / 4.0, s.target, env);
    int steps = 0;
    const StepResult r = play(game, to_goal, straight, steps);
    EXPECT_EQ(r.outcome, Outcome::kInvaderWin) << "target (" << s.target.x() << ", " << s.target.y() << ")";
    EXPECT_TRUE(r.terminal);
    EXPECT_LE((game.position(TerritoryGame::kInvader) - s.target).norm(), 0.5);
    // Hardly longer than the straight distance (at most 9.2 m here, 92 steps) plus a turn.
    EXPECT_LT(steps, 150);
  }
}

TEST(ScriptedOpponents, PurePursuitCatchesASlowerInvader) {
  const Environment env({{"v_invader", 0.6}, {"v_defender", 1.4}, {"l_invader", 1.0}, {"l_defender", 1.0}});
  // The invader drives straight west at 0.6, away from the target (9, 1), and sticks to the wall at x = 0.
  TerritoryGame game;
  game.set_state({6.0, 8.0}, kPi, {2.0, 2.0}, 0.0, {9.0, 1.0}, env);
  int steps = 0;
  const StepResult r = play(game, straight, pursue, steps);
  EXPECT_EQ(r.outcome, Outcome::kDefenderWin);
  EXPECT_LT(steps, 200);
  // Without steering the same defender drives east into the wall at (10, 2) and never catches it.
  TerritoryGame blind;
  blind.set_state({6.0, 8.0}, kPi, {2.0, 2.0}, 0.0, {9.0, 1.0}, env);
  EXPECT_EQ(play(blind, straight, straight, steps).outcome, Outcome::kTimeout);
}

}  // namespace
}  // namespace tdswitch::plant
