#pragma once
// Statistics of the temporal differences of one episode: mean (16) and sample standard deviation
// (17), accumulated online so that no TD vector is stored. Sums are taken about the first TD (the
// shifted-data algorithm): as stable as Welford's for these magnitudes, without a division per step.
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
    if (count_ == 0) shift_ = delta;
    ++count_;
    const double d = delta - shift_;
    sum_ += d;
    sum_squares_ += d * d;
  }
  TdSummary summary() const {
    if (count_ == 0) return {};
    const double n = static_cast<double>(count_);
    const double mean = sum_ / n;
    const double variance = count_ > 1 ? std::fmax(0.0, (sum_squares_ - sum_ * mean) / (n - 1.0)) : 0.0;
    return {shift_ + mean, std::sqrt(variance), count_};
  }

 private:
  std::int64_t count_ = 0;
  double shift_ = 0.0;
  double sum_ = 0.0;
  double sum_squares_ = 0.0;
};

}  // namespace tdswitch::facl
