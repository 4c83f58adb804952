#pragma once
// Undoes a learning span that left the LLP worse than it was before the span.
//
// Whatever switch decides when the LLP learns, it cannot see in advance whether a span of learning
// will help: on some LLPs learning where the agent still succeeds breaks it (issue 24's collapses).
// The review judges each span afterwards, on the agent's own greedy return: the mean over the
// `after` greedy episodes that follow the span against the mean over the `before` greedy episodes
// that preceded it. A span whose after-mean falls more than `margin` below the before-mean is
// undone: the agent goes back to the weights it had when the span began. Learning again before the
// verdict makes one longer span. A span with fewer than `before` greedy episodes behind it is not
// reviewed (there is no level to hold). `after` = 0 keeps every span.
//
// A learning episode's return says as much about its exploration noise as about the weights, so it
// is never held to the greedy level (tried: spans that were adapting were undone over and over,
// docs/results/notes/outcome-switch-rounds.md, fourth round). With `during`, a span that goes on is compared with
// itself instead: the mean return of its last `after` learning episodes against that of its first
// `after`, both exploring. Fallen by more than `margin`, the weights of the span's start come back
// and learning goes on from them (a span that never ends can otherwise never be judged).
//
// With `fallback`, a span goes on from the current weights (adaptation carries over), but if the
// mean of its first `after` learning episodes falls more than `margin` below the level (here the
// median of the `before` greedy returns, which a failure or two that started the span does not drag
// down), it goes back to the agent's first weights (the deployed LLP) and learns on from those
// (judged once per span). Deployed runs turn it on (llp.review_fallback_in, assembly/parameters.cpp).
//
// (A `restart` from the first weights and greedy probes that judged a span that goes on were tried
// and removed: docs/results/removed-variants.md.)
//
// Pure bookkeeping on returns: the agent owns the weights and acts on the verdicts.
#include <cstdint>
#include <deque>

#include "facl/checkpoint.hpp"

namespace tdswitch::controllers {

struct SpanReviewParams {
  int before = 10;      // greedy episodes before a span: the level it must hold
  int after = 0;        // greedy episodes after it that judge it; 0: no review
  double margin = 1.5;  // return units the after-mean may fall below the before-mean
  bool during = false;  // also judge a span that goes on: its last learning episodes against its first
  bool fallback = false;  // spans learn from the current weights; if their first learning episodes fall below the level, from the first weights
};

class SpanReview final {
 public:
  enum class Verdict { kNone, kSnapshot, kKeep, kUndo, kToFirst };

  explicit SpanReview(const SpanReviewParams& params);

  bool enabled() const { return params_.after > 0; }
  bool keeps_first() const { return enabled() && params_.fallback; }  // the agent keeps its first weights
  // At the start of every episode, whether the agent learns in it. kSnapshot: a reviewed span
  // begins, save the weights; kUndo: the last span failed its review, restore them; kToFirst
  // (`fallback`): the span's first learning episodes fell below the level, go on from the first weights.
  Verdict start(bool learning);
  // At the end of every episode: whether the agent learned in it, and its return.
  void finish(bool learned, double episode_return);
  // New weights from outside (a reset): the level and any pending span no longer apply.
  void forget();

  std::int64_t kept() const { return kept_; }
  std::int64_t undone() const { return undone_; }
  bool pending() const { return pending_; }

  void save_state(facl::StateWriter& out) const;
  void load_state(facl::StateReader& in);

 private:
  static double mean(const std::deque<double>& v);
  static double median(const std::deque<double>& v);
  bool first_episodes_fail();  // `fallback`: the span's first learning episodes, judged once
  bool last_episodes_fail();   // `during`: its last learning episodes against its first
  void clear_span_measures();  // the measures of the pending span, at its start and when it goes back to it

  SpanReviewParams params_;
  std::deque<double> recent_;    // the last `before` greedy returns
  std::deque<double> at_start_;  // recent_ when the pending span began: restored with the weights
  double first_sum_ = 0.0;  // `during`: the sum of the pending span's first `after` learning returns ...
  int first_count_ = 0;
  std::deque<double> last_learning_;  // ... and its last `after` after those
  bool pending_ = false;         // a span began and has no verdict yet
  bool first_checked_ = false;  // `fallback`: the pending span's first learning episodes were judged
  double after_sum_ = 0.0;
  int after_count_ = 0;
  std::int64_t kept_ = 0;
  std::int64_t undone_ = 0;
};

}  // namespace tdswitch::controllers
