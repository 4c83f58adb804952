// Google Benchmark of the FACL hot path with the hallway's shape: 4 inputs x 7 membership functions
// (2401 rules, 16 firing). The dense evaluation over all 2401 rules is the baseline the sparse
// inference is measured against in the same run (docs/design.md 1.2: evaluating every rule is a defect).
// With fuzzylite (TDSWITCH_WITH_FUZZYLITE), BM_FuzzyliteInference evaluates the same system, exported
// by `tdswitch export --fll`'s writer, on the same inputs: the general-purpose engine for comparison.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#if TDSWITCH_BENCH_FUZZYLITE
#include <fl/Headers.h>

#include <memory>

#include "facl/fll_export.hpp"
#endif
#include "controllers/llp_agent.hpp"
#include "facl/random.hpp"
#include "facl/rule_base.hpp"

namespace {

using namespace tdswitch;

facl::RuleBase hallway_rules() {
  return facl::RuleBase({facl::FuzzyPartition(0, 15, 7), facl::FuzzyPartition(-1, 3, 7),
                         facl::FuzzyPartition(-5, 5, 7), facl::FuzzyPartition(-1, 3, 7)});
}

// A fixed pool of random observations, so that the branch predictor sees realistic variety.
std::vector<std::array<double, 4>> observations() {
  facl::Rng rng(7);
  std::uniform_real_distribution<double> d(0, 15), v(-1, 3), p(-5, 5);
  std::vector<std::array<double, 4>> obs(1024);
  for (auto& o : obs) o = {d(rng), v(rng), p(rng), v(rng)};
  return obs;
}

void BM_SparseInference(benchmark::State& state) {
  const auto rules = hallway_rules();
  const auto obs = observations();
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(rules.rule_count(), -1, 1);
  facl::Firing f;
  size_t i = 0;
  for (auto _ : state) {
    rules.fire(obs[i++ & 1023], f);
    benchmark::DoNotOptimize(facl::evaluate(w, f));
  }
}
BENCHMARK(BM_SparseInference);

// Every rule's firing strength from the memberships, normalised, then the weighted sum: eq. (3)
// evaluated literally over all L rules.
void BM_DenseInference(benchmark::State& state) {
  const auto rules = hallway_rules();
  const auto obs = observations();
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(rules.rule_count(), -1, 1);
  const auto& in = rules.inputs();
  std::array<std::array<double, 7>, 4> mu{};
  size_t i = 0;
  for (auto _ : state) {
    const auto& x = obs[i++ & 1023];
    for (int k = 0; k < 4; ++k)
      for (int m = 0; m < 7; ++m) mu[k][m] = in[k].membership(m, x[k]);
    double num = 0, den = 0;
    int l = 0;
    for (int d = 0; d < 7; ++d)
      for (int c = 0; c < 7; ++c)
        for (int b = 0; b < 7; ++b)
          for (int a = 0; a < 7; ++a, ++l) {
            const double s = mu[0][a] * mu[1][b] * mu[2][c] * mu[3][d];
            num += s * w[l];
            den += s;
          }
    benchmark::DoNotOptimize(num / den);
  }
}
BENCHMARK(BM_DenseInference);

#if TDSWITCH_BENCH_FUZZYLITE
// The same 2401-rule system and weights in fuzzylite 6: it evaluates every rule's antecedent, then
// WeightedAverage over the triggered ones. Default settings (macheps 1e-6), as a user would run it.
void BM_FuzzyliteInference(benchmark::State& state) {
  const auto rules = hallway_rules();
  const auto obs = observations();
  const facl::PolicyEntry entry{"bench/actor", rules.inputs(), Eigen::VectorXd::LinSpaced(rules.rule_count(), -1, 1)};
  const std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(facl::to_fll(entry, "")));
  std::array<fl::InputVariable*, 4> in{};
  for (int k = 0; k < 4; ++k) in[k] = engine->getInputVariable(k);
  fl::OutputVariable* out = engine->getOutputVariable(0);
  size_t i = 0;
  for (auto _ : state) {
    const auto& x = obs[i++ & 1023];
    for (int k = 0; k < 4; ++k) in[k]->setValue(x[k]);
    engine->process();
    benchmark::DoNotOptimize(out->getValue());
  }
}
BENCHMARK(BM_FuzzyliteInference);
#endif

// One LLP step per iteration over a pool of observations (its size a power of two): the agent
// computes the TD of the transition, learns if on, and returns the next action.
void run_steps(benchmark::State& state, facl::RuleBase rules, const controllers::LlpParams& params, bool learning,
               const std::vector<std::array<double, 4>>& obs) {
  controllers::LlpAgent agent(std::move(rules), params, facl::Rng(1));
  agent.start_episode(learning);
  agent.observe(obs[0], 0.0, msg::StepStatus::kFirst);
  const size_t mask = obs.size() - 1;
  size_t i = 1;
  for (auto _ : state)
    benchmark::DoNotOptimize(agent.observe(obs[i++ & mask], 0.01, msg::StepStatus::kRunning));
}

const controllers::LlpParams kHallwayLlp{{0.5, 0.3, 0.995}, 0.9, -2, 2, {}};

// One full FACL step of a learning LLP agent: fuzzify the next state, V_t and V_t+1, the TD (7),
// critic (8) and actor (4) updates, then the next action with exploration noise.
void BM_FaclStepLearning(benchmark::State& state) {
  run_steps(state, hallway_rules(), kHallwayLlp, true, observations());
}
BENCHMARK(BM_FaclStepLearning);

// The same learning step along a trajectory: consecutive states are neighbours, as in a control
// loop at dt = 0.01 s, so that successive steps share rules and cache lines (the random pool above is
// the worst case).
void BM_FaclStepLearningTrajectory(benchmark::State& state) {
  std::vector<std::array<double, 4>> obs(4096);
  for (size_t i = 0; i < obs.size(); ++i) {
    const double t = static_cast<double>(i) / obs.size();  // one pass down the hallway
    obs[i] = {15.0 * (1.0 - t), 1.0 + std::sin(6.0 * t), 0.5 * std::cos(4.0 * t), 1.0 + std::cos(5.0 * t)};
  }
  run_steps(state, hallway_rules(), kHallwayLlp, true, obs);
}
BENCHMARK(BM_FaclStepLearningTrajectory);

// The same step with learning off: inference and TD only (what a deployed LLP does).
void BM_FaclStepGreedy(benchmark::State& state) {
  run_steps(state, hallway_rules(), kHallwayLlp, false, observations());
}
BENCHMARK(BM_FaclStepGreedy);

// The territory's shape: 4 inputs x 11 membership functions (14,641 rules, 16 firing); its larger
// parameter vectors no longer fit in L1.
void BM_FaclStepLearningTerritory(benchmark::State& state) {
  const double pi = 3.141592653589793;
  facl::RuleBase rules({facl::FuzzyPartition(-pi, pi, 11), facl::FuzzyPartition(0, 14.142, 11),
                        facl::FuzzyPartition(-pi, pi, 11), facl::FuzzyPartition(0, 14.142, 11)});
  facl::Rng rng(7);
  std::uniform_real_distribution<double> angle(-pi, pi), distance(0, 14.142);
  std::vector<std::array<double, 4>> obs(1024);
  for (auto& o : obs) o = {angle(rng), distance(rng), angle(rng), distance(rng)};
  run_steps(state, std::move(rules), {{0.1, 0.05, 0.7}, 0.5, -pi / 4, pi / 4, {}}, true, obs);
}
BENCHMARK(BM_FaclStepLearningTerritory);

}  // namespace

BENCHMARK_MAIN();
