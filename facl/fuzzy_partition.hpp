#pragma once
// A fuzzy partition of one input: K evenly spaced triangular membership functions over [lo, hi]
// (docs/design.md 1.1). Centres c_k = lo + k (hi - lo)/(K - 1), half-width one spacing. The input is
// clamped to the range first, so the end triangles act as shoulders. The memberships of one input
// sum to 1 and at most two adjacent ones are non-zero.
#include <cstdint>
#include <string>

namespace tdswitch::facl {

// The two membership functions an input can fire: `lower` and `lower + 1`, with degrees
// (1 - upper_degree) and upper_degree.
struct Fuzzified {
  int lower;
  double upper_degree;
};

class FuzzyPartition final {
 public:
  // Throws std::invalid_argument unless lo < hi, both finite, count >= 2, and the spacing
  // (hi - lo) / (count - 1) and its inverse are finite.
  FuzzyPartition(double lo, double hi, int count);

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  int count() const { return count_; }
  double centre(int k) const { return lo_ + k * spacing_; }

  // Hot path: no allocation, no branch beyond the clamp. Throws std::domain_error on NaN.
  Fuzzified fuzzify(double x) const {
    if (x != x) throw_nan();
    double s = (x - lo_) * inv_spacing_;
    s = s < 0.0 ? 0.0 : (s > last_ ? last_ : s);
    int k = static_cast<int>(s);
    if (k > count_ - 2) k = count_ - 2;  // x == hi: the top MF fires fully as `lower + 1`
    return {k, s - k};
  }

  // Membership degree of function k at x (the reference definition, used by tests and the dense
  // reference inference).
  double membership(int k, double x) const;

  bool operator==(const FuzzyPartition&) const = default;

 private:
  [[noreturn]] static void throw_nan();

  double lo_;
  double hi_;
  int count_;
  double spacing_;
  double inv_spacing_;
  double last_;  // count - 1, as a double
};

}  // namespace tdswitch::facl
