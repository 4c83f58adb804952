#include "studies/evaluation.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "experiments/experiments.hpp"
#include "studies/parallel_runs.hpp"
#include "experiments/run_output.hpp"
#include "experiments/segment_judgement.hpp"
#include "studies/spread.hpp"

namespace tdswitch::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kReactionEpisodes = kCriteria.reaction_episodes;

struct Job {
  std::string mode;
  std::string label;  // the mode, or learned:<hlp index> for several HLPs
  std::optional<fs::path> hlp;
  std::int64_t seed;
  fs::path out;
};

std::string cell(const json& v) { return v.is_null() ? "-" : v.dump(); }


}  // namespace

void run_evaluation(const EvaluationRequest& r) {
  if (r.seeds.empty()) throw ConfigError("evaluate: no --seeds given");
  if (r.modes.empty()) throw ConfigError("evaluate: no --modes given");
  for (const auto& m : r.modes) Config(r.config).set("switch.mode", m, "evaluate --modes");  // refuses a bad one
  const bool wants_learned = std::find(r.modes.begin(), r.modes.end(), "learned") != r.modes.end();
  if (wants_learned && r.hlps.empty()) throw ConfigError("evaluate: mode 'learned' needs at least one --hlp");
  prepare_output_folder(r.out);

  // Every segment is judged against `off` and `on` of the same seed (experiments/segment_judgement.hpp).
  std::vector<std::string> modes = r.modes;
  for (const char* fixed : {"off", "on"})
    if (std::find(modes.begin(), modes.end(), fixed) == modes.end()) modes.push_back(fixed);
  std::vector<Job> jobs;
  for (const auto& mode : modes) {
    const size_t variants = mode == "learned" ? r.hlps.size() : 1;
    for (size_t h = 0; h < variants; ++h) {
      const std::string label = mode == "learned" && r.hlps.size() > 1 ? fmt::format("learned:{}", h + 1) : mode;
      for (const auto seed : r.seeds) {
        const std::string folder = mode == "learned" && r.hlps.size() > 1 ? fmt::format("learned{}", h + 1) : mode;
        Job j{mode, label, {}, seed, r.out / "runs" / fmt::format("{}-seed{}", folder, seed)};
        if (mode == "learned") j.hlp = r.hlps[h];
        jobs.push_back(std::move(j));
      }
    }
  }

  RunsProgress progress(static_cast<double>(jobs.size()), static_cast<int>(jobs.size()), r.quiet);
  run_in_parallel(
      jobs.size(), r.jobs,
      [&](std::size_t i) {
        RunRequest run;
        run.experiment = "hallway-deploy";
        run.out = jobs[i].out;
        run.config = r.config;
        run.config.set("switch.mode", jobs[i].mode, "evaluate");
        run.config.set("seed", std::to_string(jobs[i].seed), "evaluate");
        run.llp = r.llp;
        run.hlp = jobs[i].hlp;
        run.quiet = true;
        run_experiment(run);
      },
      [](std::size_t) { return 1.0; },
      [&](std::size_t i) { return fmt::format("{} (seed {})", jobs[i].label, jobs[i].seed); }, progress);

  // The table. Success and learning are the team's (summary.json "team"): the hallway's agents
  // succeed together; a learning episode is one in which any agent learned.
  json table{{"llp", r.llp.string()}, {"seeds", r.seeds}, {"runs", json::array()}, {"modes", json::object()}};
  std::vector<std::string> labels;
  for (const auto& j : jobs)
    if (std::find(labels.begin(), labels.end(), j.label) == labels.end()) labels.push_back(j.label);
  std::string md = "# Evaluation: hallway-deploy\n\n";
  md += fmt::format("LLP `{}`, deployment seeds {}.\n\n", r.llp.string(), json(r.seeds).dump());
  md += "| mode | seed | success | learning episodes | per change: first failure / first learning / learning episodes / back at 0.95 |\n";
  md += "|---|---|---|---|---|\n";
  for (const auto& label : labels) {
    std::vector<double> success, learning;
    std::vector<std::vector<double>> change_learning, change_recovered_after;
    for (const auto& j : jobs) {
      if (j.label != label) continue;
      std::ifstream in(j.out / "summary.json");
      const json s = json::parse(in);
      const double team_success = s["team"]["success_overall"].get<double>();
      const int team_learning = s["team"]["learning_episodes"].get<int>();
      success.push_back(team_success);
      learning.push_back(team_learning);
      json run{{"mode", label}, {"seed", j.seed}, {"success", team_success}, {"learning_episodes", team_learning},
               {"changes", json::array()}, {"out", j.out.string()}};
      std::string changes_md;
      size_t ci = 0;
      for (const auto& c : s["changes"]) {
        // Per change, the earliest first learning and the latest recovery over the agents.
        json first_failure = nullptr, first_learning = nullptr, recovered = nullptr;
        int learning_episodes = 0;
        bool never_recovered = false;
        for (const auto& [name, a] : c["agents"].items()) {
          if (!a["first_failure"].is_null() && (first_failure.is_null() || a["first_failure"] < first_failure))
            first_failure = a["first_failure"];
          if (!a["first_learning"].is_null() && (first_learning.is_null() || a["first_learning"] < first_learning))
            first_learning = a["first_learning"];
          learning_episodes = std::max(learning_episodes, a["learning_episodes"].get<int>());
          if (a["recovered_episode"].is_null()) never_recovered = true;
          else if (recovered.is_null() || a["recovered_episode"] > recovered) recovered = a["recovered_episode"];
        }
        if (never_recovered) recovered = nullptr;
        run["changes"].push_back({{"episode", c["episode"]}, {"environment", c["environment"]},
                                  {"first_failure", first_failure}, {"first_learning", first_learning},
                                  {"learning_episodes", learning_episodes}, {"recovered_episode", recovered},
                                  {"segment_success", c["agents"].begin().value()["segment_success"]},
                                  {"last100_success", c["agents"].begin().value()["last100_success"]}});
        if (change_learning.size() <= ci) change_learning.resize(ci + 1), change_recovered_after.resize(ci + 1);
        change_learning[ci].push_back(learning_episodes);
        if (!recovered.is_null()) change_recovered_after[ci].push_back(recovered.get<int>() - c["episode"].get<int>());
        changes_md += fmt::format("{}{}: {} / {} / {} / {}", changes_md.empty() ? "" : "; ", c["episode"].get<int>(),
                                  cell(first_failure), cell(first_learning), learning_episodes, cell(recovered));
        ++ci;
      }
      md += fmt::format("| {} | {} | {:.3f} | {} | {} |\n", label, j.seed, team_success, team_learning, changes_md);
      table["runs"].push_back(run);
    }
    json m{{"success", to_json(spread(success))}, {"learning_episodes", to_json(spread(learning))}, {"changes", json::array()}};
    for (size_t c = 0; c < change_learning.size(); ++c)
      m["changes"].push_back({{"learning_episodes", to_json(spread(change_learning[c]))},
                              {"episodes_until_recovered", to_json(spread(change_recovered_after[c]))},
                              {"recovered_runs", change_recovered_after[c].size()}});
    table["modes"][label] = m;
  }
  // A change breaks the policy when, with learning off on the same seed, its segment succeeds less
  // than 95 % of the time (without an `off` run: when the segment has any failure). After a breaking
  // change a good switch turns learning on soon after the first failure.
  std::map<std::pair<std::int64_t, size_t>, bool> breaking;
  for (const auto& run : table["runs"])
    if (run["mode"] == "off")
      for (size_t c = 0; c < run["changes"].size(); ++c)
        breaking[{run["seed"].get<std::int64_t>(), c}] = run["changes"][c]["segment_success"].get<double>() < kCriteria.breaking;
  for (const auto& label : labels) {
    int broken = 0, reacted = 0, segments = 0;
    double last100 = 0;
    for (const auto& run : table["runs"]) {
      if (run["mode"] != label) continue;
      for (size_t c = 0; c < run["changes"].size(); ++c) {
        const auto& ch = run["changes"][c];
        last100 += ch["last100_success"].get<double>();
        ++segments;
        const auto key = std::make_pair(run["seed"].get<std::int64_t>(), c);
        const bool is_broken = breaking.count(key) ? breaking[key] : !ch["first_failure"].is_null();
        if (!is_broken || ch["first_failure"].is_null()) continue;
        ++broken;
        if (!ch["first_learning"].is_null() &&
            ch["first_learning"].get<int>() - ch["first_failure"].get<int>() <= kReactionEpisodes)
          ++reacted;
      }
    }
    auto& m = table["modes"][label];
    m["breaking_changes"] = broken;
    m["reacted_within_20"] = reacted;
    m["last100_success_mean"] = segments ? last100 / segments : 0.0;
  }
  // Segment by segment, against off and on of the same seed.
  std::map<std::int64_t, std::vector<SegmentView>> off_segments, on_segments;
  std::map<std::string, std::vector<SegmentView>> segments_by_out;
  for (const auto& j : jobs) {
    std::ifstream in(j.out / "summary.json");
    auto segs = segments_of(json::parse(in));
    if (j.label == "off") off_segments[j.seed] = segs;
    if (j.label == "on") on_segments[j.seed] = segs;
    segments_by_out[j.out.string()] = std::move(segs);
  }
  json bad = json::array();
  std::map<std::string, SegmentTally> tallies;
  for (const auto& j : jobs)
    judge_run(segments_by_out[j.out.string()], off_segments[j.seed], on_segments[j.seed],
              {{"mode", j.label}, {"seed", j.seed}}, tallies[j.label], bad);
  for (const auto& label : labels) table["modes"][label]["segments"] = tallies[label].to_json();
  table["bad_segments"] = bad;
  md += "\n| mode | runs | success mean (std, min-max) | learning episodes mean (std, min-max) | "
        "learning on <= 20 episodes after the first failure | last 100 of each segment | segments: collapsed (summed "
        "depth, worst tail) / short / stuck |\n|---|---|---|---|---|---|---|\n";
  for (const auto& label : labels) {
    const auto& m = table["modes"][label];
    const SegmentTally& g = tallies[label];
    md += fmt::format("| {} | {} | {:.3f} ({:.3f}, {:.3f}-{:.3f}) | {:.1f} ({:.1f}, {:.0f}-{:.0f}) | {}/{} | {:.3f} | {} / {} / {} of {} |\n", label,
                      m["success"]["n"].get<int>(), m["success"]["mean"].get<double>(), m["success"]["std"].get<double>(),
                      m["success"]["min"].get<double>(), m["success"]["max"].get<double>(),
                      m["learning_episodes"]["mean"].get<double>(), m["learning_episodes"]["std"].get<double>(),
                      m["learning_episodes"]["min"].get<double>(), m["learning_episodes"]["max"].get<double>(),
                      m["reacted_within_20"].get<int>(), m["breaking_changes"].get<int>(),
                      m["last100_success_mean"].get<double>(), collapses_text(g.to_json()), g.shortfalls, g.stuck,
                      g.segments);
  }
  md += "\nA segment *collapses* when its last 100 episodes succeed more than 0.05 below both `off` and `on` of the same "
        "seed, falls *short* when more than 0.05 below the better of them, and is *stuck* when under 0.5 with learning "
        "off in each of its last 20 episodes. A collapse's *depth* is how far below the worse of `off` and `on` it "
        "ends.\n";
  for (const auto& b : bad)
    md += fmt::format("- {} seed {}, segment from episode {}: tail {:.2f} (off {:.2f}, on {:.2f}){}{}{}; tail: {}\n",
                      b["mode"].get<std::string>(), b["seed"].get<std::int64_t>(), b["episode"].get<int>(),
                      b["tail"].get<double>(), b["off_tail"].get<double>(), b["on_tail"].get<double>(),
                      b["collapse"].get<bool>() ? ", collapse" : "", b["shortfall"].get<bool>() ? ", shortfall" : "",
                      b["stuck"].get<bool>() ? ", stuck" : "", tail_split_text(b));
  write_file_atomically(r.out / "evaluation.json", table.dump(2) + "\n");
  write_file_atomically(r.out / "evaluation.md", md);
  if (!r.quiet) fmt::print(stderr, "{}", md);
}

}  // namespace tdswitch::app
