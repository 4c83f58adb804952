#pragma once
// The antecedents of a Takagi-Sugeno system: one fuzzy partition per input, one rule per
// combination of membership functions (L = prod K_i), rule index mixed-radix with the first input
// fastest (SPEC section 1).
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

// u = sum_l phi_l w_l over the firing rules: (1) for the actor, (5)/(6) for the critic.
inline double evaluate(const Eigen::VectorXd& w, const Firing& f) {
  double sum = 0.0;
  for (int j = 0; j < f.count; ++j) sum += f.strength[j] * w[f.rule[j]];
  return sum;
}

// w_l += scale * phi_l over the firing rules: the common shape of updates (4) and (8).
inline void add_scaled(Eigen::VectorXd& w, const Firing& f, double scale) {
  for (int j = 0; j < f.count; ++j) w[f.rule[j]] += scale * f.strength[j];
}

}  // namespace tdswitch::facl
