#include "monitor/rate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tdswitch::monitor {

RateWindow::RateWindow(std::size_t window) : window_(window) {
  if (window_ == 0) throw std::invalid_argument("rate window: must be at least 1 period, got 0");
}

void RateWindow::add(std::int64_t t_ns) {
  if (have_last_) {
    if (t_ns <= last_ns_) return;
    periods_ns_.push_back(t_ns - last_ns_);
    if (periods_ns_.size() > window_) periods_ns_.pop_front();
  }
  last_ns_ = t_ns;
  have_last_ = true;
}

RateStats RateWindow::stats() const {
  RateStats s;
  s.periods = periods_ns_.size();
  if (s.periods == 0) return s;
  double sum = 0.0;
  for (const auto p : periods_ns_) sum += static_cast<double>(p) * 1e-9;
  const double mean = sum / static_cast<double>(s.periods);
  double squares = 0.0;
  for (const auto p : periods_ns_) squares += (static_cast<double>(p) * 1e-9 - mean) * (static_cast<double>(p) * 1e-9 - mean);
  const auto [lo, hi] = std::minmax_element(periods_ns_.begin(), periods_ns_.end());
  s.rate_hz = 1.0 / mean;
  s.min_s = static_cast<double>(*lo) * 1e-9;
  s.max_s = static_cast<double>(*hi) * 1e-9;
  s.std_s = std::sqrt(squares / static_cast<double>(s.periods));
  return s;
}

}  // namespace tdswitch::monitor
