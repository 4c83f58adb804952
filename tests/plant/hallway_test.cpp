// The continuous hallway (docs/design.md 2): dynamics (9) against the exact solution, the wall,
// reward (10), terminal rewards, timeout and the observation layout (4).
#include "plant/hallway.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tdswitch::plant {
namespace {

constexpr int kObs = HallwayGame::kObservationSize;

// Exact solution of m x'' + b x' = F from rest at x0.
double exact_v(double f, double m, double b, double t) { return (f / b) * (1.0 - std::exp(-b * t / m)); }
double exact_x(double f, double m, double b, double t, double x0) {
  return x0 + (f / b) * t - (f * m / (b * b)) * (1.0 - std::exp(-b * t / m));
}

struct Errors {
  std::array<double, 2> x;
  std::array<double, 2> v;
};

// Both agents from rest at x0, constant forces, up to t = 2 s; returns the signed errors.
Errors integrate(double dt, double m, double b, std::array<double, 2> force, std::array<double, 2> x0) {
  HallwayParams params;
  params.dt = dt;
  HallwayGame game(params);
  game.set_state(x0, {0.0, 0.0}, m, b);
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  double obs[2 * kObs];
  double rewards[2];
  for (int n = 0; n < steps; ++n) {
    const StepResult r = game.step(force, obs, rewards);
    EXPECT_FALSE(r.over()) << "the episode ended at step " << n << ": the agents must stay away from the end";
  }
  Errors e{};
  for (int i = 0; i < 2; ++i) {
    e.x[i] = game.position(i) - exact_x(force[i], m, b, 2.0, x0[i]);
    e.v[i] = game.velocity(i) - exact_v(force[i], m, b, 2.0);
  }
  return e;
}

struct DynamicsCase {
  double m;
  double b;
};

class HallwayDynamics : public ::testing::TestWithParam<DynamicsCase> {};

TEST_P(HallwayDynamics, SemiImplicitEulerConvergesAtFirstOrder) {
  const auto [m, b] = GetParam();
  const std::array<double, 2> force{1.0, 2.0};  // 2 N = force_max: not clipped
  const std::array<double, 2> x0{1.0, 2.0};
  const Errors coarse = integrate(0.01, m, b, force, x0);
  const Errors fine = integrate(0.005, m, b, force, x0);
  for (int i = 0; i < 2; ++i) {
    // Leading error of x_{n+1} = x_n + dt v_{n+1} (a right-endpoint sum of v) is about (dt/2) v(t):
    // bound it by dt v(t). The velocity error is about (dt/2) (F b / m^2) t e^{-bt/m} <= dt F/m.
    const double v_end = exact_v(force[i], m, b, 2.0);
    EXPECT_LT(std::abs(coarse.x[i]), 0.01 * v_end) << "agent " << i;
    EXPECT_LT(std::abs(coarse.v[i]), 0.01 * force[i] / m) << "agent " << i;
    EXPECT_LT(std::abs(fine.x[i]), 0.005 * v_end) << "agent " << i;
    // First order: halving dt halves the error.
    EXPECT_GT(coarse.x[i] / fine.x[i], 1.6) << "agent " << i;
    EXPECT_LT(coarse.x[i] / fine.x[i], 2.4) << "agent " << i;
    EXPECT_GT(coarse.v[i] / fine.v[i], 1.6) << "agent " << i;
    EXPECT_LT(coarse.v[i] / fine.v[i], 2.4) << "agent " << i;
  }
}

// (m, b): the default environment, and a light, high-friction one. With m = 1, b = 0.1, F = 1 the
// exact state at 2 s is v = 10 (1 - e^-0.2) = 1.8127, x = 1 + 20 - 100 (1 - e^-0.2) = 2.8731.
INSTANTIATE_TEST_SUITE_P(Environments, HallwayDynamics,
                         ::testing::Values(DynamicsCase{1.0, 0.1}, DynamicsCase{0.5, 0.3}, DynamicsCase{2.5, 0.02}));

TEST(Hallway, ExactSolutionSpotCheck) {
  // v(2) = 10 (1 - e^-0.2) = 10 * 0.18126924692201818; x(2) = 1 + 20 - 18.126924692201818
  EXPECT_NEAR(exact_v(1.0, 1.0, 0.1, 2.0), 1.8126924692201818, 1e-12);
  EXPECT_NEAR(exact_x(1.0, 1.0, 0.1, 2.0, 1.0), 2.873075307798182, 1e-12);
  // The simulated state is within dt of it.
  const Errors e = integrate(0.01, 1.0, 0.1, {1.0, 1.0}, {1.0, 1.0});
  EXPECT_LT(std::abs(e.x[0]), 0.011);  // observed 0.00994
}

TEST(Hallway, OneStepIsSemiImplicitEulerByHand) {
  HallwayGame game;
  game.set_state({3.0, 4.0}, {0.5, -0.25}, 2.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double forces[] = {1.0, -1.5};
  game.step(forces, obs, rewards);
  // v += dt (F - b v) / m;  x += dt v   (the new v)
  EXPECT_NEAR(game.velocity(0), 0.50475, 1e-15);    // 0.5 + 0.01 (1 - 0.05) / 2 = 0.5 + 0.00475
  EXPECT_NEAR(game.position(0), 3.0050475, 1e-15);  // 3 + 0.01 * 0.50475
  EXPECT_NEAR(game.velocity(1), -0.2573750, 1e-15); // -0.25 + 0.01 (-1.5 + 0.025) / 2 = -0.25 - 0.007375
  EXPECT_NEAR(game.position(1), 3.99742625, 1e-15); // 4 - 0.01 * 0.257375
}

TEST(Hallway, ForcesAreClippedToForceMax) {
  HallwayGame a, b;
  a.set_state({5.0, 8.0}, {0.0, 0.0}, 1.0, 0.1);
  b.set_state({5.0, 8.0}, {0.0, 0.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double big[] = {5.0, -7.0};
  const double max[] = {2.0, -2.0};
  for (int n = 0; n < 50; ++n) {
    a.step(big, obs, rewards);
    b.step(max, obs, rewards);
  }
  EXPECT_EQ(a.position(0), b.position(0));
  EXPECT_EQ(a.position(1), b.position(1));
  EXPECT_EQ(a.velocity(0), b.velocity(0));
  EXPECT_EQ(a.velocity(1), b.velocity(1));
  EXPECT_GT(a.velocity(0), 0.0);
}

TEST(Hallway, WallStopsAnAgentPushedOutward) {
  HallwayGame game;
  game.set_state({0.0, 3.0}, {0.0, 0.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double push[] = {-2.0, 0.0};
  for (int n = 0; n < 100; ++n) {
    game.step(push, obs, rewards);
    ASSERT_EQ(game.position(0), 0.0);
    ASSERT_EQ(game.velocity(0), 0.0);
  }
  EXPECT_EQ(obs[0], 15.0);  // D_ig = 15 - 0
  EXPECT_EQ(obs[1], 0.0);
}

TEST(Hallway, WallAbsorbsAnAgentArrivingWithInwardVelocity) {
  HallwayGame game;
  game.set_state({0.001, 3.0}, {-1.0, 0.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  game.step(none, obs, rewards);
  // v = -1 + 0.01 * 0.1 = -0.999; x = 0.001 - 0.00999 < 0 -> x = 0, v = 0
  EXPECT_EQ(game.position(0), 0.0);
  EXPECT_EQ(game.velocity(0), 0.0);
  // Pushed inward again, it leaves the wall: v = 0.01 * 2 / 1 = 0.02, x = 0.01 * 0.02 = 0.0002
  const double out[] = {2.0, 0.0};
  game.step(out, obs, rewards);
  EXPECT_NEAR(game.velocity(0), 0.02, 1e-15);
  EXPECT_NEAR(game.position(0), 0.0002, 1e-15);
}

TEST(Hallway, MidHallwayRewardAndObservations) {
  HallwayGame game;
  game.set_state({5.0, 5.05}, {1.0, 0.5}, 2.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double forces[] = {1.0, -1.0};
  const StepResult r = game.step(forces, obs, rewards);
  EXPECT_FALSE(r.over());
  EXPECT_FALSE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kRunning);
  // diana: v = 1 + 0.01 (1 - 0.1) / 2 = 1.0045, x = 5 + 0.010045 = 5.010045
  // sharon: v = 0.5 + 0.01 (-1 - 0.05) / 2 = 0.49475, x = 5.05 + 0.0049475 = 5.0549475
  // partner term on D_ij(t) = 0.05: 0.01 (1 - 0.98) exp(-(0.05/0.1)^2) = 0.0002 e^-0.25 = 0.00015576015661428
  // diana:  0.98 * 0.010045  + 0.00015576 = 0.0098441 + 0.00015576 = 0.00999986015661414
  // sharon: 0.98 * 0.0049475 + 0.00015576 = 0.00484855 + 0.00015576 = 0.00500431015661438
  EXPECT_NEAR(rewards[0], 0.009999860156614145, 1e-14);
  EXPECT_NEAR(rewards[1], 0.0050043101566143834, 1e-14);
  // Observations (4): (D_ig, v_i, D_ij = x_j - x_i, v_j), agent-major.
  EXPECT_NEAR(obs[0], 9.989955, 1e-13);    // 15 - 5.010045
  EXPECT_NEAR(obs[1], 1.0045, 1e-15);
  EXPECT_NEAR(obs[2], 0.0449025, 1e-13);   // 5.0549475 - 5.010045
  EXPECT_NEAR(obs[3], 0.49475, 1e-15);
  EXPECT_NEAR(obs[4], 9.9450525, 1e-13);   // 15 - 5.0549475
  EXPECT_NEAR(obs[5], 0.49475, 1e-15);
  EXPECT_NEAR(obs[6], -0.0449025, 1e-13);
  EXPECT_NEAR(obs[7], 1.0045, 1e-15);
}

TEST(Hallway, PartnerTermIsFullWhenTogether) {
  HallwayGame game;
  game.set_state({5.0, 5.0}, {0.0, 0.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  game.step(none, obs, rewards);
  // no motion; D_ij = 0: 0.01 * (1 - 0.98) * e^0 = 0.0002
  EXPECT_NEAR(rewards[0], 0.0002, 1e-15);
  EXPECT_NEAR(rewards[1], 0.0002, 1e-15);
}

TEST(Hallway, SuccessWhenBothAreNearTheEnd) {
  HallwayGame game;
  game.set_state({14.995, 14.8}, {1.0, 1.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  // v = 1 - 0.01 * 0.1 = 0.999; x = (15.00499, 14.80999): diana reached 15, sharon is within 0.25
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_TRUE(game.succeeded(0, r.outcome));
  EXPECT_TRUE(game.succeeded(1, r.outcome));
  // 0.98 * 0.00999 + 0.0002 exp(-(0.195/0.1)^2) + 15 = 0.0097902 + 4.46298e-6 + 15
  EXPECT_NEAR(rewards[0], 15.009794662982956, 1e-12);
  EXPECT_NEAR(rewards[1], 15.009794662982956, 1e-12);
}

TEST(Hallway, AloneWhenThePartnerIsFarBehind) {
  for (int first = 0; first < 2; ++first) {
    HallwayGame game;
    std::array<double, 2> x{14.5, 14.5};
    x[first] = 14.995;
    game.set_state(x, {1.0, 1.0}, 1.0, 0.1);
    double obs[2 * kObs], rewards[2];
    const double none[] = {0.0, 0.0};
    const StepResult r = game.step(none, obs, rewards);
    // x_first = 15.00499 >= 15, the other 14.50999 < 14.75
    EXPECT_TRUE(r.terminal);
    EXPECT_EQ(r.outcome, Outcome::kAlone);
    EXPECT_FALSE(game.succeeded(first, r.outcome));
    // 0.98 * 0.00999 + 0.0002 exp(-(0.495/0.1)^2) = 0.0097902 + 4.6e-15; +3 to the one at the end
    EXPECT_NEAR(rewards[first], 3.00979020000000473, 1e-12) << "first = " << first;
    EXPECT_NEAR(rewards[1 - first], 0.00979020000000473, 1e-12) << "first = " << first;
  }
}

TEST(Hallway, TimeoutAfterMaxStepsIsNotTerminal) {
  HallwayParams params;
  params.max_steps = 3;
  HallwayGame game(params);
  game.set_state({5.0, 6.0}, {0.0, 0.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double forces[] = {0.5, 0.5};
  for (int n = 1; n <= 2; ++n) {
    const StepResult r = game.step(forces, obs, rewards);
    EXPECT_EQ(r.outcome, Outcome::kRunning) << "step " << n;
  }
  const StepResult r = game.step(forces, obs, rewards);
  EXPECT_EQ(r.outcome, Outcome::kTimeout);
  EXPECT_TRUE(r.over());
  EXPECT_FALSE(r.terminal);  // the critic bootstraps
  EXPECT_FALSE(game.succeeded(0, r.outcome));
  EXPECT_LT(rewards[0], 1.0);  // no terminal reward
}

TEST(Hallway, ReachingTheEndOnTheLastStepIsTerminalNotTimeout) {
  HallwayParams params;
  params.max_steps = 1;
  HallwayGame game(params);
  game.set_state({14.995, 14.8}, {1.0, 1.0}, 1.0, 0.1);
  double obs[2 * kObs], rewards[2];
  const double none[] = {0.0, 0.0};
  const StepResult r = game.step(none, obs, rewards);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
}

TEST(Hallway, ResetDrawsStartsAndReadsTheEnvironment) {
  HallwayGame game;
  const Environment env({{"mass", 1.25}, {"friction", 0.2}});
  double obs[2 * kObs], rewards[2];
  facl::Rng rng_a(17), rng_b(17);
  game.reset(env, rng_a, obs);
  const double x0 = game.position(0), x1 = game.position(1);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(game.position(i), 0.0);
    EXPECT_LE(game.position(i), 5.0);
    EXPECT_EQ(game.velocity(i), 0.0);
  }
  EXPECT_NE(x0, x1);
  EXPECT_EQ(obs[0], 15.0 - x0);
  EXPECT_EQ(obs[2], x1 - x0);
  EXPECT_EQ(obs[4], 15.0 - x1);
  EXPECT_EQ(obs[6], x0 - x1);
  // Same seed, same start.
  HallwayGame other;
  other.reset(env, rng_b, obs);
  EXPECT_EQ(other.position(0), x0);
  EXPECT_EQ(other.position(1), x1);
  // The environment is in force: v = dt F / m = 0.01 * 1.25 / 1.25 = 0.01 from rest.
  const double forces[] = {1.25, 0.0};
  game.step(forces, obs, rewards);
  EXPECT_NEAR(game.velocity(0), 0.01, 1e-15);
  // A missing parameter is an error.
  EXPECT_THROW(game.reset(Environment({{"mass", 1.0}}), rng_a, obs), std::out_of_range);
}

TEST(Hallway, InterfaceAndValidation) {
  const HallwayGame game;
  ASSERT_EQ(game.agent_count(), 2);
  EXPECT_EQ(game.agent_names()[0], "diana");
  EXPECT_EQ(game.agent_names()[1], "sharon");
  EXPECT_EQ(game.observation_size(), 4);
  EXPECT_EQ(game.max_steps(), 3000);
  const auto ranges = game.environment_ranges();
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].name, "mass");
  EXPECT_EQ(ranges[0].lo, 0.1);
  EXPECT_EQ(ranges[0].hi, 3.0);
  EXPECT_EQ(ranges[1].name, "friction");
  EXPECT_EQ(ranges[1].lo, 0.01);
  EXPECT_EQ(ranges[1].hi, 0.5);
  HallwayParams bad;
  bad.start_max = 15.0;
  EXPECT_THROW(HallwayGame{bad}, std::invalid_argument);
  EXPECT_EQ(outcome_name(Outcome::kSuccess), "success");
  EXPECT_EQ(outcome_name(Outcome::kAlone), "alone");
  EXPECT_EQ(outcome_name(Outcome::kTimeout), "timeout");
}

}  // namespace
}  // namespace tdswitch::plant
