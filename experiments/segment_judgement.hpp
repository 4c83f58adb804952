#pragma once
// How a switch is judged where a user meets it: segment by segment (the episodes between two
// environment changes), against `off` and `on` for the same LLP, seed and schedule. One definition,
// used by `tdswitch evaluate` (one LLP and cross-LLP) and `tdswitch reproduce`.
//
//   tail       the team's success over the segment's last 100 episodes (fewer in a short segment)
//   breaking   the `off` run succeeds less than 95 % of the segment
//   reacted    learning goes on at most 20 episodes after the segment's first failure
//   collapse   a tail more than 0.05 below both `off`'s and `on`'s
//   shortfall  a tail more than 0.05 below the better of `off`'s and `on`'s
//   stuck      a tail under 0.5, with learning off in each of the segment's last 20 episodes
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/run_summary.hpp"

namespace tdswitch::experiments {

struct EvaluationCriteria {
  double breaking = 0.95;     // segment success of `off` below this: a breaking change
  double recovered = 0.95;    // a run's success ratio back at this after a dip: recovered (summary.json)
  int reaction_episodes = 20;  // learning on within this many episodes of the first failure
  int tail_episodes = 100;     // a segment's tail: its last this many episodes (fewer in a short one)
  double margin = 0.05;        // collapse and shortfall margins on the tail
  double stuck_tail = 0.5;     // a stuck segment's tail is below this ...
  int stuck_window = 20;       // ... with no learning in this many last episodes
};
inline constexpr EvaluationCriteria kCriteria{};

// One segment of one run, in the team's view (the earliest first failure and first learning over
// the agents, the worst tail).
struct SegmentView {
  int episode = 0;  // the change that starts it
  double success = 1, tail = 1;
  int late_learning = 0;  // learning episodes among its last stuck_window
  std::optional<int> first_failure, first_learning;
  // The tail of the agent with the worst one, split: its learning episodes, and the success of its
  // greedy and of its learning episodes (none when there are no such episodes, or in a summary
  // written before these fields).
  int tail_learning = 0;
  std::optional<double> tail_greedy_success, tail_learning_success;
};
// The segments of a run's summary.json ("changes").
std::vector<SegmentView> segments_of(const std::vector<ChangeSummary>& changes);
inline std::vector<SegmentView> segments_of(const RunSummary& summary) { return segments_of(summary.changes); }

struct SegmentVerdict {
  bool collapse = false, shortfall = false, stuck = false;
};
SegmentVerdict judge_segment(const SegmentView& mine, const SegmentView& off, const SegmentView& on,
                             const EvaluationCriteria& c = kCriteria);

// Counts over many segments of one group of runs. A collapse's depth is how far its tail falls below
// the worse of `off`'s and `on`'s: a count says how often, the depth how badly.
struct SegmentTally {
  int segments = 0, collapses = 0, shortfalls = 0, stuck = 0;
  int breaking_segments = 0, shortfalls_breaking = 0;  // shortfalls where `off` was broken
  double collapse_depth = 0.0;                // summed over the collapses
  std::optional<double> worst_collapse_tail;  // the lowest tail of a collapse
  void add(const SegmentTally& o);
  nlohmann::json to_json() const;
};

// Judges every segment of `mine` against `off` and `on` (runs of the same LLP, seed and schedule):
// adds to `tally`, and appends each collapsed, stuck or short segment to `bad` (with `where`
// merged into it).
void judge_run(const std::vector<SegmentView>& mine, const std::vector<SegmentView>& off,
               const std::vector<SegmentView>& on, const nlohmann::json& where, SegmentTally& tally,
               nlohmann::json& bad, const EvaluationCriteria& c = kCriteria);

// A tally's collapses, for a table: "4 (depth 0.30, worst 0.67)", or "0"; from its to_json() (a
// report written before the depth shows the count alone).
std::string collapses_text(const nlohmann::json& tally);

// A bad segment's tail split, for a table: "31 learning episodes; greedy 0.96, learning 0.74" (a part
// with no episode shows "-"; a run whose summary predates the split, "-" alone).
std::string tail_split_text(const nlohmann::json& bad_segment);

}  // namespace tdswitch::experiments
