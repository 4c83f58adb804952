#pragma once
// The statistics `tdswitch-monitor hz` prints, as `ros2 topic hz` does: over the last `window`
// periods between events, the average rate (1 / mean period) and the min, max and standard
// deviation of the periods. Timestamps are the writer's (source timestamps), so the monitor's own
// wake-up jitter does not enter.
#include <cstddef>
#include <cstdint>
#include <deque>

namespace tdswitch::monitor {

struct RateStats {
  std::size_t periods = 0;  // in the window
  double rate_hz = 0.0;
  double min_s = 0.0;
  double max_s = 0.0;
  double std_s = 0.0;
};

class RateWindow final {
 public:
  explicit RateWindow(std::size_t window);  // window >= 1 periods
  // An event at `t_ns`; an event not after the previous one is ignored (clock steps, duplicates).
  void add(std::int64_t t_ns);
  RateStats stats() const;  // periods == 0 until two events were seen

 private:
  std::size_t window_;
  std::int64_t last_ns_ = 0;
  bool have_last_ = false;
  std::deque<std::int64_t> periods_ns_;
};

}  // namespace tdswitch::monitor
