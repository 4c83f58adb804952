#include "experiments/history.hpp"

#include <algorithm>
#include <optional>

#include "experiments/segment_judgement.hpp"

namespace tdswitch::experiments {

void History::save_state(facl::StateWriter& out) const {
  for (size_t a = 0; a < learning.size(); ++a) {
    out.put_bytes(learning[a]);
    out.put_bytes(success[a]);
    out.put_doubles(std::vector<double>(success_ratio[a].begin(), success_ratio[a].end()));  // floats exactly
  }
}

void History::load_state(facl::StateReader& in, size_t episodes) {
  for (size_t a = 0; a < learning.size(); ++a) {
    learning[a] = in.get_bytes();
    success[a] = in.get_bytes();
    const auto ratio = in.get_doubles();
    success_ratio[a].assign(ratio.begin(), ratio.end());
    if (learning[a].size() != episodes || success[a].size() != episodes || ratio.size() != episodes)
      in.fail("the history holds " + std::to_string(learning[a].size()) + " episodes, the checkpoint is of episode " +
              std::to_string(episodes));
  }
}

void History::add(std::span<const plant::EpisodeRecord> records) {
  for (const auto& r : records) {
    learning[r.agent].push_back(r.learning_on);
    success[r.agent].push_back(r.success);
    success_ratio[r.agent].push_back(static_cast<float>(r.success_ratio));
  }
}

namespace {

// One agent's view of the segment [begin, end] (1-based episodes).
AgentChangeSummary agent_change_summary(const History& h, size_t a, int begin, int end) {
  AgentChangeSummary s;
  std::optional<int> dipped;
  int successes = 0;
  for (int e = begin; e <= end; ++e) {
    const size_t i = static_cast<size_t>(e - 1);
    if (!h.success[a][i] && !s.first_failure) s.first_failure = e;
    if (h.learning[a][i]) {
      ++s.learning_episodes;
      if (!s.first_learning) s.first_learning = e;
    }
    successes += h.success[a][i];
    if (h.success_ratio[a][i] < kCriteria.recovered && !dipped) dipped = e;
    if (dipped && !s.recovered_episode && h.success_ratio[a][i] >= kCriteria.recovered) s.recovered_episode = e;
  }
  if (s.first_learning) s.episodes_until_learning_on = *s.first_learning - begin;
  s.segment_success = static_cast<double>(successes) / (end - begin + 1);
  // The tail, and its greedy and learning episodes apart: a learning episode explores, so a tail
  // can fail where the policy itself still succeeds.
  int tail = 0, tail_learning_successes = 0;
  const int tail_begin = std::max(begin, end - kCriteria.tail_episodes + 1);
  for (int e = tail_begin; e <= end; ++e) {
    const size_t i = static_cast<size_t>(e - 1);
    tail += h.success[a][i];
    s.last100_learning_episodes += h.learning[a][i];
    tail_learning_successes += h.learning[a][i] && h.success[a][i];
  }
  const int tail_episodes = end - tail_begin + 1, tail_greedy = tail_episodes - s.last100_learning_episodes;
  s.last100_success = static_cast<double>(tail) / tail_episodes;
  if (tail_greedy > 0) s.last100_greedy_success = static_cast<double>(tail - tail_learning_successes) / tail_greedy;
  if (s.last100_learning_episodes > 0)
    s.last100_learning_success = static_cast<double>(tail_learning_successes) / s.last100_learning_episodes;
  // A switch is *stuck* in a failing segment that it leaves with learning off (experiments/segment_judgement).
  for (int e = std::max(begin, end - kCriteria.stuck_window + 1); e <= end; ++e)
    s.last20_learning_episodes += h.learning[a][static_cast<size_t>(e - 1)];
  // Back at the recovered level: the success ratio (plant::kSuccessWindow episodes), after it first
  // fell below that level in this segment; the change episode itself when it never fell.
  if (!dipped) s.recovered_episode = begin;
  if (s.recovered_episode) s.episodes_until_recovered = *s.recovered_episode - begin;
  return s;
}

}  // namespace

std::vector<ChangeSummary> change_summary(const plant::EnvironmentSchedule& schedule, const History& h,
                                          const std::vector<std::string>& names, int episodes) {
  std::vector<ChangeSummary> changes;
  const auto& list = schedule.changes();
  for (size_t c = 0; c < list.size(); ++c) {
    const int begin = list[c].episode;  // 1-based
    if (begin > episodes) break;
    const int end = c + 1 < list.size() ? std::min(list[c + 1].episode - 1, episodes) : episodes;
    ChangeSummary entry{begin, end, {}, {}};
    for (const auto& [k, v] : schedule.at(begin).values()) entry.environment[k] = v;
    for (size_t a = 0; a < names.size(); ++a) entry.agents[names[a]] = agent_change_summary(h, a, begin, end);
    changes.push_back(std::move(entry));
  }
  return changes;
}

std::map<std::string, AgentSummary> agents_summary(const History& h, const std::vector<std::string>& names) {
  std::map<std::string, AgentSummary> agents;
  for (size_t a = 0; a < names.size(); ++a) {
    const auto& l = h.learning[a];
    const auto& s = h.success[a];
    const double n = static_cast<double>(s.size());
    agents[names[a]] = {static_cast<int>(s.size()), static_cast<int>(std::count(l.begin(), l.end(), 1)),
                        n > 0 ? std::count(s.begin(), s.end(), 1) / n : 0.0,
                        h.success_ratio[a].empty() ? 0.0 : h.success_ratio[a].back(), std::nullopt};
  }
  return agents;
}

TeamSummary team_summary(const History& h) {
  const size_t episodes = h.success.empty() ? 0 : h.success[0].size();
  int learning = 0, success = 0;
  for (size_t e = 0; e < episodes; ++e) {
    bool any = false, all = true;
    for (size_t a = 0; a < h.success.size(); ++a) {
      any = any || h.learning[a][e];
      all = all && h.success[a][e];
    }
    learning += any;
    success += all;
  }
  return {static_cast<int>(episodes), learning, episodes ? static_cast<double>(success) / episodes : 0.0};
}

}  // namespace tdswitch::experiments
