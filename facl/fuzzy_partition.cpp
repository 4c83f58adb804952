#include "facl/fuzzy_partition.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tdswitch::facl {
namespace {

// A bound as the message quotes it: shortest round-trip digits (std::to_string writes 1e306 with
// 307 digits, and 1e-9 as 0.000000).
std::string number(double x) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
}

}  // namespace

FuzzyPartition::FuzzyPartition(double lo, double hi, int count)
    : lo_(lo), hi_(hi), count_(count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw std::invalid_argument("fuzzy partition: range [" + number(lo) + ", " + number(hi) + "] must be finite with lo < hi");
  if (count < 2)
    throw std::invalid_argument("fuzzy partition: " + std::to_string(count) +
                                " membership functions; at least 2 are needed");
  spacing_ = (hi - lo) / (count - 1);
  inv_spacing_ = 1.0 / spacing_;
  // hi - lo can overflow (-1e308, 1e308) and 1 / spacing can (a subnormal spacing): fuzzify would
  // then compute inf * 0 = NaN and cast it to int.
  if (!std::isfinite(spacing_) || !std::isfinite(inv_spacing_) || !(spacing_ > 0.0))
    throw std::invalid_argument("fuzzy partition: range [" + number(lo) + ", " + number(hi) + "] with " +
                                std::to_string(count) + " membership functions has no representable spacing");
  last_ = count - 1;
}

double FuzzyPartition::membership(int k, double x) const {
  if (std::isnan(x)) throw_nan();
  // Measured on the same scaled coordinate as fuzzify(), so that both agree to the last bit and an
  // input on a centre never gives its neighbours a rounding-error membership.
  const double s = (std::fmin(std::fmax(x, lo_), hi_) - lo_) * inv_spacing_;
  const double distance = std::fabs(s - k);
  return distance >= 1.0 ? 0.0 : 1.0 - distance;
}

void FuzzyPartition::throw_nan() {
  throw std::domain_error("fuzzy partition: input is NaN");
}

}  // namespace tdswitch::facl
