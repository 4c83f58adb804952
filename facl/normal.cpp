#include "facl/normal.hpp"

#include <limits>

namespace tdswitch::facl {
namespace {

constexpr int kLayers = 256;
constexpr double kR = 3.6541528853610088;  // start of the tail
constexpr double kV = 0.00492867323399;    // area of every layer

double uniform_open(Rng& rng) {  // in (0, 1)
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace

ZigguratNormal::ZigguratNormal() {
  const double f = std::exp(-0.5 * kR * kR);
  x_[0] = kV / f;  // the base layer: a rectangle of width kV / f(r) holds it and the tail's area
  x_[1] = kR;
  for (int i = 1; i < kLayers - 1; ++i) x_[i + 1] = std::sqrt(-2.0 * std::log(kV / x_[i] + std::exp(-0.5 * x_[i] * x_[i])));
  x_[kLayers] = 0.0;
  for (int i = 0; i < kLayers; ++i) ratio_[i] = x_[i + 1] / x_[i];
}

double ZigguratNormal::slow_path(Rng& rng, int i, double u) const {
  if (i == 0) {  // the tail beyond r (Marsaglia 1964)
    double a, b;
    do {
      a = std::log(uniform_open(rng)) / kR;
      b = std::log(uniform_open(rng));
    } while (-2.0 * b < a * a);
    return u < 0.0 ? a - kR : kR - a;
  }
  const double x = u * x_[i];
  const double f0 = std::exp(-0.5 * (x_[i] * x_[i] - x * x));
  const double f1 = std::exp(-0.5 * (x_[i + 1] * x_[i + 1] - x * x));
  if (f1 + uniform_open(rng) * (f0 - f1) < 1.0) return x;
  return std::numeric_limits<double>::quiet_NaN();
}

const ZigguratNormal& standard_normal() {
  static const ZigguratNormal table;
  return table;
}

}  // namespace tdswitch::facl
