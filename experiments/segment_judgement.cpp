#include "experiments/segment_judgement.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace tdswitch::experiments {

using nlohmann::json;

namespace {
json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
// j[key] when it is a number; none when it is missing or null.
std::optional<double> number_at(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? std::optional<double>(j[key].get<double>()) : std::nullopt;
}
}  // namespace

std::vector<SegmentView> segments_of(const std::vector<ChangeSummary>& changes) {
  std::vector<SegmentView> out;
  for (const auto& c : changes) {
    SegmentView s;
    s.episode = c.episode;
    bool first = true;
    for (const auto& [name, a] : c.agents) {
      s.success = first ? a.segment_success : std::min(s.success, a.segment_success);
      if (first || a.last100_success < s.tail) {
        s.tail_learning = a.last100_learning_episodes;
        s.tail_greedy_success = a.last100_greedy_success;
        s.tail_learning_success = a.last100_learning_success;
      }
      s.tail = first ? a.last100_success : std::min(s.tail, a.last100_success);
      first = false;
      s.late_learning = std::max(s.late_learning, a.last20_learning_episodes);
      for (auto [v, slot] : {std::pair{a.first_failure, &s.first_failure}, std::pair{a.first_learning, &s.first_learning}})
        if (v && (!*slot || *v < **slot)) *slot = v;
    }
    out.push_back(s);
  }
  return out;
}

SegmentVerdict judge_segment(const SegmentView& mine, const SegmentView& off, const SegmentView& on,
                             const EvaluationCriteria& c) {
  SegmentVerdict v;
  v.collapse = mine.tail < std::min(off.tail, on.tail) - c.margin;
  v.shortfall = mine.tail < std::max(off.tail, on.tail) - c.margin;
  v.stuck = mine.tail < c.stuck_tail && mine.late_learning == 0;
  return v;
}

void SegmentTally::add(const SegmentTally& o) {
  segments += o.segments;
  collapses += o.collapses;
  shortfalls += o.shortfalls;
  stuck += o.stuck;
  breaking_segments += o.breaking_segments;
  shortfalls_breaking += o.shortfalls_breaking;
  collapse_depth += o.collapse_depth;
  if (o.worst_collapse_tail && (!worst_collapse_tail || *o.worst_collapse_tail < *worst_collapse_tail))
    worst_collapse_tail = o.worst_collapse_tail;
}

json SegmentTally::to_json() const {
  return {{"segments", segments},
          {"collapses", collapses},
          {"shortfalls", shortfalls},
          {"stuck", stuck},
          {"breaking_segments", breaking_segments},
          {"shortfalls_after_breaking_change", shortfalls_breaking},
          {"shortfalls_elsewhere", shortfalls - shortfalls_breaking},
          {"collapse_depth", collapse_depth},
          {"worst_collapse_tail", optional_json(worst_collapse_tail)}};
}

void judge_run(const std::vector<SegmentView>& mine, const std::vector<SegmentView>& off,
               const std::vector<SegmentView>& on, const json& where, SegmentTally& tally, json& bad,
               const EvaluationCriteria& c) {
  const size_t n = std::min({mine.size(), off.size(), on.size()});
  for (size_t i = 0; i < n; ++i) {
    const SegmentVerdict v = judge_segment(mine[i], off[i], on[i], c);
    const bool breaking = off[i].success < c.breaking;
    ++tally.segments;
    tally.breaking_segments += breaking;
    tally.collapses += v.collapse;
    tally.shortfalls += v.shortfall;
    tally.shortfalls_breaking += v.shortfall && breaking;
    tally.stuck += v.stuck;
    if (v.collapse) {
      tally.collapse_depth += std::min(off[i].tail, on[i].tail) - mine[i].tail;
      if (!tally.worst_collapse_tail || mine[i].tail < *tally.worst_collapse_tail) tally.worst_collapse_tail = mine[i].tail;
    }
    if (!v.collapse && !v.shortfall && !v.stuck) continue;
    json entry = where;
    entry.update({{"segment", i}, {"episode", mine[i].episode}, {"tail", mine[i].tail}, {"off_tail", off[i].tail},
                  {"on_tail", on[i].tail}, {"off_segment_success", off[i].success}, {"breaking", breaking},
                  {"collapse", v.collapse}, {"shortfall", v.shortfall}, {"stuck", v.stuck},
                  {"learning_in_last20", mine[i].late_learning}, {"tail_learning_episodes", mine[i].tail_learning},
                  {"tail_greedy_success", optional_json(mine[i].tail_greedy_success)},
                  {"tail_learning_success", optional_json(mine[i].tail_learning_success)}});
    bad.push_back(std::move(entry));
  }
}

std::string collapses_text(const json& g) {
  const int n = g.value("collapses", 0);
  const auto depth = number_at(g, "collapse_depth"), worst = number_at(g, "worst_collapse_tail");
  if (n == 0 || !depth || !worst) return std::to_string(n);
  return fmt::format("{} (depth {:.2f}, worst {:.2f})", n, *depth, *worst);
}

std::string tail_split_text(const json& b) {
  const auto greedy = number_at(b, "tail_greedy_success"), learning = number_at(b, "tail_learning_success");
  // A tail has at least one episode, so one of the two rates is known unless the run's summary
  // predates the split.
  if (!greedy && !learning) return "-";
  auto text = [](const std::optional<double>& v) { return v ? fmt::format("{:.2f}", *v) : std::string("-"); };
  return fmt::format("{} learning episodes; greedy {}, learning {}", b.value("tail_learning_episodes", 0), text(greedy),
                     text(learning));
}

}  // namespace tdswitch::experiments
