#pragma once
// Statistics of the temporal differences of one episode: mean (16) and sample standard deviation
// (17), accumulated online (Welford) so that no TD vector is stored.
#include <cmath>
#include <cstdint>

namespace tdswitch::facl {

struct TdSummary {
  double mean = 0.0;
  double std = 0.0;  // 0 when fewer than 2 TDs
  std::int64_t count = 0;
};

class TdStats final {
 public:
  void clear() { *this = TdStats{}; }
  void add(double delta) {
    ++count_;
    const double d = delta - mean_;
    mean_ += d / static_cast<double>(count_);
    m2_ += d * (delta - mean_);
  }
  TdSummary summary() const {
    return {mean_, count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_ - 1)) : 0.0, count_};
  }

 private:
  std::int64_t count_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

}  // namespace tdswitch::facl
