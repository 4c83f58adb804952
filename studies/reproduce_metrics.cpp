#include "studies/reproduce_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <string_view>

#include "experiments/run_output.hpp"
#include "studies/spread.hpp"

namespace tdswitch::studies {

using experiments::RunError;
using experiments::RunSummary;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kFull = 1.0 - 1e-9;  // a last-100 success ratio of 1, with rounding

json spread_json(const std::vector<double>& v) { return to_json(spread(v)); }

}  // namespace

const experiments::AgentSummary& agent_summary(const RunSummary& s, const std::string& agent) {
  const auto it = s.agents.find(agent);
  if (it == s.agents.end()) throw RunError(fmt::format("reproduce: a {} summary without the agent {}", s.experiment, agent));
  return it->second;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw RunError(fmt::format("reproduce: cannot read {}", p.string()));
  return json::parse(in);
}

int Series::agent(const std::string& name) const {
  const auto it = std::find(agents.begin(), agents.end(), name);
  if (it == agents.end()) throw RunError("reproduce: episodes.csv has no agent " + name);
  return static_cast<int>(it - agents.begin());
}

Series read_series(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw RunError(fmt::format("reproduce: cannot read {}", path.string()));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::vector<std::string_view> cells;
  auto split = [&](const std::string& l) {
    cells.clear();
    std::size_t a = 0;
    for (std::size_t b = 0; b <= l.size(); ++b)
      if (b == l.size() || l[b] == ',') {
        cells.emplace_back(l.data() + a, b - a);
        a = b + 1;
      }
  };
  split(line);
  for (auto c : cells) head.emplace_back(c);
  auto col = [&](const char* name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw RunError(fmt::format("reproduce: {} has no column {}", path.string(), name));
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t c_agent = col("agent"), c_learning = col("learning_on"), c_mean = col("td_mean"),
                    c_std = col("td_std"), c_success = col("success"), c_ratio = col("success_ratio");
  Series s;
  auto num = [](std::string_view v) { return std::strtod(std::string(v).c_str(), nullptr); };
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    split(line);
    if (cells.size() < head.size()) continue;  // a line cut by an interrupt cannot be in a finished run
    const std::string name(cells[c_agent]);
    auto it = std::find(s.agents.begin(), s.agents.end(), name);
    std::size_t a = static_cast<std::size_t>(it - s.agents.begin());
    if (it == s.agents.end()) {
      s.agents.push_back(name);
      for (auto* v : {&s.td_mean, &s.td_std, &s.success_ratio}) v->emplace_back();
      for (auto* v : {&s.learning, &s.success}) v->emplace_back();
    }
    s.learning[a].push_back(cells[c_learning] == "1");
    s.success[a].push_back(cells[c_success] == "1");
    s.td_mean[a].push_back(num(cells[c_mean]));
    s.td_std[a].push_back(num(cells[c_std]));
    s.success_ratio[a].push_back(num(cells[c_ratio]));
  }
  return s;
}

json territory_metrics(const fs::path& run) {
  const RunSummary s = experiments::read_run_summary(run / "summary.json");
  const Series series = read_series(run / "episodes.csv");
  const int d = series.agent("defender");
  const int first = s.changes.empty() ? 1 : s.changes[0].episode;
  double abs_mean = 0, std_sum = 0, learning = 0;
  int n = 0;
  for (std::size_t e = static_cast<std::size_t>(first - 1); e < series.td_mean[d].size(); ++e, ++n) {
    abs_mean += std::abs(series.td_mean[d][e]);
    std_sum += series.td_std[d][e];
    learning += series.learning[d][e];
  }
  return {{"first_change", first},
          {"abs_td_mean", n ? abs_mean / n : 0.0},
          {"td_std", n ? std_sum / n : 0.0},
          {"learning_fraction", n ? learning / n : 0.0},  // the defender's, as the other two
          {"team_learning_fraction", static_cast<double>(s.team.learning_episodes) / s.team.episodes},
          {"invader_win_ratio", agent_summary(s, "invader").success_overall}};
}

void ChangeStats::add(const ChangeStats& o) {
  for (auto [dst, src] : {std::pair{&spike, &o.spike}, {&before, &o.before}, {&on_after_change, &o.on_after_change},
                          {&on_after_failure, &o.on_after_failure}, {&learning_to_95, &o.learning_to_95},
                          {&learning_to_100, &o.learning_to_100}})
    dst->insert(dst->end(), src->begin(), src->end());
  runs += o.runs;
  failed += o.failed;
  never_on += o.never_on;
  not_95 += o.not_95;
  not_100 += o.not_100;
}

void add_change_stats(const experiments::ChangeSummary& change, const Series& s, ChangeStats& st) {
  const int begin = change.episode, end = change.segment_end;
  ++st.runs;
  std::optional<int> failure, learning;
  for (const auto& [name, a] : change.agents) {
    if (a.first_failure) failure = std::min(failure.value_or(1 << 30), *a.first_failure);
    if (a.first_learning) learning = std::min(learning.value_or(1 << 30), *a.first_learning);
  }
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    double spike = 0, before = 0;
    const int last = std::min(end, begin + kSpikeEpisodes - 1);
    for (int e = begin; e <= last; ++e) spike = std::max(spike, s.td_std[a][e - 1]);
    st.spike.push_back(spike);
    const int from = std::max(1, begin - kSpikeEpisodes);
    for (int e = from; e < begin; ++e) before += s.td_std[a][e - 1] / (begin - from);
    if (begin > 1) st.before.push_back(before);
  }
  if (!failure) return;  // a change the policy survived: no reaction or recovery to measure
  ++st.failed;
  // The team switch decides for both agents, and success in the hallway is the team's: the first
  // agent of the summary speaks for the team.
  const std::size_t i0 = static_cast<std::size_t>(s.agent(change.agents.begin()->first));
  if (learning) {
    st.on_after_change.push_back(*learning - begin);
    int on = *failure;  // learning at or after the first failure (0 when it was on already)
    while (on <= end && !s.learning[i0][on - 1]) ++on;
    if (on <= end) st.on_after_failure.push_back(on - *failure);
  } else {
    ++st.never_on;
  }
  // Learning episodes from the change until the last-100 success is back at 0.95 (the summary's
  // recovered_episode) and at 1 (100 successes in a row).
  const experiments::AgentChangeSummary& a0 = change.agents.begin()->second;
  auto learning_until = [&](int stop) {
    int n = 0;
    for (int e = begin; e < stop; ++e) n += s.learning[i0][e - 1];
    return static_cast<double>(n);
  };
  if (!a0.recovered_episode) ++st.not_95;
  else st.learning_to_95.push_back(learning_until(*a0.recovered_episode));
  std::optional<int> dipped, full;
  for (int e = begin; e <= end; ++e) {
    const double r = s.success_ratio[i0][e - 1];
    if (r < kFull && !dipped) dipped = e;
    if (dipped && !full && r >= kFull) full = e;
  }
  if (!dipped) st.learning_to_100.push_back(0);
  else if (full) st.learning_to_100.push_back(learning_until(*full));
  else ++st.not_100;
}

json change_stats_json(const ChangeStats& st) {
  return {{"runs", st.runs},
          {"runs_with_a_failure", st.failed},
          {"never_on_after_a_failure", st.never_on},
          {"td_std_spike", spread_json(st.spike)},
          {"td_std_before", spread_json(st.before)},
          {"episodes_change_to_on", spread_json(st.on_after_change)},
          {"episodes_first_failure_to_on", spread_json(st.on_after_failure)},
          {"learning_episodes_to_95", spread_json(st.learning_to_95)},
          {"not_back_at_95", st.not_95},
          {"learning_episodes_to_100", spread_json(st.learning_to_100)},
          {"not_back_at_100", st.not_100}};
}

}  // namespace tdswitch::studies
