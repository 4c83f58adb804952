#include "app/segment_judgement.hpp"

#include <algorithm>

namespace tdswitch::app {

using nlohmann::json;

std::vector<SegmentView> segments_of(const json& summary) {
  std::vector<SegmentView> out;
  for (const auto& c : summary["changes"]) {
    SegmentView s;
    s.episode = c["episode"].get<int>();
    bool first = true;
    for (const auto& [name, a] : c["agents"].items()) {
      const double success = a["segment_success"].get<double>(), tail = a["last100_success"].get<double>();
      s.success = first ? success : std::min(s.success, success);
      s.tail = first ? tail : std::min(s.tail, tail);
      first = false;
      s.late_learning = std::max(s.late_learning, a.value("last20_learning_episodes", 0));
      for (auto [key, slot] : {std::pair{"first_failure", &s.first_failure}, std::pair{"first_learning", &s.first_learning}})
        if (!a[key].is_null()) {
          const int v = a[key].get<int>();
          if (!*slot || v < **slot) *slot = v;
        }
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
}

json SegmentTally::to_json() const {
  return {{"segments", segments},
          {"collapses", collapses},
          {"shortfalls", shortfalls},
          {"stuck", stuck},
          {"breaking_segments", breaking_segments},
          {"shortfalls_after_breaking_change", shortfalls_breaking},
          {"shortfalls_elsewhere", shortfalls - shortfalls_breaking}};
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
    if (!v.collapse && !v.shortfall && !v.stuck) continue;
    json entry = where;
    entry.update({{"segment", i}, {"episode", mine[i].episode}, {"tail", mine[i].tail}, {"off_tail", off[i].tail},
                  {"on_tail", on[i].tail}, {"off_segment_success", off[i].success}, {"breaking", breaking},
                  {"collapse", v.collapse}, {"shortfall", v.shortfall}, {"stuck", v.stuck},
                  {"learning_in_last20", mine[i].late_learning}});
    bad.push_back(std::move(entry));
  }
}

}  // namespace tdswitch::app
