#pragma once
// Change-detector baselines (docs/design.md 4.7): the yardsticks for any learned
// switch. Each detector watches one scalar per episode (the TD std, raw or standardised by the LLP's
// calibration) and raises an alarm; DetectorSwitch turns learning on for a span when it does.
//
// Calibration: greedy episodes of the pretrained LLP in the nominal environment give the per-episode
// TD statistics the switch unit sees; their robust location and spread standardise the stream,
//   z_e = (sigma_e - std_median) / std_spread,
// so that one setting of k, h, delta, lambda serves every LLP (TD scales differ 8x across LLPs,
// docs/design.md 6.6).
//
// Detectors (x_e the scalar of episode e, all state restarted by reset()):
//   ScaledThresholdDetector  x = sigma_e. f_e = lambda f_e-1 + (1 - lambda) x_e (f_1 = x_1);
//                            alarm iff f_e > k * std_median. Statistic f_e.
//   CusumDetector            x = z_e. One-sided upper CUSUM (Page 1954):
//                            S_0 = 0, S_e = max(0, S_e-1 + x_e - k); alarm iff S_e > h. Statistic S_e.
//                            k, the drift (allowance), in units of the spread; h the decision interval.
//   PageHinkleyDetector      x = z_e. Two-sided Page-Hinkley test (Page 1954, Hinkley 1971; in the form
//                            of Gama et al. 2013, "On evaluating stream learning algorithms", and
//                            river's PageHinkley without fading): xbar_e the running mean of x_1..x_e,
//                              U_e = sum_t<=e (x_t - xbar_t - delta),  alarm up   iff U_e - min_t<=e U_t > lambda,
//                              L_e = sum_t<=e (x_t - xbar_t + delta),  alarm down iff max_t<=e L_t - L_e > lambda.
//                            Statistic: the larger of the two. Its reference is the running mean, so
//                            it reacts to a change of level, not to a level: a stream that stays high
//                            after a reset raises no alarm again (unlike CUSUM and the threshold).
//   AdwinDetector            x = sigma_e (raw: ADWIN needs no scale; or, with adwin_scaled,
//                            sigma_e / std_median). ADWIN (Bifet & Gavalda 2007,
//                            "Learning from time-changing data with adaptive windowing"), the
//                            variance-based (Bernstein) cut bound as in MOA's and river's ADWIN:
//                            window W of the last n values; for every split W = W0 . W1 (W0 older,
//                            n0, n1 >= kAdwinMinSub values each),
//                              1/m' = 1/(n0 - kAdwinMinSub + 1) + 1/(n1 - kAdwinMinSub + 1),
//                              delta' = delta / (2 ln n),  v = variance of W (divided by n),
//                              eps = sqrt(2 v ln(1/delta') / m') + 2/3 ln(1/delta') / m',
//                            cut iff |mean(W0) - mean(W1)| > eps: drop W0, check again; alarm iff a
//                            cut happened. The 2/3 term assumes values in [0, 1], which raw TD stds
//                            are in practice; it is also why ADWIN on raw stds of ~0.03 is slow. Exact: every split is checked at every update, O(n), with n
//                            at most max_window (the oldest value leaves a full window, which an
//                            exponential histogram would instead compress). Statistic: n.
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "facl/td_stats.hpp"
#include "switch/learning_switch.hpp"

namespace tdswitch::learning_switch {

// Robust location and spread of the per-episode TD statistics seen in calibration: the median, and
// 1.4826 x the median absolute deviation (the normal-consistent MAD), floored at kSpreadFloor x
// std_median so that it is never 0 (the TD mean's median may be ~0, so the std's median, the TD
// scale, sets the floor of both).
inline constexpr double kMadToSigma = 1.4826;
inline constexpr double kSpreadFloor = 0.05;

// The median of `v` (the mean of the two middle values for an even count); throws
// std::invalid_argument when v is empty.
double median_of(std::vector<double> v);
// Throws std::invalid_argument when `td` is empty or the median TD std is not > 0.
TdCalibration calibrate_td(std::span<const facl::TdSummary> td);

// One scalar per episode in, an alarm out.
class DriftDetector {
 public:
  virtual ~DriftDetector() = default;
  virtual bool update(double x) = 0;  // true: an alarm at this value
  virtual void reset() = 0;           // restart from scratch (re-arm)
  virtual double statistic() const = 0;
  // For a checkpoint; a detector that cannot be saved refuses rather than resume wrong.
  virtual void save_state(facl::StateWriter&) const { throw std::logic_error("this detector cannot be checkpointed"); }
  virtual void load_state(facl::StateReader&) { throw std::logic_error("this detector cannot be checkpointed"); }
};

class ScaledThresholdDetector final : public DriftDetector {
 public:
  // Alarm iff the filtered value exceeds k * median; `filter` is lambda (0 = unfiltered).
  ScaledThresholdDetector(double k, double median, double filter) : level_(k * median), filter_(filter) {}
  bool update(double x) override;
  void reset() override { started_ = false; f_ = 0.0; }
  double statistic() const override { return f_; }
  double level() const { return level_; }
  void save_state(facl::StateWriter& out) const override {
    out.put(started_);
    out.put(f_);
  }
  void load_state(facl::StateReader& in) override {
    started_ = in.get<bool>();
    f_ = in.get<double>();
  }

 private:
  double level_, filter_;
  bool started_ = false;
  double f_ = 0.0;
};

class CusumDetector final : public DriftDetector {
 public:
  CusumDetector(double k, double h) : k_(k), h_(h) {}
  bool update(double x) override;
  void reset() override { s_ = 0.0; }
  double statistic() const override { return s_; }
  void save_state(facl::StateWriter& out) const override { out.put(s_); }
  void load_state(facl::StateReader& in) override { s_ = in.get<double>(); }

 private:
  double k_, h_;
  double s_ = 0.0;
};

class PageHinkleyDetector final : public DriftDetector {
 public:
  PageHinkleyDetector(double delta, double lambda) : delta_(delta), lambda_(lambda) {}
  bool update(double x) override;
  void reset() override {
    n_ = 0;
    mean_ = up_ = down_ = stat_ = 0.0;
    up_min_ = std::numeric_limits<double>::infinity();
    down_max_ = -std::numeric_limits<double>::infinity();
  }
  double statistic() const override { return stat_; }
  void save_state(facl::StateWriter& out) const override {
    out.put(n_);
    for (const double x : {mean_, up_, down_, stat_, up_min_, down_max_}) out.put(x);
  }
  void load_state(facl::StateReader& in) override {
    n_ = in.get<std::int64_t>();
    for (double* x : {&mean_, &up_, &down_, &stat_, &up_min_, &down_max_}) *x = in.get<double>();
  }

 private:
  double delta_, lambda_;
  std::int64_t n_ = 0;
  double mean_ = 0.0;
  double up_ = 0.0, down_ = 0.0, stat_ = 0.0;
  double up_min_ = std::numeric_limits<double>::infinity();  // min and max over t = 1..e (not t = 0)
  double down_max_ = -std::numeric_limits<double>::infinity();
};

inline constexpr int kAdwinMinSub = 5;        // smallest sub-window of a split (MOA, river)
inline constexpr int kAdwinMaxWindow = 2000;  // values kept at most

class AdwinDetector final : public DriftDetector {
 public:
  explicit AdwinDetector(double delta, int max_window = kAdwinMaxWindow);
  bool update(double x) override;
  void reset() override { window_.clear(); }
  double statistic() const override { return static_cast<double>(window_.size()); }
  size_t width() const { return window_.size(); }
  void save_state(facl::StateWriter& out) const override {
    out.put_doubles(std::vector<double>(window_.begin(), window_.end()));
  }
  void load_state(facl::StateReader& in) override {
    const auto v = in.get_doubles();
    window_.assign(v.begin(), v.end());
  }

 private:
  bool cut_once();  // drops the older part of the first split that differs; true if it did

  double delta_;
  size_t max_window_;
  std::deque<double> window_;
  std::vector<double> prefix_;  // scratch: prefix sums of the window, reused across updates
};

// A detector as a switch. Learning goes on for `span` episodes after an alarm. During the span the
// detector is frozen (the span's exploration inflates the TDs, which would re-trigger it); when the
// span ends it restarts from scratch, so that a policy still broken triggers it again. The detector
// sees x_e = (sigma_e - offset) / scale of each episode it is fed. Reward (18) as the other
// baselines; Decision.output = the detector's statistic.
class DetectorSwitch final : public SwitchPolicy {
 public:
  DetectorSwitch(std::unique_ptr<DriftDetector> detector, double offset, double scale, int span,
                 const SwitchParams& reward);
  Decision first_decision() override { return {false, 0.0}; }
  SwitchStep after_episode(const EpisodeSummary& episode, bool period_ends) override;
  const DriftDetector& detector() const { return *detector_; }
  void save_state(facl::StateWriter& out) const override {
    out.put(on_);
    out.put(left_);
    detector_->save_state(out);
  }
  void load_state(facl::StateReader& in) override {
    on_ = in.get<bool>();
    left_ = in.get<int>();
    detector_->load_state(in);
  }

 private:
  std::unique_ptr<DriftDetector> detector_;
  double offset_, scale_;
  int span_;
  SwitchParams reward_;
  bool on_ = false;  // learning in the episode being played
  int left_ = 0;     // span episodes still to play, the one being played included
};

struct DetectorParams {
  int span = 20;
  double scaled_threshold = 4.0;  // k of the scaled threshold, in units of std_median
  double filter = 0.0;            // the scaled threshold's exponential filter lambda
  double cusum_k = 2.0, cusum_h = 50.0;  // the config defaults (assembly/config.cpp says why)
  double ph_delta = 0.5, ph_lambda = 50.0;
  double adwin_delta = 0.002;
  bool adwin_scaled = false;  // ADWIN on sigma_e / std_median instead of the raw sigma_e
};

}  // namespace tdswitch::learning_switch
