#pragma once
// Progress of a long run on stderr: episodes, rate, ETA and success ratios; a live line on a
// terminal, a plain line every few seconds otherwise. With exchanges (the deployed phase, whose
// steps are DDS exchanges) the rate is exchanges/s. `first` is where a resumed run starts: rates
// and the ETA count only what this process played.
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "plant/episode_driver.hpp"

namespace tdswitch::experiments {

class Progress final {
 public:
  Progress(std::string label, int total, std::vector<std::string> agent_names, bool quiet = false, int first = 0);
  void update(int done, std::span<const plant::EpisodeRecord> last);
  void set_exchanges(std::uint64_t exchanges) { exchanges_ = exchanges; }
  void finish(int done, std::span<const plant::EpisodeRecord> last);

 private:
  void print(int done, std::span<const plant::EpisodeRecord> last, bool final);
  using Clock = std::chrono::steady_clock;
  std::string label_;
  int total_;
  int first_;
  std::uint64_t exchanges_ = 0;
  std::vector<std::string> agent_names_;
  bool quiet_;
  bool live_;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

}  // namespace tdswitch::experiments
