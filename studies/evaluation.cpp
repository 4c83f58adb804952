#include "studies/evaluation.hpp"

#include <fmt/format.h>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "switch/switch_modes.hpp"
#include "experiments/experiments.hpp"
#include "studies/parallel_runs.hpp"
#include "experiments/run_output.hpp"
#include "experiments/run_summary.hpp"
#include "experiments/segment_judgement.hpp"
#include "studies/spread.hpp"
#include "studies/sweep_studies.hpp"

namespace tdswitch::studies {

using assembly::Config;
using assembly::ConfigError;
using experiments::SegmentTally;
using experiments::collapses_text;
using experiments::judge_run;
using experiments::kCriteria;
using experiments::segments_of;
using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using learning_switch::is_learned_mode;
using learning_switch::mode_name;
using learning_switch::SwitchMode;

struct Job {
  std::string mode;
  std::string label;  // the mode, or learned:<hlp index> for several HLPs
  std::optional<fs::path> hlp;
  std::int64_t seed;
  fs::path out;
};

// One change of one run, in the team's view: the earliest first failure and first learning over
// the agents, the most learning episodes, the latest recovery (none when an agent never recovered);
// the segment's success and tail are the first agent's.
struct TeamChange {
  int episode = 0;
  std::map<std::string, double> environment;
  std::optional<int> first_failure, first_learning, recovered;
  int learning_episodes = 0;
  double segment_success = 0, last100_success = 0;
};

// A finished run: its summary and, in the team's view, its success, learning and changes.
struct RunRow {
  const Job* job;
  experiments::RunSummary summary;
  std::vector<TeamChange> changes;
};

json optional_json(const std::optional<int>& v) { return v ? json(*v) : json(nullptr); }
std::string cell(const std::optional<int>& v) { return v ? std::to_string(*v) : "-"; }

void earliest(std::optional<int>& slot, const std::optional<int>& v) {
  if (v && (!slot || *v < *slot)) slot = v;
}


// Every mode asked for, and `off` and `on`, which every segment is judged against
// (experiments/segment_judgement.hpp); the learned mode once per HLP.
std::vector<Job> plan_jobs(const EvaluationRequest& r) {
  std::vector<std::string> modes = r.modes;
  for (const std::string fixed : {mode_name(SwitchMode::kOff), mode_name(SwitchMode::kOn)})
    if (std::find(modes.begin(), modes.end(), fixed) == modes.end()) modes.push_back(fixed);
  std::vector<Job> jobs;
  for (const auto& mode : modes) {
    const size_t variants = is_learned_mode(mode) ? r.hlps.size() : 1;
    for (size_t h = 0; h < variants; ++h) {
      const bool numbered = is_learned_mode(mode) && r.hlps.size() > 1;
      const std::string label = numbered ? fmt::format("learned:{}", h + 1) : mode;
      const std::string folder = numbered ? fmt::format("learned{}", h + 1) : mode;
      for (const auto seed : r.seeds) {
        Job j{mode, label, {}, seed, r.out / "runs" / fmt::format("{}-seed{}", folder, seed)};
        if (is_learned_mode(mode)) j.hlp = r.hlps[h];
        jobs.push_back(std::move(j));
      }
    }
  }
  return jobs;
}


TeamChange team_change(const experiments::ChangeSummary& c) {
  TeamChange t{c.episode, c.environment, {}, {}, {}, 0, 0, 0};
  bool never_recovered = false;
  for (const auto& [name, a] : c.agents) {
    earliest(t.first_failure, a.first_failure);
    earliest(t.first_learning, a.first_learning);
    t.learning_episodes = std::max(t.learning_episodes, a.learning_episodes);
    if (!a.recovered_episode) never_recovered = true;
    else if (!t.recovered || *a.recovered_episode > *t.recovered) t.recovered = a.recovered_episode;
  }
  if (never_recovered) t.recovered.reset();
  t.segment_success = c.agents.begin()->second.segment_success;
  t.last100_success = c.agents.begin()->second.last100_success;
  return t;
}

// The finished runs, grouped by label in the order the labels first appear.
std::vector<RunRow> read_runs(const std::vector<Job>& jobs, const std::vector<std::string>& labels) {
  std::vector<RunRow> rows;
  for (const auto& label : labels)
    for (const auto& j : jobs) {
      if (j.label != label) continue;
      RunRow row{&j, experiments::read_run_summary(j.out / "summary.json"), {}};
      for (const auto& c : row.summary.changes) row.changes.push_back(team_change(c));
      rows.push_back(std::move(row));
    }
  return rows;
}

// Success and learning are the team's (summary.json "team"): the hallway's agents succeed
// together; a learning episode is one in which any agent learned.
json run_json(const RunRow& row, const fs::path& out) {
  json run{{"mode", row.job->label}, {"seed", row.job->seed}, {"success", row.summary.team.success_overall},
           {"learning_episodes", row.summary.team.learning_episodes}, {"changes", json::array()},
           {"out", row.job->out.lexically_relative(out).generic_string()}};
  for (const auto& c : row.changes)
    run["changes"].push_back({{"episode", c.episode}, {"environment", c.environment},
                              {"first_failure", optional_json(c.first_failure)},
                              {"first_learning", optional_json(c.first_learning)},
                              {"learning_episodes", c.learning_episodes}, {"recovered_episode", optional_json(c.recovered)},
                              {"segment_success", c.segment_success}, {"last100_success", c.last100_success}});
  return run;
}

std::string run_md(const RunRow& row) {
  std::string changes;
  for (const auto& c : row.changes)
    changes += fmt::format("{}{}: {} / {} / {} / {}", changes.empty() ? "" : "; ", c.episode, cell(c.first_failure),
                           cell(c.first_learning), c.learning_episodes, cell(c.recovered));
  return fmt::format("| {} | {} | {:.3f} | {} | {} |\n", row.job->label, row.job->seed, row.summary.team.success_overall,
                     row.summary.team.learning_episodes, changes);
}

// A mode's spreads over its runs: success, learning episodes, and per change the learning episodes
// and how long until recovered.
json mode_json(const std::vector<RunRow>& rows, const std::string& label) {
  std::vector<double> success, learning;
  std::vector<std::vector<double>> change_learning, change_recovered_after;
  for (const auto& row : rows) {
    if (row.job->label != label) continue;
    success.push_back(row.summary.team.success_overall);
    learning.push_back(row.summary.team.learning_episodes);
    if (change_learning.size() < row.changes.size())
      change_learning.resize(row.changes.size()), change_recovered_after.resize(row.changes.size());
    for (size_t c = 0; c < row.changes.size(); ++c) {
      change_learning[c].push_back(row.changes[c].learning_episodes);
      if (row.changes[c].recovered) change_recovered_after[c].push_back(*row.changes[c].recovered - row.changes[c].episode);
    }
  }
  json m{{"success", to_json(spread(success))}, {"learning_episodes", to_json(spread(learning))}, {"changes", json::array()}};
  for (size_t c = 0; c < change_learning.size(); ++c)
    m["changes"].push_back({{"learning_episodes", to_json(spread(change_learning[c]))},
                            {"episodes_until_recovered", to_json(spread(change_recovered_after[c]))},
                            {"recovered_runs", change_recovered_after[c].size()}});
  return m;
}

// A change breaks the policy when, with learning off on the same seed, its segment succeeds less
// than kCriteria.breaking of the time (without an `off` run: when the segment has any failure).
// After a breaking change a good switch turns learning on soon after the first failure.
void score_reactions(const std::vector<RunRow>& rows, const std::string& label, json& mode) {
  std::map<std::pair<std::int64_t, size_t>, bool> breaking;
  for (const auto& row : rows)
    if (row.job->label == mode_name(SwitchMode::kOff))
      for (size_t c = 0; c < row.changes.size(); ++c)
        breaking[{row.job->seed, c}] = row.changes[c].segment_success < kCriteria.breaking;
  int broken = 0, reacted = 0, segments = 0;
  double last100 = 0;
  for (const auto& row : rows) {
    if (row.job->label != label) continue;
    for (size_t c = 0; c < row.changes.size(); ++c) {
      const TeamChange& ch = row.changes[c];
      last100 += ch.last100_success;
      ++segments;
      const auto known = breaking.find({row.job->seed, c});
      const bool is_broken = known != breaking.end() ? known->second : ch.first_failure.has_value();
      if (!is_broken || !ch.first_failure) continue;
      ++broken;
      if (ch.first_learning && *ch.first_learning - *ch.first_failure <= kCriteria.reaction_episodes) ++reacted;
    }
  }
  mode["breaking_changes"] = broken;
  mode["reacted_within_20"] = reacted;
  mode["last100_success_mean"] = segments ? last100 / segments : 0.0;
}

// Segment by segment, against off and on of the same seed: the tallies per label, and the bad
// segments appended to `bad`.
std::map<std::string, SegmentTally> judge_segments(const std::vector<RunRow>& rows, json& bad) {
  std::map<std::int64_t, std::vector<experiments::SegmentView>> off_segments, on_segments;
  for (const auto& row : rows) {
    if (row.job->label == mode_name(SwitchMode::kOff)) off_segments[row.job->seed] = segments_of(row.summary);
    if (row.job->label == mode_name(SwitchMode::kOn)) on_segments[row.job->seed] = segments_of(row.summary);
  }
  std::map<std::string, SegmentTally> tallies;
  for (const auto& row : rows)
    judge_run(segments_of(row.summary), off_segments[row.job->seed], on_segments[row.job->seed],
              {{"mode", row.job->label}, {"seed", row.job->seed}}, tallies[row.job->label], bad);
  return tallies;
}

std::string modes_md(const json& table, const std::vector<std::string>& labels,
                     const std::map<std::string, SegmentTally>& tallies) {
  const experiments::EvaluationCriteria& k = kCriteria;
  std::string md = fmt::format(
      "\n| mode | runs | success mean (std, min-max) | learning episodes mean (std, min-max) | "
      "learning on <= {} episodes after the first failure | last {} of each segment | segments: collapsed (summed "
      "depth, worst tail) / short / stuck |\n|---|---|---|---|---|---|---|\n",
      k.reaction_episodes, k.tail_episodes);
  for (const auto& label : labels) {
    const auto& m = table["modes"][label];
    const auto& s = m["success"];
    const auto& l = m["learning_episodes"];
    const SegmentTally& g = tallies.at(label);
    md += fmt::format("| {} | {} | {:.3f} ({:.3f}, {:.3f}-{:.3f}) | {:.1f} ({:.1f}, {:.0f}-{:.0f}) | {}/{} | {:.3f} | {} / {} / {} of {} |\n",
                      label, s["n"].get<int>(), s["mean"].get<double>(), s["std"].get<double>(), s["min"].get<double>(),
                      s["max"].get<double>(), l["mean"].get<double>(), l["std"].get<double>(), l["min"].get<double>(),
                      l["max"].get<double>(), m["reacted_within_20"].get<int>(), m["breaking_changes"].get<int>(),
                      m["last100_success_mean"].get<double>(), collapses_text(g.to_json()), g.shortfalls, g.stuck,
                      g.segments);
  }
  md += fmt::format(
      "\nA segment *collapses* when its last {} episodes succeed more than {} below both `off` and `on` of the same "
      "seed, falls *short* when more than {} below the better of them, and is *stuck* when under {} with learning "
      "off in each of its last {} episodes. A collapse's *depth* is how far below the worse of `off` and `on` it "
      "ends.\n",
      k.tail_episodes, k.margin, k.margin, k.stuck_tail, k.stuck_window);
  return md;
}

std::string bad_segments_md(const json& bad) {
  std::string md;
  for (const auto& b : bad)
    md += fmt::format("- {} seed {}, segment from episode {}: tail {:.2f} (off {:.2f}, on {:.2f}){}{}{}; tail: {}\n",
                      b["mode"].get<std::string>(), b["seed"].get<std::int64_t>(), b["episode"].get<int>(),
                      b["tail"].get<double>(), b["off_tail"].get<double>(), b["on_tail"].get<double>(),
                      b["collapse"].get<bool>() ? ", collapse" : "", b["shortfall"].get<bool>() ? ", shortfall" : "",
                      b["stuck"].get<bool>() ? ", stuck" : "", experiments::tail_split_text(b));
  return md;
}

}  // namespace

void check_evaluation_request(const EvaluationRequest& r) {
  if (r.seeds.empty()) throw ConfigError("evaluate: no --seeds given");
  if (r.modes.empty()) throw ConfigError("evaluate: no --modes given");
  for (const auto& m : r.modes) Config(r.config).set("switch.mode", m, "evaluate --modes");  // refuses a bad one
  const bool wants_learned = std::any_of(r.modes.begin(), r.modes.end(), is_learned_mode);
  if (wants_learned && r.hlps.empty()) throw ConfigError("evaluate: mode 'learned' needs at least one --hlp");
}

std::vector<experiments::RunRequest> evaluation_runs(const EvaluationRequest& r) {
  std::vector<experiments::RunRequest> runs;
  for (const auto& j : plan_jobs(r)) {
    experiments::RunRequest run;
    run.experiment = "hallway-deploy";
    run.out = j.out;
    run.config = r.config;
    run.config.set("switch.mode", j.mode, "evaluate");
    run.config.set("seed", std::to_string(j.seed), "evaluate");
    run.llp = r.llp;
    run.hlp = j.hlp;
    run.quiet = true;
    run.stop = r.stop;
    runs.push_back(std::move(run));
  }
  return runs;
}

void run_evaluation(const EvaluationRequest& request) {
  check_evaluation_request(request);
  experiments::prepare_output_folder(request.out);
  run_and_collect_locally(evaluation_sweep(request, this_executable()), request.jobs, request.quiet, "evaluate");
}

void write_evaluation_report(const EvaluationRequest& r) {
  const std::vector<Job> jobs = plan_jobs(r);
  std::vector<std::string> labels;
  for (const auto& j : jobs)
    if (std::find(labels.begin(), labels.end(), j.label) == labels.end()) labels.push_back(j.label);
  const std::vector<RunRow> rows = read_runs(jobs, labels);
  json table{{"llp", r.llp.string()}, {"seeds", r.seeds}, {"runs", json::array()}, {"modes", json::object()}};
  std::string md = "# Evaluation: hallway-deploy\n\n";
  md += fmt::format("LLP `{}`, deployment seeds {}.\n\n", r.llp.string(), json(r.seeds).dump());
  md += fmt::format("| mode | seed | success | learning episodes | per change: first failure / first learning / "
                    "learning episodes / back at {} |\n|---|---|---|---|---|\n", kCriteria.recovered);
  for (const auto& row : rows) {
    table["runs"].push_back(run_json(row, r.out));
    md += run_md(row);
  }
  for (const auto& label : labels) {
    table["modes"][label] = mode_json(rows, label);
    score_reactions(rows, label, table["modes"][label]);
  }
  json bad = json::array();
  const auto tallies = judge_segments(rows, bad);
  for (const auto& label : labels) table["modes"][label]["segments"] = tallies.at(label).to_json();
  table["bad_segments"] = bad;
  md += modes_md(table, labels, tallies) + bad_segments_md(bad);
  write_file_atomically(r.out / "evaluation.json", table.dump(2) + "\n");
  write_file_atomically(r.out / "evaluation.md", md);
  if (!r.quiet) fmt::print(stderr, "{}", md);
}

}  // namespace tdswitch::studies
