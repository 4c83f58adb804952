#include "controllers/span_review.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace tdswitch::controllers {

SpanReview::SpanReview(const SpanReviewParams& params) : params_(params) {
  if (params.before < 1) throw std::invalid_argument("LLP span review: 'before' must be >= 1 episode");
  if (params.after < 0) throw std::invalid_argument("LLP span review: 'after' must be >= 0 episodes");
  if (!(params.margin >= 0.0)) throw std::invalid_argument("LLP span review: the margin must be >= 0");
}

double SpanReview::mean(const std::deque<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double SpanReview::median(const std::deque<double>& v) {
  std::vector<double> x(v.begin(), v.end());
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  if (x.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(x.begin(), mid));
}

bool SpanReview::first_episodes_fail() {
  if (!params_.fallback || first_checked_ || first_count_ != params_.after) return false;
  first_checked_ = true;  // the span's own first learning episodes, judged once, against the level
  return first_sum_ / first_count_ < median(at_start_) - params_.margin;
}

void SpanReview::clear_span_measures() {
  first_sum_ = 0.0;
  first_count_ = 0;
  last_learning_.clear();
}

bool SpanReview::last_episodes_fail() {
  return params_.during && static_cast<int>(last_learning_.size()) == params_.after &&
         mean(last_learning_) < first_sum_ / first_count_ - params_.margin;
}

SpanReview::Verdict SpanReview::start(bool learning) {
  if (!enabled()) return Verdict::kNone;
  if (learning) {
    if (pending_) {  // learning again before the verdict: one longer span
      after_sum_ = 0.0;
      after_count_ = 0;
      // (the last learning episodes are kept only after the first `after`: never both at once)
      const bool first_fail = first_episodes_fail();
      if (!first_fail && !last_episodes_fail()) return Verdict::kNone;
      clear_span_measures();  // back to the span's start (or the first weights); the span goes on from there
      recent_ = at_start_;
      ++undone_;
      return first_fail ? Verdict::kToFirst : Verdict::kUndo;  // only `fallback` judges the first episodes
    }
    if (static_cast<int>(recent_.size()) < params_.before) return Verdict::kNone;
    pending_ = true;
    first_checked_ = false;
    at_start_ = recent_;
    clear_span_measures();
    after_sum_ = 0.0;
    after_count_ = 0;
    return Verdict::kSnapshot;
  }
  if (!pending_ || after_count_ < params_.after) return Verdict::kNone;
  pending_ = false;
  if (after_sum_ / after_count_ < mean(at_start_) - params_.margin) {
    recent_ = at_start_;  // the returns of the weights restored
    ++undone_;
    return Verdict::kUndo;
  }
  ++kept_;
  return Verdict::kKeep;
}

void SpanReview::finish(bool learned, double episode_return) {
  if (!enabled()) return;
  if (learned) {
    if (!pending_ || !(params_.during || params_.fallback)) return;
    if (first_count_ < params_.after) {
      first_sum_ += episode_return;
      ++first_count_;
    } else if (params_.during) {
      last_learning_.push_back(episode_return);
      if (static_cast<int>(last_learning_.size()) > params_.after) last_learning_.pop_front();
    }
    return;
  }
  recent_.push_back(episode_return);
  if (static_cast<int>(recent_.size()) > params_.before) recent_.pop_front();
  if (pending_) {
    after_sum_ += episode_return;
    ++after_count_;
  }
}

void SpanReview::forget() {
  recent_.clear();
  at_start_.clear();
  clear_span_measures();
  pending_ = false;
  first_checked_ = false;
  after_sum_ = 0.0;
  after_count_ = 0;
}

void SpanReview::save_state(facl::StateWriter& out) const {
  out.put_doubles(std::vector<double>(recent_.begin(), recent_.end()));
  out.put_doubles(std::vector<double>(at_start_.begin(), at_start_.end()));
  out.put(first_sum_);
  out.put<std::int32_t>(first_count_);
  out.put_doubles(std::vector<double>(last_learning_.begin(), last_learning_.end()));
  out.put<std::uint8_t>(pending_ ? 1 : 0);
  out.put<std::uint8_t>(first_checked_ ? 1 : 0);
  out.put(after_sum_);
  out.put<std::int32_t>(after_count_);
  out.put(kept_);
  out.put(undone_);
}

void SpanReview::load_state(facl::StateReader& in) {
  auto ring = [&](const char* what, int keeps) {
    const std::vector<double> v = in.get_doubles();
    if (static_cast<int>(v.size()) > keeps) in.fail(std::string("span review: more ") + what + " returns than it keeps");
    return std::deque<double>(v.begin(), v.end());
  };
  recent_ = ring("recent", params_.before);
  at_start_ = ring("span-start", params_.before);
  first_sum_ = in.get<double>();
  first_count_ = in.get<std::int32_t>();
  if (first_count_ < 0 || first_count_ > params_.after) in.fail("span review: a bad count of first learning returns");
  last_learning_ = ring("last learning", params_.after);
  pending_ = in.get<std::uint8_t>() != 0;
  first_checked_ = in.get<std::uint8_t>() != 0;
  after_sum_ = in.get<double>();
  after_count_ = in.get<std::int32_t>();
  kept_ = in.get<std::int64_t>();
  undone_ = in.get<std::int64_t>();
  if (after_count_ < 0 || kept_ < 0 || undone_ < 0) in.fail("span review: a negative count");
  if (pending_ && static_cast<int>(at_start_.size()) != params_.before)
    in.fail("span review: a pending span without its level");
}

}  // namespace tdswitch::controllers
