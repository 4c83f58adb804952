#pragma once
// The schedule of a game's environment changes: a fixed list
// of changes at given episodes, or random changes every N episodes drawn from ranges (seeded).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "messages/environment.hpp"

namespace tdswitch::plant {

using msg::Environment;  // the vocabulary's (messages/environment.hpp): EpisodeStart carries it

struct EnvChange {
  int episode = 0;  // first episode (1-based) played in the changed environment
  std::vector<std::pair<std::string, double>> set;  // the parameters that change; others are kept
};

struct ParameterRange {
  std::string name;
  double lo = 0.0;
  double hi = 0.0;
};

class EnvironmentSchedule final {
 public:
  // Changes must be in strictly increasing episode order, at episodes >= 2.
  static EnvironmentSchedule fixed(Environment initial, std::vector<EnvChange> changes);
  // A change at episodes 1 + k * every, for k >= 1, up to `episodes`; each change draws every
  // parameter in `ranges` uniformly.
  static EnvironmentSchedule random(Environment initial, int every, const std::vector<ParameterRange>& ranges,
                                    std::uint64_t seed, int episodes);

  const Environment& at(int episode) const;
  bool changes_at(int episode) const;
  const std::vector<EnvChange>& changes() const { return changes_; }
  const Environment& initial() const { return segments_.front(); }

 private:
  EnvironmentSchedule(Environment initial, std::vector<EnvChange> changes);
  std::vector<EnvChange> changes_;
  std::vector<Environment> segments_;  // segments_[i] is in force from changes_[i-1].episode on
};

}  // namespace tdswitch::plant
