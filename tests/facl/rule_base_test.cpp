// RuleBase (docs/design.md 1.2): sparse firing of the <= 2^n rules against the dense reference that
// evaluates all L rules with equation (3), normalising sum included.
#include "facl/rule_base.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "facl/dense_reference.hpp"

namespace tdswitch::facl {
namespace {

using testing::dense_evaluate;
using testing::dense_rule_count;
using testing::dense_strengths;

struct Shape {
  const char* name;
  std::vector<FuzzyPartition> inputs;
};

std::vector<Shape> shapes() {
  return {
      // The hallway LLP: 4 inputs x 7 MFs = 2401 rules.
      {"4x7", {{0.0, 15.0, 7}, {-1.0, 3.0, 7}, {-5.0, 5.0, 7}, {-1.0, 3.0, 7}}},
      // 2 inputs x 11 MFs = 121 rules.
      {"2x11", {{-3.14159, 3.14159, 11}, {0.0, 14.142, 11}}},
      // Different K per input: 2 * 5 * 3 = 30 rules, so a wrong stride shows up.
      {"3x(2,5,3)", {{0.0, 1.0, 2}, {-2.0, 2.0, 5}, {10.0, 13.0, 3}}},
      // One input.
      {"1x6", {{-0.02, 0.02, 6}}},
  };
}

// Random inputs, a quarter of them outside their range (clamped), some exactly on centres.
std::vector<double> random_input(const std::vector<FuzzyPartition>& inputs, std::mt19937_64& rng) {
  std::vector<double> x;
  std::uniform_int_distribution<int> kind(0, 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& p : inputs) {
    const double width = p.hi() - p.lo();
    switch (kind(rng)) {
      case 0: x.push_back(p.lo() - width * unit(rng)); break;  // below lo
      case 1: x.push_back(p.hi() + width * unit(rng)); break;  // above hi
      case 2: x.push_back(p.centre(std::uniform_int_distribution<int>(0, p.count() - 1)(rng))); break;
      default: x.push_back(p.lo() + width * unit(rng)); break;
    }
  }
  return x;
}

Eigen::VectorXd random_params(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> w(-5.0, 5.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = w(rng);
  return v;
}

TEST(RuleBase, RuleCountIsTheProductOfMfCounts) {
  for (const auto& s : shapes()) {
    const RuleBase rb(s.inputs);
    EXPECT_EQ(rb.input_count(), static_cast<int>(s.inputs.size())) << s.name;
    EXPECT_EQ(rb.rule_count(), dense_rule_count(s.inputs)) << s.name;
  }
  EXPECT_EQ(RuleBase(shapes()[0].inputs).rule_count(), 2401);  // 7^4
  EXPECT_EQ(RuleBase(shapes()[2].inputs).rule_count(), 30);    // 2 * 5 * 3
}

// The mixed-radix index with the first input fastest, on a hand case: shape (2, 5, 3), input
// x = (1.0, 1.0, 10.0) sits exactly on centres k = (1, 3, 0), so rule 1 + 2*(3 + 5*0) = 7 fires with
// strength 1.
TEST(RuleBase, FirstInputIsFastestHandCase) {
  const RuleBase rb(shapes()[2].inputs);
  Firing f;
  const double x[] = {1.0, 1.0, 10.0};
  rb.fire(x, f);
  double at_7 = 0.0;
  for (int j = 0; j < f.count; ++j)
    if (f.rule[j] == 7) at_7 += f.strength[j];
  EXPECT_DOUBLE_EQ(at_7, 1.0);
  // x = (0.25, -0.5, 12.25): memberships input0 (0.75 @0, 0.25 @1), input1 (0.5 @1, 0.5 @2),
  // input2 (0.5 @1, 0.5 @2: 12.25 is halfway between 11.5 and 13). Rule (1, 2, 2) = 1 + 2*(2 + 5*2) = 25 has 0.25 * 0.5 * 0.5 = 0.0625;
  // rule (0, 1, 1) = 0 + 2*(1 + 5*1) = 12 has 0.75 * 0.5 * 0.5 = 0.1875.
  const double y[] = {0.25, -0.5, 12.25};
  rb.fire(y, f);
  double at_25 = 0.0, at_12 = 0.0;
  for (int j = 0; j < f.count; ++j) {
    if (f.rule[j] == 25) at_25 += f.strength[j];
    if (f.rule[j] == 12) at_12 += f.strength[j];
  }
  EXPECT_NEAR(at_25, 0.0625, 1e-15);
  EXPECT_NEAR(at_12, 0.1875, 1e-15);
}

TEST(RuleBase, FireGivesExactly2PowNDistinctRulesSummingToOne) {
  std::mt19937_64 rng(7);
  for (const auto& s : shapes()) {
    const RuleBase rb(s.inputs);
    const int n = rb.input_count();
    Firing f;
    for (int trial = 0; trial < 300; ++trial) {
      const auto x = random_input(s.inputs, rng);
      rb.fire(x, f);
      ASSERT_EQ(f.count, 1 << n) << s.name;
      double sum = 0.0;
      std::set<int> seen;
      for (int j = 0; j < f.count; ++j) {
        ASSERT_GE(f.rule[j], 0) << s.name;
        ASSERT_LT(f.rule[j], rb.rule_count()) << s.name;
        EXPECT_GE(f.strength[j], 0.0);
        EXPECT_TRUE(seen.insert(f.rule[j]).second) << s.name << ": rule " << f.rule[j] << " listed twice";
        sum += f.strength[j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12) << s.name;
    }
  }
}

TEST(RuleBase, SparseFiringEqualsDenseStrengths) {
  std::mt19937_64 rng(11);
  for (const auto& s : shapes()) {
    const RuleBase rb(s.inputs);
    Firing f;
    const int trials = rb.rule_count() > 1000 ? 60 : 300;
    for (int trial = 0; trial < trials; ++trial) {
      const auto x = random_input(s.inputs, rng);
      rb.fire(x, f);
      const Eigen::VectorXd dense = dense_strengths(s.inputs, x);
      Eigen::VectorXd sparse = Eigen::VectorXd::Zero(rb.rule_count());
      for (int j = 0; j < f.count; ++j) sparse[f.rule[j]] += f.strength[j];
      for (int l = 0; l < rb.rule_count(); ++l) {
        // Every rule with a non-zero dense strength must be listed.
        if (dense[l] > 0.0) {
          const bool listed = std::find(f.rule.begin(), f.rule.begin() + f.count, l) != f.rule.begin() + f.count;
          EXPECT_TRUE(listed) << s.name << ": rule " << l << " has dense strength " << dense[l]
                              << " but was not fired";
        }
        ASSERT_NEAR(sparse[l], dense[l], 1e-12) << s.name << ", rule " << l;
      }
    }
  }
}

TEST(RuleBase, SparseEvaluateEqualsDenseEvaluate) {
  std::mt19937_64 rng(13);
  for (const auto& s : shapes()) {
    const RuleBase rb(s.inputs);
    Firing f;
    const int trials = rb.rule_count() > 1000 ? 60 : 300;
    for (int trial = 0; trial < trials; ++trial) {
      const auto x = random_input(s.inputs, rng);
      const Eigen::VectorXd w = random_params(rb.rule_count(), rng);
      rb.fire(x, f);
      const double dense = dense_evaluate(w, dense_strengths(s.inputs, x));
      EXPECT_NEAR(evaluate(w, f), dense, 1e-12) << s.name;
    }
  }
}

TEST(RuleBase, AddScaledTouchesOnlyFiringRules) {
  const RuleBase rb(shapes()[2].inputs);
  Firing f;
  const double x[] = {0.25, -0.5, 12.25};
  rb.fire(x, f);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rb.rule_count());
  add_scaled(w, f, 2.0);
  const Eigen::VectorXd dense = dense_strengths(rb.inputs(), x);
  for (int l = 0; l < rb.rule_count(); ++l) EXPECT_NEAR(w[l], 2.0 * dense[l], 1e-15) << "rule " << l;
}

TEST(RuleBase, NaNInputThrowsDomainError) {
  const RuleBase rb(shapes()[2].inputs);
  Firing f;
  const double x[] = {0.5, std::numeric_limits<double>::quiet_NaN(), 11.0};
  EXPECT_THROW(rb.fire(x, f), std::domain_error);
}

TEST(RuleBase, InvalidConstructorArgumentsThrow) {
  EXPECT_THROW(RuleBase(std::vector<FuzzyPartition>{}), std::invalid_argument);
  EXPECT_THROW(RuleBase(std::vector<FuzzyPartition>(kMaxInputs + 1, FuzzyPartition(0.0, 1.0, 2))),
               std::invalid_argument);
  EXPECT_NO_THROW(RuleBase(std::vector<FuzzyPartition>(kMaxInputs, FuzzyPartition(0.0, 1.0, 2))));
  // 8 inputs x 20 MFs = 2.56e10 rules > 2^31.
  EXPECT_THROW(RuleBase(std::vector<FuzzyPartition>(8, FuzzyPartition(0.0, 1.0, 20))), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::facl
