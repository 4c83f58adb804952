#pragma once
// The antecedents of a Takagi-Sugeno system: one fuzzy partition per input, one rule per
// combination of membership functions (L = prod K_i), rule index mixed-radix with the first input
// fastest (docs/design.md 1.2).
//
// Firing strength (3): phi_l = prod_i mu_i(x_i) / sum_l prod_i mu_i(x_i). With these partitions the
// memberships of each input sum to 1, so the denominator is 1 and at most 2^n rules fire: `fire`
// enumerates exactly those 2^n (some may have strength 0 at a centre) and never touches the rest.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "facl/fuzzy_partition.hpp"

namespace tdswitch::facl {

inline constexpr int kMaxInputs = 8;
inline constexpr int kMaxFiring = 1 << kMaxInputs;

// The rules that fire for one input vector. Fixed size: filling it never allocates.
struct Firing {
  int count = 0;
  std::array<std::int32_t, kMaxFiring> rule{};
  std::array<double, kMaxFiring> strength{};
};

class RuleBase final {
 public:
  // Throws std::invalid_argument for no inputs, more than kMaxInputs, or over 2^31 rules.
  explicit RuleBase(std::vector<FuzzyPartition> inputs);

  int input_count() const { return static_cast<int>(inputs_.size()); }
  int rule_count() const { return rule_count_; }
  const std::vector<FuzzyPartition>& inputs() const { return inputs_; }

  // Hot path. `x` has input_count() values; throws std::domain_error on NaN.
  void fire(std::span<const double> x, Firing& out) const;

  bool operator==(const RuleBase&) const = default;

 private:
  std::vector<FuzzyPartition> inputs_;
  std::vector<std::int32_t> stride_;
  int rule_count_ = 0;
};

// u = sum_l phi_l w_l over the firing rules: (1) for the actor, (5)/(6) for the critic. Four
// partial sums break the add-latency chain (the firing count is a power of two).
inline double evaluate(const Eigen::VectorXd& w, const Firing& f) {
  const double* wp = w.data();
  if (f.count < 4) {
    double sum = 0.0;
    for (int j = 0; j < f.count; ++j) sum += f.strength[j] * wp[f.rule[j]];
    return sum;
  }
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (int j = 0; j < f.count; j += 4) {
    s0 += f.strength[j] * wp[f.rule[j]];
    s1 += f.strength[j + 1] * wp[f.rule[j + 1]];
    s2 += f.strength[j + 2] * wp[f.rule[j + 2]];
    s3 += f.strength[j + 3] * wp[f.rule[j + 3]];
  }
  return (s0 + s1) + (s2 + s3);
}

// w_l += scale * phi_l over the firing rules: the common shape of updates (4) and (8).
inline void add_scaled(Eigen::VectorXd& w, const Firing& f, double scale) {
  for (int j = 0; j < f.count; ++j) w[f.rule[j]] += scale * f.strength[j];
}

}  // namespace tdswitch::facl
