#pragma once
// The outcomes of the LLP's last k episodes: what an outcome-aware switch reads beside the TD
// statistics. A TD-only switch cannot tell a loud LLP that still succeeds (where learning only does
// harm) from a loud LLP that fails every episode (where only learning helps); the failure ratio can.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "facl/checkpoint.hpp"

namespace tdswitch::learning_switch {

class OutcomeWindow final {
 public:
  explicit OutcomeWindow(int k) : ring_(static_cast<std::size_t>(k), 0) {
    if (k < 1) throw std::invalid_argument("outcome window: k must be >= 1");
  }
  void add(bool success) {
    std::uint8_t& slot = ring_[next_];
    if (count_ == static_cast<int>(ring_.size())) failures_ -= slot;
    else ++count_;
    slot = success ? 0 : 1;
    failures_ += slot;
    next_ = (next_ + 1) % ring_.size();
  }
  void clear() { next_ = 0, count_ = 0, failures_ = 0; }
  // Failures over the episodes seen, at most the last k; 0 before the first.
  double failure_ratio() const { return count_ ? static_cast<double>(failures_) / count_ : 0.0; }
  double success_ratio() const { return 1.0 - failure_ratio(); }
  int size() const { return count_; }
  int capacity() const { return static_cast<int>(ring_.size()); }

  void save_state(facl::StateWriter& out) const {
    out.put_bytes(ring_);
    out.put(static_cast<std::int32_t>(next_));
    out.put(static_cast<std::int32_t>(count_));
  }
  void load_state(facl::StateReader& in) {
    const auto ring = in.get_bytes();
    if (ring.size() != ring_.size()) in.fail("the outcome window's state has another length");
    ring_.assign(ring.begin(), ring.end());
    next_ = static_cast<std::size_t>(in.get<std::int32_t>());
    count_ = in.get<std::int32_t>();
    if (next_ >= ring_.size() || count_ < 0 || count_ > capacity()) in.fail("the outcome window's state is corrupt");
    failures_ = 0;
    for (int i = 0; i < count_; ++i) failures_ += ring_[(next_ + ring_.size() - 1 - i) % ring_.size()];
  }

 private:
  std::vector<std::uint8_t> ring_;  // 1 = failure
  std::size_t next_ = 0;
  int count_ = 0;
  int failures_ = 0;
};

}  // namespace tdswitch::learning_switch
