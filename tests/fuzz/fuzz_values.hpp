#pragma once
// Values the fuzz targets draw from their input (tests/<folder>/*_fuzz.cpp).
#include <cstdint>
#include <cstring>

#include "fuzz/FuzzedDataProvider.h"

namespace tdswitch::fuzz {

// A double as raw bits (NaN, infinities and subnormals included), any finite value, or an ordinary
// one in [lo, hi], one of the three each time.
inline double draw_double(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange(0, 2)) {
    case 0: {
      const auto bits = in.ConsumeIntegral<std::uint64_t>();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    case 1: return in.ConsumeFloatingPoint<double>();
    default: return in.ConsumeFloatingPointInRange(lo, hi);
  }
}

}  // namespace tdswitch::fuzz
