#include "switch/change_detectors.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tdswitch::learning_switch {

double median_of(std::vector<double> v) {
  if (v.empty()) throw std::invalid_argument("median of no values");
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<long>(mid));
  return 0.5 * (lower + upper);
}

namespace {
// 1.4826 x the median absolute deviation from `median`.
double mad_spread(const std::vector<double>& v, double median) {
  std::vector<double> dev;
  dev.reserve(v.size());
  for (const double x : v) dev.push_back(std::abs(x - median));
  return kMadToSigma * median_of(std::move(dev));
}
}  // namespace

TdCalibration calibrate_td(std::span<const facl::TdSummary> td) {
  if (td.empty()) throw std::invalid_argument("TD calibration: no episodes");
  std::vector<double> stds, means;
  for (const auto& t : td) {
    stds.push_back(t.std);
    means.push_back(t.mean);
  }
  TdCalibration c;
  c.std_median = median_of(stds);
  if (!(c.std_median > 0)) throw std::invalid_argument("TD calibration: the median TD std is not > 0");
  c.mean_median = median_of(means);
  const double floor = kSpreadFloor * c.std_median;
  c.std_spread = std::max(mad_spread(stds, c.std_median), floor);
  c.mean_spread = std::max(mad_spread(means, c.mean_median), floor);
  return c;
}

bool ScaledThresholdDetector::update(double x) {
  f_ = started_ ? filter_ * f_ + (1.0 - filter_) * x : x;
  started_ = true;
  return f_ > level_;
}

bool CusumDetector::update(double x) {
  s_ = std::max(0.0, s_ + x - k_);
  return s_ > h_;
}

bool PageHinkleyDetector::update(double x) {
  ++n_;
  mean_ += (x - mean_) / static_cast<double>(n_);
  up_ += x - mean_ - delta_;
  down_ += x - mean_ + delta_;
  up_min_ = std::min(up_min_, up_);
  down_max_ = std::max(down_max_, down_);
  stat_ = std::max(up_ - up_min_, down_max_ - down_);
  return stat_ > lambda_;
}

AdwinDetector::AdwinDetector(double delta, int max_window)
    : delta_(delta), max_window_(static_cast<size_t>(max_window)) {
  if (!(delta > 0 && delta < 1)) throw std::invalid_argument("ADWIN: delta must be in (0, 1)");
  if (max_window < 2 * kAdwinMinSub) throw std::invalid_argument("ADWIN: max_window too small");
  prefix_.reserve(max_window_ + 1);
}

bool AdwinDetector::update(double x) {
  if (window_.size() == max_window_) window_.pop_front();
  window_.push_back(x);
  bool cut = false;
  while (cut_once()) cut = true;
  return cut;
}

bool AdwinDetector::cut_once() {
  const size_t n = window_.size();
  if (n < 2 * static_cast<size_t>(kAdwinMinSub)) return false;
  prefix_.assign(1, 0.0);
  for (const double x : window_) prefix_.push_back(prefix_.back() + x);
  const double total = prefix_.back();
  const double mean = total / static_cast<double>(n);
  double squares = 0.0;
  for (const double x : window_) squares += (x - mean) * (x - mean);
  const double variance = squares / static_cast<double>(n);
  // ln(1/delta') with delta' = delta / (2 ln n): the union over the window's splits (MOA's dd).
  const double dd = std::log(2.0 * std::log(static_cast<double>(n)) / delta_);
  for (size_t n0 = kAdwinMinSub; n0 + kAdwinMinSub <= n; ++n0) {
    const size_t n1 = n - n0;
    const double inv_m = 1.0 / static_cast<double>(n0 - kAdwinMinSub + 1) +
                         1.0 / static_cast<double>(n1 - kAdwinMinSub + 1);
    const double eps = std::sqrt(2.0 * inv_m * variance * dd) + 2.0 / 3.0 * dd * inv_m;
    const double diff = prefix_[n0] / static_cast<double>(n0) - (total - prefix_[n0]) / static_cast<double>(n1);
    if (std::abs(diff) > eps) {
      window_.erase(window_.begin(), window_.begin() + static_cast<long>(n0));
      return true;
    }
  }
  return false;
}

DetectorSwitch::DetectorSwitch(std::unique_ptr<DriftDetector> detector, double offset, double scale, int span,
                               const SwitchParams& reward)
    : detector_(std::move(detector)), offset_(offset), scale_(scale), span_(span), reward_(reward) {
  assert(detector_);
  if (span < 1) throw std::invalid_argument("DetectorSwitch: the span must be >= 1");
  if (!(scale > 0)) throw std::invalid_argument("DetectorSwitch: the scale must be > 0");
}

SwitchStep DetectorSwitch::after_episode(const EpisodeSummary& episode, bool) {
  const facl::TdSummary& td = episode.td;
  const double reward = switch_reward(episode, on_, reward_);
  if (left_ > 0) {
    // A span episode: the detector does not see it. After the last one it restarts from scratch.
    if (--left_ == 0) detector_->reset();
  } else if (detector_->update((td.std - offset_) / scale_)) {
    left_ = span_;
  }
  on_ = left_ > 0;
  return {reward, {on_, detector_->statistic()}};
}

}  // namespace tdswitch::learning_switch
