#include "facl/rule_base.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace tdswitch::facl {

RuleBase::RuleBase(std::vector<FuzzyPartition> inputs) : inputs_(std::move(inputs)) {
  if (inputs_.empty()) throw std::invalid_argument("rule base: no inputs");
  if (inputs_.size() > static_cast<size_t>(kMaxInputs))
    throw std::invalid_argument("rule base: " + std::to_string(inputs_.size()) +
                                " inputs; at most " + std::to_string(kMaxInputs) + " are supported");
  std::int64_t rules = 1;
  for (const auto& p : inputs_) {
    stride_.push_back(static_cast<std::int32_t>(rules));
    rules *= p.count();
    if (rules > std::numeric_limits<std::int32_t>::max())
      throw std::invalid_argument("rule base: more than 2^31 rules");
  }
  rule_count_ = static_cast<int>(rules);
}

void RuleBase::fire(std::span<const double> x, Firing& out) const {
  // Expand the 2 firing memberships of each input into the 2^n firing rules, doubling the list
  // once per input: rule indices add stride * k, strengths multiply.
  out.count = 1;
  out.rule[0] = 0;
  out.strength[0] = 1.0;
  const int n = input_count();
  for (int i = 0; i < n; ++i) {
    const Fuzzified m = inputs_[i].fuzzify(x[i]);
    const std::int32_t base = m.lower * stride_[i];
    const std::int32_t step = stride_[i];
    const double up = m.upper_degree;
    const double down = 1.0 - up;
    const int c = out.count;
    for (int j = 0; j < c; ++j) {
      const double s = out.strength[j];
      out.rule[j + c] = out.rule[j] + base + step;
      out.strength[j + c] = s * up;
      out.rule[j] += base;
      out.strength[j] = s * down;
    }
    out.count = 2 * c;
  }
}

}  // namespace tdswitch::facl
