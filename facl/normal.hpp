#pragma once
// Standard normal draws by the ziggurat method (Marsaglia and Tsang 2000, with Doornik's 2005
// wedge test), 256 layers. std::normal_distribution costs about 20 ns a draw; exploration noise is
// drawn once per learning step, so this is ~4x cheaper on the FACL hot path. Deterministic: one
// 64-bit draw of the generator per attempt (99% of draws need exactly one).
#include <array>
#include <cmath>
#include <cstdint>

#include "facl/random.hpp"

namespace tdswitch::facl {

class ZigguratNormal final {
 public:
  ZigguratNormal();
  double operator()(Rng& rng) const {
    for (;;) {
      const std::uint64_t bits = rng();
      const int i = static_cast<int>(bits & 0xff);
      const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;  // in [-1, 1)
      if (std::fabs(u) < ratio_[i]) return u * x_[i];
      const double draw = slow_path(rng, i, u);
      if (draw == draw) return draw;  // NaN: rejected, try again
    }
  }

 private:
  double slow_path(Rng& rng, int layer, double u) const;
  std::array<double, 257> x_{};
  std::array<double, 256> ratio_{};
};

// One shared table; constructed on first use.
const ZigguratNormal& standard_normal();

}  // namespace tdswitch::facl
