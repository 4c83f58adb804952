// Guarding a territory (docs/design.md 3): kinematics (11) against the closed form (straight line,
// circle, first order in dt), angle wrapping, rewards (12),(13) with the 2 dt normaliser, the end of
// an episode (capture, goal, both, timeout), the field's edges, the start distribution, the
// environment and the validation of the parameters.
#include "plant/territory.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

// Counts heap allocations, to check that step() allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC cannot see that these replacements pair malloc with free and warns at the inlined delete.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tdswitch::plant {
namespace {

using Eigen::Vector2d;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr int kObs = TerritoryGame::kObservationSize;
constexpr int kI = TerritoryGame::kInvader;
constexpr int kD = TerritoryGame::kDefender;

Environment env_of(double v_i, double v_d, double l_i, double l_d) {
  return Environment({{"v_invader", v_i}, {"v_defender", v_d}, {"l_invader", l_i}, {"l_defender", l_d}});
}

// ---- wrap_angle ---------------------------------------------------------------------------------

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(1.0), 1.0);
  EXPECT_EQ(wrap_angle(-1.0), -1.0);
  EXPECT_EQ(wrap_angle(kPi), -kPi);   // [-pi, pi): pi itself goes to -pi
  EXPECT_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(7.0), 0.7168146928204138, 1e-15);      // 7 - 2 pi
  EXPECT_NEAR(wrap_angle(100.0), -0.5309649148733797, 1e-13);  // 100 - 16 (2 pi)
  EXPECT_NEAR(wrap_angle(2.0 * kPi + 0.25), 0.25, 1e-15);
  // Just below pi stays just below pi; just above -pi stays; never outside [-pi, pi).
  const double below_pi = std::nextafter(kPi, 0.0);
  EXPECT_EQ(wrap_angle(below_pi), below_pi);
  for (double a = -20.0; a < 20.0; a += 0.001) {
    const double w = wrap_angle(a);
    ASSERT_GE(w, -kPi) << a;
    ASSERT_LT(w, kPi) << a;
    ASSERT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-12) << a;
  }
  EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
}

// ---- kinematics (11) ----------------------------------------------------------------------------

TEST(Territory, StraightLineForZeroSteering) {
  TerritoryGame game;
  // invader heading atan2(0.6, 0.8): (cos, sin) = (0.8, 0.6); v_I = 1.2. Defender due south, v_D = 0.6.
  const double th_i = std::atan2(0.6, 0.8);
  game.set_state({2.0, 3.0}, th_i, {7.0, 8.0}, -kPi / 2.0, {9.0, 1.0}, env_of(1.2, 0.6, 1.0, 1.0));
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  for (int n = 1; n <= 20; ++n) {
    const StepResult r = game.step(none, obs, rewards);
    ASSERT_FALSE(r.over()) << "step " << n;
    // Closed form: p(n) = p0 + n dt v (cos th, sin th); Euler is exact on a line.
    EXPECT_NEAR(game.position(kI).x(), 2.0 + n * 0.12 * 0.8, 1e-12) << n;
    EXPECT_NEAR(game.position(kI).y(), 3.0 + n * 0.12 * 0.6, 1e-12) << n;
    EXPECT_NEAR(game.position(kD).x(), 7.0, 1e-12) << n;
    EXPECT_NEAR(game.position(kD).y(), 8.0 - n * 0.06, 1e-12) << n;
    EXPECT_EQ(game.heading(kI), th_i);
    EXPECT_EQ(game.heading(kD), -kPi / 2.0);
  }
  // After 20 steps (2 s): invader 2.4 m along (0.8, 0.6) = (3.92, 4.44); defender 1.2 m south = (7, 6.8).
  EXPECT_NEAR(game.position(kI).x(), 3.92, 1e-12);
  EXPECT_NEAR(game.position(kI).y(), 4.44, 1e-12);
  EXPECT_NEAR(game.position(kD).y(), 6.8, 1e-12);
  EXPECT_EQ(game.steps(), 20);
}

// Constant steering phi: a circle of radius R = L / tan(phi), turning rate w = v tan(phi) / L. Left
// turn (phi > 0) from p0, heading th0: centre c = p0 + R (-sin th0, cos th0), p(t) = c + R (sin th,
// -cos th), th = th0 + w t. Right turn: c = p0 + R (sin th0, -cos th0), p = c + R (-sin th, cos th).
struct Circle {
  Vector2d centre;
  double radius;
  double rate;  // signed d th / dt
};

Circle circle_of(const Vector2d& p0, double th0, double v, double phi, double l) {
  const double r = l / std::tan(std::abs(phi));
  const double s = phi > 0.0 ? 1.0 : -1.0;
  return {p0 + s * r * Vector2d(-std::sin(th0), std::cos(th0)), r, s * v * std::tan(std::abs(phi)) / l};
}

Vector2d on_circle(const Circle& c, double th) {
  const double s = c.rate > 0.0 ? 1.0 : -1.0;
  return c.centre + s * c.radius * Vector2d(std::sin(th), -std::cos(th));
}

struct CircleRun {
  Vector2d invader, defender;
  double invader_heading, defender_heading;
};

// Invader: v = 1, L = 1, phi = +pi/8 from (5, 2.5) heading 0. Defender: v = 1, L = 0.5, phi = -pi/8
// from (8.5, 9.5) heading 0. Target at (1, 9), away from both circles. Runs for 10 s.
CircleRun run_circles(double dt) {
  TerritoryParams params;
  params.dt = dt;
  TerritoryGame game(params);
  game.set_state({5.0, 2.5}, 0.0, {8.5, 9.5}, 0.0, {1.0, 9.0}, env_of(1.0, 1.0, 1.0, 0.5));
  const int steps = static_cast<int>(std::lround(10.0 / dt));
  double obs[2 * kObs], rewards[2];
  const double phi[] = {kPi / 8.0, -kPi / 8.0};
  for (int n = 0; n < steps; ++n) {
    const StepResult r = game.step(phi, obs, rewards);
    EXPECT_FALSE(r.over()) << "the circles must not meet each other or the target (step " << n << ")";
    for (int i = 0; i < 2; ++i) {  // the edges would spoil the comparison
      EXPECT_GT(game.position(i).minCoeff(), 0.0);
      EXPECT_LT(game.position(i).maxCoeff(), 10.0);
    }
  }
  return {game.position(kI), game.position(kD), game.heading(kI), game.heading(kD)};
}

TEST(Territory, ClosedFormCircleSpotCheck) {
  // R_I = 1 / tan(pi/8) = 1 + sqrt 2 = 2.414213562373095, w_I = sqrt 2 - 1 = 0.41421356237309503 rad/s
  const Circle ci = circle_of({5.0, 2.5}, 0.0, 1.0, kPi / 8.0, 1.0);
  EXPECT_NEAR(ci.radius, 2.414213562373095, 1e-14);
  EXPECT_NEAR(ci.rate, 0.41421356237309503, 1e-15);
  EXPECT_NEAR(ci.centre.x(), 5.0, 1e-15);
  EXPECT_NEAR(ci.centre.y(), 4.914213562373095, 1e-14);  // 2.5 + R
  // At 10 s: th = 4.1421356237309505, p = c + R (sin th, -cos th) = (2.9678013825757605, 6.21751548598297)
  const Vector2d pi10 = on_circle(ci, 10.0 * ci.rate);
  EXPECT_NEAR(pi10.x(), 2.9678013825757605, 1e-13);
  EXPECT_NEAR(pi10.y(), 6.21751548598297, 1e-13);
  // R_D = 0.5 / tan(pi/8) = 1.2071067811865475, w_D = -0.8284271247461901 rad/s, centre (8.5, 9.5 - R_D)
  const Circle cd = circle_of({8.5, 9.5}, 0.0, 1.0, -kPi / 8.0, 0.5);
  EXPECT_NEAR(cd.radius, 1.2071067811865475, 1e-14);
  EXPECT_NEAR(cd.rate, -0.8284271247461901, 1e-15);
  EXPECT_NEAR(cd.centre.y(), 8.292893218813452, 1e-14);
  // At 10 s: th = -8.2842712474619, p = c + R (-sin th, cos th) = (9.597072938585798, 7.789367898090384)
  const Vector2d pd10 = on_circle(cd, 10.0 * cd.rate);
  EXPECT_NEAR(pd10.x(), 9.597072938585798, 1e-13);
  EXPECT_NEAR(pd10.y(), 7.789367898090384, 1e-13);
}

TEST(Territory, ConstantSteeringFollowsTheCircleAtFirstOrder) {
  const Circle ci = circle_of({5.0, 2.5}, 0.0, 1.0, kPi / 8.0, 1.0);
  const Circle cd = circle_of({8.5, 9.5}, 0.0, 1.0, -kPi / 8.0, 0.5);
  const CircleRun coarse = run_circles(0.1);
  const CircleRun fine = run_circles(0.05);
  // The heading integrates a constant rate, so Euler is exact up to rounding: swept angles 10 w.
  // Invader: 4.1421356237309505 - 2 pi = -2.141049683448636; defender: -8.2842712474619 + 2 pi =
  // -2.001085940282314.
  for (const CircleRun* run : {&coarse, &fine}) {
    EXPECT_NEAR(run->invader_heading, -2.141049683448636, 1e-11);
    EXPECT_NEAR(run->defender_heading, -2.001085940282314, 1e-11);
  }
  const Vector2d exact_i = on_circle(ci, 10.0 * ci.rate);
  const Vector2d exact_d = on_circle(cd, 10.0 * cd.rate);
  // Euler's polygon has its centre shifted by about v dt / 2 (it steers on the heading at the start
  // of each step), so the position error is at most about v dt and the distance from the exact
  // centre is R within v dt / 2. Observed at dt = 0.1: errors 0.0877 (invader), 0.0842 (defender);
  // |r - R| 0.0414, 0.0465.
  struct Check {
    const Vector2d& got;
    const Vector2d& exact;
    const Circle& circle;
    double dt;
  };
  for (const Check& c : {Check{coarse.invader, exact_i, ci, 0.1}, Check{fine.invader, exact_i, ci, 0.05},
                         Check{coarse.defender, exact_d, cd, 0.1}, Check{fine.defender, exact_d, cd, 0.05}}) {
    EXPECT_LT((c.got - c.exact).norm(), 1.0 * c.dt) << "dt " << c.dt;
    EXPECT_GT((c.got - c.exact).norm(), 0.3 * c.dt) << "dt " << c.dt << ": suspiciously exact for Euler";
    EXPECT_NEAR((c.got - c.circle.centre).norm(), c.circle.radius, 0.5 * c.dt) << "dt " << c.dt;
  }
  // First order: halving dt (and doubling the steps) halves the error (observed 2.000, 2.000).
  const double ratio_i = (coarse.invader - exact_i).norm() / (fine.invader - exact_i).norm();
  const double ratio_d = (coarse.defender - exact_d).norm() / (fine.defender - exact_d).norm();
  EXPECT_GT(ratio_i, 1.8);
  EXPECT_LT(ratio_i, 2.2);
  EXPECT_GT(ratio_d, 1.8);
  EXPECT_LT(ratio_d, 2.2);
}

TEST(Territory, OneStepByHandPositiveSteeringTurnsLeft) {
  TerritoryGame game;
  game.set_state({3.0, 3.0}, 0.0, {7.0, 7.0}, kPi / 2.0, {3.0, 8.0});
  double obs[2 * kObs], rewards[2];
  const double phi[] = {0.3, -0.3};
  game.step(phi, obs, rewards);
  // Position moves on the old heading: invader (3.1, 3), defender (7, 7.1).
  EXPECT_NEAR(game.position(kI).x(), 3.1, 1e-15);
  EXPECT_NEAR(game.position(kI).y(), 3.0, 1e-15);
  EXPECT_NEAR(game.position(kD).x(), 7.0, 1e-15);
  EXPECT_NEAR(game.position(kD).y(), 7.1, 1e-15);
  // th += dt v tan(phi) / L = 0.1 tan(0.3) = 0.030933624960962327: left for +, right for -.
  EXPECT_NEAR(game.heading(kI), 0.030933624960962327, 1e-15);
  EXPECT_NEAR(game.heading(kD), kPi / 2.0 - 0.030933624960962327, 1e-15);
}

TEST(Territory, SteeringIsClippedToSteerMax) {
  TerritoryGame a, b;
  a.set_state({3.0, 3.0}, 0.0, {7.0, 7.0}, 1.0, {3.0, 8.0});
  b.set_state({3.0, 3.0}, 0.0, {7.0, 7.0}, 1.0, {3.0, 8.0});
  double obs[2 * kObs], rewards[2];
  const double big[] = {2.0, -5.0};
  const double max[] = {kPi / 4.0, -kPi / 4.0};
  for (int n = 0; n < 5; ++n) {
    a.step(big, obs, rewards);
    b.step(max, obs, rewards);
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a.position(i), b.position(i));
    EXPECT_EQ(a.heading(i), b.heading(i));
  }
  // 5 steps at tan(pi/4) = 1: th = 5 * 0.1 = 0.5 (invader), 1 - 0.5 = 0.5 (defender)
  EXPECT_NEAR(a.heading(kI), 0.5, 1e-15);
  EXPECT_NEAR(a.heading(kD), 0.5, 1e-15);
}

TEST(Territory, HeadingWrapsAcrossPi) {
  TerritoryGame game;
  game.set_state({5.0, 5.0}, kPi - 0.01, {2.0, 2.0}, -kPi + 0.01, {8.0, 8.0});
  double obs[2 * kObs], rewards[2];
  const double phi[] = {kPi / 4.0, -kPi / 4.0};
  game.step(phi, obs, rewards);
  // invader: pi - 0.01 + 0.1 = pi + 0.09 -> -pi + 0.09 = -3.0515926535897933
  // defender: -pi + 0.01 - 0.1 = -pi - 0.09 -> pi - 0.09 = 3.0515926535897933
  EXPECT_NEAR(game.heading(kI), -3.0515926535897933, 1e-14);
  EXPECT_NEAR(game.heading(kD), 3.0515926535897933, 1e-14);
}

// ---- observations (14),(15) -----------------------------------------------------------------------

TEST(Territory, ObservationLayoutAndDistances) {
  TerritoryGame game;
  // invader (1, 1) facing +x; defender (4, 5) facing -y; target (1, 5).
  game.set_state({1.0, 1.0}, 0.0, {4.0, 5.0}, -kPi / 2.0, {1.0, 5.0});
  double obs[2 * kObs];
  game.observe(obs);
  // invader: goal straight left (+pi/2) at 4; defender at bearing atan2(4, 3) = 0.9272952180016122, 5 away
  EXPECT_NEAR(obs[0], kPi / 2.0, 1e-15);
  EXPECT_NEAR(obs[1], 4.0, 1e-15);
  EXPECT_NEAR(obs[2], 0.9272952180016122, 1e-15);
  EXPECT_NEAR(obs[3], 5.0, 1e-15);
  // defender facing -y: goal due west (bearing pi): pi - (-pi/2) = 3pi/2 -> -pi/2 (to its right), 3 away;
  // invader at bearing atan2(-4, -3) = -2.214297435588181: -2.2143 + pi/2 = -0.6435011087932843 (right), 5 away
  EXPECT_NEAR(obs[4], -kPi / 2.0, 1e-15);
  EXPECT_NEAR(obs[5], 3.0, 1e-15);
  EXPECT_NEAR(obs[6], -0.6435011087932843, 1e-15);
  EXPECT_NEAR(obs[7], 5.0, 1e-15);
}

TEST(Territory, ObservedAnglesWrapAcrossPi) {
  TerritoryGame game;
  double obs[2 * kObs];
  // Heading 3.0 (facing about -x, so left is -y); target (3, 4.5) ahead and slightly below: bearing
  // atan2(-0.5, -2) = -2.896613990462929; minus 3.0 = -5.896613990462929, + 2 pi = 0.38657131671665734
  // (left, positive; unwrapped it would be -5.9).
  game.set_state({5.0, 5.0}, 3.0, {7.0, 5.0}, -3.0, {3.0, 4.5});
  game.observe(obs);
  EXPECT_NEAR(obs[0], 0.38657131671665734, 1e-14);
  // Defender directly behind the invader (bearing 0 from it, heading 3.0): 0 - 3.0 = -3.0 (right).
  EXPECT_NEAR(obs[2], -3.0, 1e-15);
  // Defender at (7, 5), heading -3.0: invader at bearing pi: pi + 3.0 = 6.14 -> pi + 3 - 2 pi = 3 - pi
  // = -0.14159265358979312 (slightly right); target bearing atan2(-0.5, -4) = -3.017237659043032,
  // + 3.0 = -0.017237659043031872 (right).
  EXPECT_NEAR(obs[6], -0.14159265358979312, 1e-14);
  EXPECT_NEAR(obs[4], -0.017237659043031872, 1e-14);
  for (double o : obs) {
    EXPECT_GE(o, -kPi);
    EXPECT_LT(o, 10.0 * std::sqrt(2.0));
  }
  // Exactly behind: heading 0, target due west (bearing pi): pi - 0 = pi -> -pi.
  game.set_state({5.0, 5.0}, 0.0, {5.0, 9.0}, kPi / 2.0, {2.0, 5.0});
  game.observe(obs);
  EXPECT_EQ(obs[0], -kPi);
  // Left and right: facing north (pi/2), a point due east is at -pi/2, due west at +pi/2.
  game.set_state({5.0, 5.0}, kPi / 2.0, {8.0, 5.0}, kPi / 2.0, {2.0, 5.0});
  game.observe(obs);
  EXPECT_NEAR(obs[2], -kPi / 2.0, 1e-15);  // defender east of the invader: right
  EXPECT_NEAR(obs[0], kPi / 2.0, 1e-15);   // target west of the invader: left
}

// ---- rewards (12),(13) ----------------------------------------------------------------------------

TEST(Territory, RewardsHeadOnByHand) {
  // Invader (2, 5) facing east, defender (6, 5) facing west, target (8, 5); v = 1.
  // After one step (dt 0.1): invader (2.1, 5), defender (5.9, 5).
  // d_ID 4 -> 3.8, d_IG 6 -> 5.9, d_DG 2 -> 2.1.
  // (12) invader: 0.5 * 0.1 + 0.5 * (3.8 - 4) = 0.05 - 0.1 = -0.05; / (2 * 0.1) = -0.25
  // (13) defender: 0.5 * (4 - 3.8) + 0.5 * (2 - 2.1) = 0.1 - 0.05 = 0.05; / 0.2 = 0.25
  TerritoryGame game;
  game.set_state({2.0, 5.0}, 0.0, {6.0, 5.0}, kPi, {8.0, 5.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_FALSE(r.over());
  EXPECT_NEAR(rewards[kI], -0.25, 1e-13);
  EXPECT_NEAR(rewards[kD], 0.25, 1e-13);

  // The normaliser is 2 dt nominal_speed: at dt = 0.05 the distances change half as much and the
  // rewards are the same (-0.025 / 0.1, 0.025 / 0.1); with nominal_speed 2 they halve.
  TerritoryParams half;
  half.dt = 0.05;
  TerritoryGame fine(half);
  fine.set_state({2.0, 5.0}, 0.0, {6.0, 5.0}, kPi, {8.0, 5.0});
  fine.step(none, obs, rewards);
  EXPECT_NEAR(rewards[kI], -0.25, 1e-13);
  EXPECT_NEAR(rewards[kD], 0.25, 1e-13);
  TerritoryParams fast;
  fast.nominal_speed = 2.0;
  TerritoryGame scaled(fast);
  scaled.set_state({2.0, 5.0}, 0.0, {6.0, 5.0}, kPi, {8.0, 5.0});
  scaled.step(none, obs, rewards);
  EXPECT_NEAR(rewards[kI], -0.125, 1e-13);
  EXPECT_NEAR(rewards[kD], 0.125, 1e-13);
}

TEST(Territory, RewardsWithWeightsAndSpeedsByHand) {
  TerritoryParams params;
  params.w_invader = 0.8;
  params.w_defender = 0.3;
  TerritoryGame game(params);
  // v_I = 1.4 straight at the target: invader (2, 3) along (0.6, 0.8) toward (5, 7): moves 0.14 to
  // (2.084, 3.112), d_IG 5 -> 4.86. v_D = 1 north from (6, 1) to (6, 1.1).
  // d_ID: |(4, -2)| = sqrt 20 = 4.47213595499958 -> |(3.916, -2.012)| = sqrt 19.3832 = 4.402635574289564
  // d_DG: |(-1, 6)| = sqrt 37 = 6.082762530298219 -> |(-1, 5.9)| = sqrt 35.81 = 5.984145720150872
  // (12): (0.8 * 0.14 + 0.2 * (4.402635574289564 - 4.47213595499958)) / 0.2
  //     = (0.112 - 0.013900076142003) / 0.2 = 0.4904996192899849
  // (13): (0.3 * 0.069500380710016 + 0.7 * 0.098616810147347) / 0.2
  //     = (0.020850114213005 + 0.069031767103143) / 0.2 = 0.44940940658073814
  // The normaliser stays 2 dt = 0.2 although the speeds differ from 1 (their sum too: 2.4 dt = 0.24).
  game.set_state({2.0, 3.0}, std::atan2(0.8, 0.6), {6.0, 1.0}, kPi / 2.0, {5.0, 7.0},
                 env_of(1.4, 1.0, 1.0, 1.0));
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  game.step(none, obs, rewards);
  EXPECT_NEAR(game.position(kI).x(), 2.084, 1e-14);
  EXPECT_NEAR(game.position(kI).y(), 3.112, 1e-14);
  EXPECT_NEAR(obs[1], 4.86, 1e-14);
  EXPECT_NEAR(rewards[kI], 0.4904996192899849, 1e-12);
  EXPECT_NEAR(rewards[kD], 0.44940940658073814, 1e-12);
}

TEST(Territory, StepAllocatesNothing) {
  TerritoryGame game;
  facl::Rng rng(5);
  double obs[2 * kObs], rewards[2];
  game.reset(TerritoryGame::nominal_environment(), rng, obs);
  const double phi[] = {0.2, -0.3};
  const Environment env = TerritoryGame::nominal_environment();
  long in_step = 0;
  int steps = 0;
  for (int n = 0; n < 500; ++n) {
    const long before = g_allocations.load();
    const StepResult r = game.step(phi, obs, rewards);
    in_step += g_allocations.load() - before;
    ++steps;
    if (r.over()) game.reset(env, rng, obs);  // reset may allocate; only step() is counted
  }
  EXPECT_EQ(in_step, 0) << "over " << steps << " steps";
}

// ---- end of an episode ----------------------------------------------------------------------------

TEST(Territory, CaptureIsADefenderWin) {
  TerritoryGame game;
  // invader (5, 5) north -> (5, 5.1); defender (5.55, 5) west -> (5.45, 5): d_ID = sqrt(0.45^2 + 0.1^2)
  // = 0.4609772228646444 <= 0.5
  game.set_state({5.0, 5.0}, kPi / 2.0, {5.55, 5.0}, kPi, {1.0, 1.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_EQ(r.outcome, Outcome::kDefenderWin);
  EXPECT_TRUE(r.terminal);
  EXPECT_NEAR(obs[3], 0.4609772228646444, 1e-13);
  EXPECT_TRUE(game.succeeded(kD, r.outcome));
  EXPECT_FALSE(game.succeeded(kI, r.outcome));
  // No terminal reward: (12) = (0.5 (d_IG change) + 0.5 (0.46098 - 0.55)) / 0.2, about -0.2 + small.
  EXPECT_LT(std::abs(rewards[kI]), 1.0);
  EXPECT_LT(std::abs(rewards[kD]), 1.0);
}

TEST(Territory, ReachingTheTargetIsAnInvaderWin) {
  TerritoryGame game;
  // invader (5, 5) east -> (5.1, 5); target (5.55, 5): d_IG = 0.45 <= 0.5. Defender far.
  game.set_state({5.0, 5.0}, 0.0, {1.0, 9.0}, 0.0, {5.55, 5.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_EQ(r.outcome, Outcome::kInvaderWin);
  EXPECT_TRUE(r.terminal);
  EXPECT_NEAR(obs[1], 0.45, 1e-13);
  EXPECT_TRUE(game.succeeded(kI, r.outcome));
  EXPECT_FALSE(game.succeeded(kD, r.outcome));
  // No terminal reward: (12) = (0.5 * 0.1 + 0.5 * (d_ID(t+1) - d_ID(t))) / 0.2 lies in [-1, 1].
  EXPECT_LT(std::abs(rewards[kI]), 1.0);
}

TEST(Territory, RadiiAreInclusive) {
  // dt = 0.125 keeps the arithmetic exact: invader 4.5 -> 4.625, target 5.125: d_IG = 0.5 exactly.
  TerritoryParams params;
  params.dt = 0.125;
  TerritoryGame game(params);
  game.set_state({4.5, 5.0}, 0.0, {1.0, 9.0}, 0.0, {5.125, 5.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  EXPECT_EQ(game.step(none, obs, rewards).outcome, Outcome::kInvaderWin);
  // Defender 5.25 -> 5.125 (west) vs invader 4.5 -> 4.625: d_ID = 0.5 exactly.
  game.set_state({4.5, 5.0}, 0.0, {5.25, 5.0}, kPi, {1.0, 1.0});
  EXPECT_EQ(game.step(none, obs, rewards).outcome, Outcome::kDefenderWin);
  // Just outside (0.5 + 0.125): the game goes on.
  game.set_state({4.5, 5.0}, 0.0, {1.0, 9.0}, 0.0, {5.25, 5.0});
  EXPECT_EQ(game.step(none, obs, rewards).outcome, Outcome::kRunning);
}

TEST(Territory, CaptureWinsWhenBothHappenInOneStep) {
  TerritoryGame game;
  // invader (5, 5) east -> (5.1, 5); target (5.55, 5): d_IG = 0.45.
  // defender (5.1, 5.55) south -> (5.1, 5.45): d_ID = 0.45. Both: capture wins.
  game.set_state({5.0, 5.0}, 0.0, {5.1, 5.55}, -kPi / 2.0, {5.55, 5.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_NEAR(obs[1], 0.45, 1e-13);
  EXPECT_NEAR(obs[3], 0.45, 1e-13);
  EXPECT_EQ(r.outcome, Outcome::kDefenderWin);
  EXPECT_TRUE(r.terminal);
}

TEST(Territory, TimeoutIsNotTerminalAndCountsForTheDefender) {
  TerritoryParams params;
  params.max_steps = 3;
  TerritoryGame game(params);
  game.set_state({1.0, 1.0}, 0.0, {9.0, 9.0}, kPi, {1.0, 9.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  for (int n = 1; n <= 2; ++n) EXPECT_EQ(game.step(none, obs, rewards).outcome, Outcome::kRunning) << n;
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_EQ(r.outcome, Outcome::kTimeout);
  EXPECT_TRUE(r.over());
  EXPECT_FALSE(r.terminal);  // the critic bootstraps
  EXPECT_TRUE(game.succeeded(kD, r.outcome));
  EXPECT_FALSE(game.succeeded(kI, r.outcome));
  // No terminal reward: the invader moved 0.1 east, the defender 0.1 west, perpendicular-ish to the goal.
  EXPECT_LT(std::abs(rewards[kI]), 1.0);
  EXPECT_LT(std::abs(rewards[kD]), 1.0);
}

TEST(Territory, ReachingTheTargetOnTheLastStepIsTerminalNotTimeout) {
  TerritoryParams params;
  params.max_steps = 1;
  TerritoryGame game(params);
  game.set_state({5.0, 5.0}, 0.0, {1.0, 9.0}, 0.0, {5.55, 5.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_EQ(r.outcome, Outcome::kInvaderWin);
  EXPECT_TRUE(r.terminal);
}

TEST(Territory, SucceededTable) {
  const TerritoryGame game;
  EXPECT_TRUE(game.succeeded(kI, Outcome::kInvaderWin));
  EXPECT_FALSE(game.succeeded(kI, Outcome::kDefenderWin));
  EXPECT_FALSE(game.succeeded(kI, Outcome::kTimeout));
  EXPECT_FALSE(game.succeeded(kD, Outcome::kInvaderWin));
  EXPECT_TRUE(game.succeeded(kD, Outcome::kDefenderWin));
  EXPECT_TRUE(game.succeeded(kD, Outcome::kTimeout));
  EXPECT_EQ(outcome_name(Outcome::kInvaderWin), "invader_win");
  EXPECT_EQ(outcome_name(Outcome::kDefenderWin), "defender_win");
}

// ---- the field's edges ----------------------------------------------------------------------------

TEST(Territory, PositionIsClampedAndHeadingKeptAtTheEdges) {
  TerritoryGame game;
  // invader (9.95, 5) facing east: x -> 10.05 -> 10, heading 0 kept.
  // defender (0.02, 0.03) facing -3pi/4 (south-west): -> (-0.0507, -0.0407) -> (0, 0), heading kept.
  game.set_state({9.95, 5.0}, 0.0, {0.02, 0.03}, -3.0 * kPi / 4.0, {5.0, 9.0});
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  for (int n = 0; n < 5; ++n) {
    ASSERT_FALSE(game.step(none, obs, rewards).over());
    EXPECT_EQ(game.position(kI).x(), 10.0);
    EXPECT_EQ(game.position(kI).y(), 5.0);
    EXPECT_EQ(game.heading(kI), 0.0);
    EXPECT_EQ(game.position(kD).x(), 0.0);
    EXPECT_EQ(game.position(kD).y(), 0.0);
    EXPECT_EQ(game.heading(kD), -3.0 * kPi / 4.0);
  }
  // Pinned against the wall, the agents earn nothing toward or away from anything: rewards 0.
  EXPECT_EQ(rewards[kI], 0.0);
  EXPECT_EQ(rewards[kD], 0.0);
  // Sliding along the wall: heading pi/4 at x = 10 -> x stays 10, y += 0.1 sin(pi/4) = 0.07071067811865475;
  // the steering still turns it: th = pi/4 + 0.1 tan(pi/8) = 0.8268195196347577.
  game.set_state({10.0, 5.0}, kPi / 4.0, {1.0, 1.0}, 0.0, {5.0, 9.0});
  const double steer[] = {kPi / 8.0, 0.0};
  game.step(steer, obs, rewards);
  EXPECT_EQ(game.position(kI).x(), 10.0);
  EXPECT_NEAR(game.position(kI).y(), 5.070710678118655, 1e-15);
  EXPECT_NEAR(game.heading(kI), 0.8268195196347577, 1e-15);
  // The top edge too: (5, 9.99) facing north -> (5, 10).
  game.set_state({5.0, 9.99}, kPi / 2.0, {1.0, 1.0}, 0.0, {1.0, 9.0});
  game.step(none, obs, rewards);
  EXPECT_NEAR(game.position(kI).x(), 5.0, 1e-15);
  EXPECT_EQ(game.position(kI).y(), 10.0);
  EXPECT_EQ(game.heading(kI), kPi / 2.0);
}

// ---- start ----------------------------------------------------------------------------------------

TEST(Territory, StartsAreSeparatedInsideTheFieldAndObserved) {
  TerritoryGame game;
  facl::Rng rng(2024);
  double obs[2 * kObs];
  double closest = 1e9, lo_heading = 0.0, hi_heading = 0.0;
  for (int e = 0; e < 2000; ++e) {
    game.reset(TerritoryGame::nominal_environment(), rng, obs);
    const Vector2d& pi = game.position(kI);
    const Vector2d& pd = game.position(kD);
    const Vector2d& g = game.target();
    for (const Vector2d* p : {&pi, &pd, &g}) {
      ASSERT_GE(p->minCoeff(), 0.0);
      ASSERT_LE(p->maxCoeff(), 10.0);
    }
    const double d_id = (pi - pd).norm(), d_ig = (pi - g).norm(), d_dg = (pd - g).norm();
    ASSERT_GE(d_id, 2.0) << "episode " << e;
    ASSERT_GE(d_ig, 2.0) << "episode " << e;
    ASSERT_GE(d_dg, 2.0) << "episode " << e;
    closest = std::min({closest, d_id, d_ig, d_dg});
    for (int i = 0; i < 2; ++i) {
      ASSERT_GE(game.heading(i), -kPi);
      ASSERT_LT(game.heading(i), kPi);
      lo_heading = std::min(lo_heading, game.heading(i));
      hi_heading = std::max(hi_heading, game.heading(i));
    }
    ASSERT_EQ(game.steps(), 0);
    // The first observations are those of the drawn state.
    ASSERT_NEAR(obs[1], d_ig, 1e-12);
    ASSERT_NEAR(obs[3], d_id, 1e-12);
    ASSERT_NEAR(obs[5], d_dg, 1e-12);
    ASSERT_NEAR(obs[7], d_id, 1e-12);
    ASSERT_NEAR(obs[0], wrap_angle(std::atan2(g.y() - pi.y(), g.x() - pi.x()) - game.heading(kI)), 1e-12);
  }
  // The constraint is tight (not, say, 3) and the headings cover the circle.
  EXPECT_LT(closest, 2.05);
  EXPECT_LT(lo_heading, -3.1);
  EXPECT_GT(hi_heading, 3.1);
}

TEST(Territory, LargerSeparationIsHonoured) {
  TerritoryParams params;
  params.min_separation = 4.5;
  TerritoryGame game(params);
  facl::Rng rng(7);
  double obs[2 * kObs];
  for (int e = 0; e < 300; ++e) {
    game.reset(TerritoryGame::nominal_environment(), rng, obs);
    ASSERT_GE((game.position(kI) - game.position(kD)).norm(), 4.5);
    ASSERT_GE((game.position(kI) - game.target()).norm(), 4.5);
    ASSERT_GE((game.position(kD) - game.target()).norm(), 4.5);
  }
}

TEST(Territory, StartsAreDeterministicPerSeed) {
  TerritoryGame a, b, c;
  facl::Rng rng_a(99), rng_b(99), rng_c(100);
  double obs_a[2 * kObs], obs_b[2 * kObs], obs_c[2 * kObs];
  int differ = 0;
  for (int e = 0; e < 50; ++e) {
    a.reset(TerritoryGame::nominal_environment(), rng_a, obs_a);
    b.reset(TerritoryGame::nominal_environment(), rng_b, obs_b);
    c.reset(TerritoryGame::nominal_environment(), rng_c, obs_c);
    for (int i = 0; i < 2; ++i) {
      ASSERT_EQ(a.position(i), b.position(i));
      ASSERT_EQ(a.heading(i), b.heading(i));
    }
    ASSERT_EQ(a.target(), b.target());
    for (int k = 0; k < 2 * kObs; ++k) ASSERT_EQ(obs_a[k], obs_b[k]);
    if (a.position(kI) != c.position(kI)) ++differ;
  }
  EXPECT_EQ(differ, 50);  // another seed, other starts
}

// ---- environment ----------------------------------------------------------------------------------

TEST(Territory, EnvironmentSetsSpeedsAndAxleDistances) {
  TerritoryGame game;
  const Environment env = env_of(0.6, 1.4, 0.5, 1.5);
  facl::Rng rng(3);
  double obs[2 * kObs], rewards[2];
  game.reset(env, rng, obs);
  EXPECT_EQ(game.speed(kI), 0.6);
  EXPECT_EQ(game.speed(kD), 1.4);
  EXPECT_EQ(game.axle_distance(kI), 0.5);
  EXPECT_EQ(game.axle_distance(kD), 1.5);
  // In force in the dynamics, at full left steering (tan(pi/4) = 1):
  // invader: moves dt v = 0.06, turns dt v / L = 0.1 * 0.6 / 0.5 = 0.12
  // defender: moves 0.14, turns 0.1 * 1.4 / 1.5 = 0.09333...: pi/2 + that = 1.6641296601282298
  game.set_state({2.0, 2.0}, 0.0, {8.0, 8.0}, kPi / 2.0, {2.0, 8.0}, env);
  const double phi[] = {kPi / 4.0, kPi / 4.0};
  game.step(phi, obs, rewards);
  EXPECT_NEAR(game.position(kI).x(), 2.06, 1e-15);
  EXPECT_NEAR(game.heading(kI), 0.12, 1e-15);
  EXPECT_NEAR(game.position(kD).y(), 8.14, 1e-14);
  EXPECT_NEAR(game.heading(kD), 1.6641296601282298, 1e-15);
  // A missing parameter, or a non-physical value, is an error naming it.
  EXPECT_THROW(game.reset(Environment({{"v_invader", 1.0}}), rng, obs), std::out_of_range);
  try {
    game.reset(env_of(1.0, 1.0, 0.0, 1.0), rng, obs);
    ADD_FAILURE() << "l_invader = 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("l_invader"));
  }
  try {
    game.reset(env_of(1.0, -0.5, 1.0, 1.0), rng, obs);
    ADD_FAILURE() << "v_defender = -0.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("v_defender"));
  }
}

TEST(Territory, InterfaceRangesAndNominalEnvironment) {
  const TerritoryGame game;
  ASSERT_EQ(game.agent_count(), 2);
  EXPECT_EQ(game.agent_names()[0], "invader");
  EXPECT_EQ(game.agent_names()[1], "defender");
  EXPECT_EQ(game.observation_size(), 4);
  EXPECT_EQ(game.max_steps(), 1000);
  const auto ranges = game.environment_ranges();
  ASSERT_EQ(ranges.size(), 4u);
  const char* names[] = {"v_invader", "v_defender", "l_invader", "l_defender"};
  const double lo[] = {0.6, 0.6, 0.25, 0.25}, hi[] = {1.4, 1.4, 1.5, 1.5};
  const Environment nominal = TerritoryGame::nominal_environment();
  ASSERT_EQ(nominal.values().size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(ranges[k].name, names[k]);
    EXPECT_EQ(ranges[k].lo, lo[k]);
    EXPECT_EQ(ranges[k].hi, hi[k]);
    EXPECT_EQ(nominal.values()[k].first, names[k]);  // same CSV order
    EXPECT_EQ(nominal.values()[k].second, 1.0);
  }
  const TerritoryParams& p = game.params();
  EXPECT_EQ(p.field_size, 10.0);
  EXPECT_EQ(p.dt, 0.1);
  EXPECT_EQ(p.steer_max, kPi / 4.0);
  EXPECT_EQ(p.capture_radius, 0.5);
  EXPECT_EQ(p.goal_radius, 0.5);
  EXPECT_EQ(p.min_separation, 2.0);
  EXPECT_EQ(p.w_invader, 0.5);
  EXPECT_EQ(p.w_defender, 0.5);
}

TEST(Territory, BadParamsThrowNamingTheField) {
  struct Bad {
    const char* field;
    std::function<void(TerritoryParams&)> set;
  };
  const std::vector<Bad> cases = {
      {"field_size", [](TerritoryParams& p) { p.field_size = 0.0; }},
      {"field_size", [](TerritoryParams& p) { p.field_size = -10.0; }},
      {"dt", [](TerritoryParams& p) { p.dt = 0.0; }},
      {"dt", [](TerritoryParams& p) { p.dt = -0.1; }},
      {"dt", [](TerritoryParams& p) { p.dt = std::nan(""); }},
      {"max_steps", [](TerritoryParams& p) { p.max_steps = 0; }},
      {"steer_max", [](TerritoryParams& p) { p.steer_max = 0.0; }},
      {"steer_max", [](TerritoryParams& p) { p.steer_max = kPi / 2.0; }},
      {"capture_radius", [](TerritoryParams& p) { p.capture_radius = 0.0; }},
      {"goal_radius", [](TerritoryParams& p) { p.goal_radius = -0.5; }},
      {"min_separation", [](TerritoryParams& p) { p.min_separation = -1.0; }},
      {"min_separation", [](TerritoryParams& p) { p.min_separation = 6.0; }},
      {"w_invader", [](TerritoryParams& p) { p.w_invader = 1.5; }},
      {"w_defender", [](TerritoryParams& p) { p.w_defender = -0.1; }},
      {"nominal_speed", [](TerritoryParams& p) { p.nominal_speed = 0.0; }},
  };
  for (const Bad& b : cases) {
    TerritoryParams p;
    b.set(p);
    try {
      TerritoryGame game(p);
      ADD_FAILURE() << "accepted a bad " << b.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string(b.field) + " = ")) << e.what();
    }
  }
  TerritoryParams edge;  // boundary values that are fine
  edge.min_separation = 0.0;
  edge.w_invader = 1.0;
  edge.w_defender = 0.0;
  EXPECT_NO_THROW(TerritoryGame{edge});
  TerritoryGame game;
  EXPECT_THROW(game.set_state({10.5, 1.0}, 0.0, {5.0, 5.0}, 0.0, {1.0, 9.0}), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::plant
