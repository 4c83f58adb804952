#include "plant/environment.hpp"

#include <algorithm>
#include <stdexcept>

#include "facl/random.hpp"

namespace tdswitch::plant {

EnvironmentSchedule::EnvironmentSchedule(Environment initial, std::vector<EnvChange> changes)
    : changes_(std::move(changes)) {
  segments_.push_back(std::move(initial));
  int last = 1;
  for (const auto& c : changes_) {
    if (c.episode <= last)
      throw std::invalid_argument("environment schedule: change at episode " + std::to_string(c.episode) +
                                  " must come after episode " + std::to_string(last));
    last = c.episode;
    Environment next = segments_.back();
    for (const auto& [name, value] : c.set) next.set(name, value);
    segments_.push_back(std::move(next));
  }
}

EnvironmentSchedule EnvironmentSchedule::fixed(Environment initial, std::vector<EnvChange> changes) {
  return EnvironmentSchedule(std::move(initial), std::move(changes));
}

EnvironmentSchedule EnvironmentSchedule::random(Environment initial, int every,
                                                const std::vector<ParameterRange>& ranges,
                                                std::uint64_t seed, int episodes) {
  if (every < 1) throw std::invalid_argument("environment schedule: change period must be >= 1");
  facl::Rng rng(seed);
  std::vector<EnvChange> changes;
  for (int e = 1 + every; e <= episodes; e += every) {
    EnvChange c{e, {}};
    for (const auto& r : ranges) c.set.emplace_back(r.name, std::uniform_real_distribution<double>(r.lo, r.hi)(rng));
    changes.push_back(std::move(c));
  }
  return EnvironmentSchedule(std::move(initial), std::move(changes));
}

const Environment& EnvironmentSchedule::at(int episode) const {
  const auto it = std::upper_bound(changes_.begin(), changes_.end(), episode,
                                   [](int e, const EnvChange& c) { return e < c.episode; });
  return segments_[static_cast<size_t>(it - changes_.begin())];
}

bool EnvironmentSchedule::changes_at(int episode) const {
  return std::any_of(changes_.begin(), changes_.end(), [&](const EnvChange& c) { return c.episode == episode; });
}

}  // namespace tdswitch::plant
