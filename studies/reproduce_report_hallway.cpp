// The hallway's sections of the reproduction report: pretraining, switch training (Figs. 4/5),
// deployment of every switch mode and detector, and the learned switch per change beside the paper.
#include <algorithm>
#include <fmt/format.h>
#include <map>
#include <optional>

#include "switch/switch_modes.hpp"
#include "experiments/segment_judgement.hpp"
#include "studies/paper_reference.hpp"
#include "studies/reproduce_format.hpp"
#include "studies/reproduce_metrics.hpp"
#include "studies/reproduce_report.hpp"

namespace tdswitch::studies {

using experiments::RunSummary;
using experiments::collapses_text;
using experiments::read_run_summary;

namespace {

using nlohmann::json;
using namespace report_format;
using learning_switch::is_learned_mode;

const std::string kMultiLlp = "learned, multi-LLP";

bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// ---- Pretraining ----------------------------------------------------------------------------

// The pretraining runs' values over the plan's seeds (the multi-LLP switch's LLPs 1-3 are listed,
// not counted).
struct PretrainTally {
  std::vector<double> kept, greedy, first95;
};

// One pretraining run: its JSON row, and its values in `tally` when it is one of the plan's seeds.
json pretrain_row(const CrossEvaluationJob& j, bool in_plan, std::optional<int>& f95, PretrainTally& tally) {
  const json s = read_run_summary(j.run.out / "summary.json").sections;  // "checkpoints", "greedy_evaluation"
  json row{{"seed", j.seed}, {"curve", json::array()}};
  if (s.contains("checkpoints")) {
    for (const auto& c : s["checkpoints"]["list"]) {
      row["curve"].push_back({c["episode"], c["greedy_success"]});
      if (!f95 && c["greedy_success"].get<double>() >= 0.95) f95 = c["episode"].get<int>();
    }
    row["kept_episode"] = s["checkpoints"]["kept_episode"];
    row["kept_greedy_success"] = s["checkpoints"]["kept_greedy_success"];
    if (in_plan) tally.kept.push_back(s["checkpoints"]["kept_greedy_success"].get<double>());
  }
  row["first_checkpoint_95"] = f95 ? json(*f95) : json(nullptr);
  row["greedy_evaluation"] = s.contains("greedy_evaluation") ? s["greedy_evaluation"]["success_ratio"] : json(nullptr);
  row["for_multi_llp_switch_only"] = !in_plan;
  if (in_plan && f95) tally.first95.push_back(*f95);
  if (in_plan && !row["greedy_evaluation"].is_null()) tally.greedy.push_back(row["greedy_evaluation"].get<double>());
  return row;
}

// ---- Switch training --------------------------------------------------------------------------

// A row of the switch-training table: the LLP(s) a switch is for ("llp6", "llps1-2-3"), and the variant.
std::string switch_row(const CrossEvaluationJob& j) {
  const std::string who = j.run.out.filename().string();
  const std::string llps = j.group == kMultiLlp ? who.substr(0, who.rfind("-seed")) : fmt::format("llp{}", j.llp);
  return j.variant.empty() ? llps : llps + ", " + j.variant;
}

// The switch-training runs of one table row.
struct TrainingRow {
  std::vector<double> learning, success, kept;
  std::string cells() const {
    return fmt::format("{} | {} | {} | {}", learning.size(), ms(learning), ms(success), ms(kept));
  }
};

// The switch-training runs by table row (per LLP(s) and variant, in the plan's order) and pooled
// over the plan's LLPs per variant ("": the default switch).
struct TrainingTally {
  std::map<std::string, TrainingRow> rows, pooled;
  std::vector<std::string> order, variants;
  json runs = json::array();
  void add(const CrossEvaluationJob& j) {
    const RunSummary summary = read_run_summary(j.run.out / "summary.json");
    const json& s = summary.sections;  // the switch training's "validation"
    const double lf = static_cast<double>(summary.team.learning_episodes) / summary.team.episodes;
    const double su = summary.team.success_overall;
    json entry{{"run", j.run.out.filename().string()}, {"group", j.group}, {"learning_fraction", lf}, {"success", su}};
    const std::string row = switch_row(j);
    std::vector<TrainingRow*> into{&rows[row]};
    if (!contains(order, row)) order.push_back(row);
    if (j.group != kMultiLlp) {
      into.push_back(&pooled[j.variant]);
      if (!contains(variants, j.variant)) variants.push_back(j.variant);
    }
    for (TrainingRow* t : into) {
      t->learning.push_back(lf);
      t->success.push_back(su);
      if (s.contains("validation")) t->kept.push_back(s["validation"]["kept_score"].get<double>());
    }
    if (s.contains("validation")) entry["kept_score"] = s["validation"]["kept_score"];
    runs.push_back(entry);
  }
};

// ---- Per change -----------------------------------------------------------------------------

// "mean (sd, min-max) [n]" in format `f`, "-" for no values.
std::string change_cell(const std::vector<double>& v, const char* f) {
  if (v.empty()) return "-";
  const Spread s = spread(v);
  return fmt::format(fmt::runtime(std::string(f) + " (" + f + ", " + f + "-" + f + ") [{}]"), s.mean, s.std, s.min, s.max,
                     s.n);
}

// The learned switch's deployments on `schedule`, per change of it; `changes` gets each change's
// episode and environment (from the first run).
std::vector<ChangeStats> schedule_change_stats(const ReproducePlan& plan, const std::string& schedule, json& changes) {
  std::vector<ChangeStats> stats;
  for (const auto& j : plan.hallway_runs.deploy) {
    if (j.schedule != schedule || !is_learned_mode(j.group)) continue;
    const RunSummary s = read_run_summary(j.run.out / "summary.json");
    const Series series = read_series(j.run.out / "episodes.csv");
    if (stats.empty()) {
      stats.resize(s.changes.size());
      for (const auto& c : s.changes) changes.push_back({{"episode", c.episode}, {"environment", c.environment}});
    }
    for (std::size_t c = 0; c < stats.size() && c < s.changes.size(); ++c) add_change_stats(s.changes[c], series, stats[c]);
  }
  return stats;
}

// The table row of change `c` of `schedule` (`change`: its episode and environment).
std::string change_row(const std::string& schedule, std::size_t c, const json& change, const ChangeStats& st) {
  std::string e;
  for (const auto& [k, v] : change["environment"].items()) e += fmt::format("{}{} {:g}", e.empty() ? "" : ", ", k, v.get<double>());
  const std::string_view paper = schedule == "fig6" ? paper_fig6_reaction(static_cast<int>(c)) : "-";
  return fmt::format("| {} at {} | {} | {}/{} | {} ({}) | {} | {} | {}{} | {}{} | {} |\n", schedule,
                     change["episode"].get<int>(), e, st.failed, st.runs, change_cell(st.spike, "{:.3f}"),
                     st.before.empty() ? "-" : fmt::format("{:.3f}", spread(st.before).mean),
                     change_cell(st.on_after_change, "{:.1f}"), change_cell(st.on_after_failure, "{:.1f}"),
                     change_cell(st.learning_to_95, "{:.1f}"), st.not_95 ? fmt::format(", {} not back", st.not_95) : "",
                     change_cell(st.learning_to_100, "{:.1f}"), st.not_100 ? fmt::format(", {} not back", st.not_100) : "",
                     paper);
}

// The paper's row and the comparison of every change pooled with the paper's values.
std::string paper_comparison(const ChangeStats& pooled) {
  const PaperSwitchValues& p = kPaperSwitch;
  const Spread spike = spread(pooled.spike), before = spread(pooled.before), on = spread(pooled.on_after_change),
               l95 = spread(pooled.learning_to_95), l100 = spread(pooled.learning_to_100);
  std::string md = fmt::format(
      "| paper (Figs. 4-6) | | | about {} | {}-{} | {} | | {}-{} (small changes) to {}-{} (large) | |\n\n", p.td_std_spike,
      p.change_to_on.lo, p.change_to_on.hi, p.failure_to_on, p.recovery_small.lo, p.recovery_small.hi, p.recovery_large.lo,
      p.recovery_large.hi);
  md += fmt::format(
      "**Where ours differ.** Our TD-std spike after a change is {:.3f} on average ({:.3f}-{:.3f}), {:.1f} times the "
      "level before the change ({:.3f}). The paper reports one spike to {} (Fig. 5) and a std settling near {} "
      "after a large change (Fig. 6): its TD scale is about ten times ours, which the prototype of docs/design.md 6.2 "
      "found too (it never saw {}). The TD scale follows the reward scale and the critic's inputs, which the paper "
      "does not fully give, so only the rise relative to the level before a change compares. ",
      spike.mean, spike.min, spike.max, before.mean > 0 ? spike.mean / before.mean : 0.0, before.mean, p.td_std_spike,
      p.td_std_after_large_change, p.td_std_spike);
  md += fmt::format(
      "Where the policy failed, learning went on {:.1f} episodes after the first failure on average (median {:.0f}) "
      "and {:.1f} after the change (median {:.0f}, range {:.0f}-{:.0f}; the first failure can come long after the "
      "change); {} of {} failing segments never turned it on. The paper's switch was on within {}-{} episodes of its "
      "changes. Recovery to 0.95 took {:.1f} learning episodes on average and to 100 % {:.1f} ({:.0f}-{:.0f}; {} "
      "segments not back at 100 % before the next change), against the paper's {}-{} for small changes and {}-{} for "
      "large ones: the paper's counts are single runs, ours are over every run that failed.\n\n",
      spread(pooled.on_after_failure).mean, median(pooled.on_after_failure), on.mean, median(pooled.on_after_change),
      on.min, on.max, pooled.never_on, pooled.failed, p.change_to_on.lo, p.change_to_on.hi, l95.mean, l100.mean,
      l100.min, l100.max, pooled.not_100, p.recovery_small.lo, p.recovery_small.hi, p.recovery_large.lo,
      p.recovery_large.hi);
  return md;
}

}  // namespace

std::string hallway_pretraining_section(const ReproducePlan& plan, json& report) {
  std::string md =
      "## Hallway: pretraining\n\n`hallway-pretrain` per seed: the greedy success at every checkpoint "
      "(figure `pretrain.png`), the checkpoint kept and a greedy evaluation of it.\n\n"
      "| seed | first checkpoint >= 0.95 | kept checkpoint (greedy success) | greedy evaluation |\n|---|---|---|---|\n";
  json rows = json::array();
  PretrainTally tally;
  for (const auto& j : plan.hallway_runs.pretrain) {
    const auto& seeds = plan.pretrain_seeds;
    const bool in_plan = std::find(seeds.begin(), seeds.end(), j.seed) != seeds.end();
    std::optional<int> f95;
    const json row = pretrain_row(j, in_plan, f95, tally);
    md += fmt::format("| {}{} | {} | {} ({}) | {} |\n", j.seed, in_plan ? "" : " (multi-LLP switch)",
                      f95 ? fmt::format("{}", *f95) : "never", row.value("kept_episode", json(nullptr)).dump(),
                      row.contains("kept_greedy_success") ? fmt::format("{:.2f}", row["kept_greedy_success"].get<double>()) : "-",
                      row["greedy_evaluation"].is_null() ? "-" : fmt::format("{:.3f}", row["greedy_evaluation"].get<double>()));
    rows.push_back(row);
  }
  md += fmt::format("| mean (sd), seeds {} | {} | ({}) | {} |\n\n", join(plan.pretrain_seeds), ms(tally.first95, "{:.0f}"),
                    ms(tally.kept, "{:.3f}"), ms(tally.greedy));
  report["hallway"]["pretrain"] = {
      {"runs", rows}, {"kept_greedy_success", spread_json(tally.kept)}, {"greedy_evaluation", spread_json(tally.greedy)}};
  return md;
}

std::string hallway_switch_training_section(const ReproducePlan& plan, json& report) {
  TrainingTally t;
  for (const auto& j : plan.hallway_runs.train) t.add(j);
  std::string md =
      "## Hallway: switch training (Figs. 4 and 5)\n\n`hallway-switch-train` per LLP and switch seed, default "
      "pipeline and each variant (`learned, NAME` in the deployment tables): learning fraction and success over the "
      "training run, and the kept checkpoint's validation score. Figures `fig4.png` (the whole run of the first LLP's "
      "first default switch) and `fig5.png` (episodes 4,500-10,000 of it).\n\n| switches for | runs | learning "
      "fraction | success | kept validation score |\n|---|---|---|---|---|\n";
  for (const auto& row : t.order) md += fmt::format("| {} | {} |\n", row, t.rows[row].cells());
  json& section = report["hallway"]["switch_train"];
  section = {{"runs", t.runs}, {"learning_fraction", spread_json(t.pooled[""].learning)},
             {"success", spread_json(t.pooled[""].success)}, {"variants", json::object()}};
  for (const auto& v : t.variants) {
    md += fmt::format("| every LLP of the plan{} | {} |\n", v.empty() ? "" : ", " + v, t.pooled[v].cells());
    if (!v.empty())
      section["variants"][v] = {{"learning_fraction", spread_json(t.pooled[v].learning)},
                                {"success", spread_json(t.pooled[v].success)}};
  }
  const auto& train = plan.hallway_runs.train;
  if (!train.empty()) report["figures"]["fig4"] = {{"run", rel(train.front().run.out, plan.out)}, {"agent", "sharon"}};
  return md + "\n";
}

std::vector<std::string> hallway_deployment_groups(const std::vector<std::string>& modes,
                                                   const std::vector<SwitchVariant>& variants, const json& overall) {
  std::vector<std::string> groups;
  for (const auto& m : modes) {
    if (overall.contains(m)) groups.push_back(m);
    if (!is_learned_mode(m)) continue;
    if (overall.contains(kMultiLlp)) groups.push_back(kMultiLlp);
    for (const auto& v : variants) groups.push_back("learned, " + v.name);
  }
  return groups;
}

std::string hallway_deployment_table(const json& table, const std::vector<std::string>& groups) {
  std::string t =
      "| mode | runs | success | learning fraction (%) | reacted within 20 / breaking | never on / runs with a "
      "breaking change | learning without a breaking change (%) | segments: collapsed (summed depth, worst tail) / "
      "short after a breaking change / short elsewhere / stuck |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& mode : groups) {
    if (!table.contains(mode)) continue;
    const json& v = table[mode];
    const json& g = v["segments"];
    t += fmt::format("| {} | {} | {} | {} | {}/{} | {}/{} | {} | {} / {} of {} / {} / {} of {} |\n", mode,
                     v["runs"].get<int>(), ms_json(v["success"]), ms_json(v["learning_fraction"], "{:.1f}", 100),
                     v["reacted_within_20"].get<int>(), v["breaking_changes"].get<int>(),
                     v["never_on_with_breaking_change"].get<int>(), v["runs_with_breaking_change"].get<int>(),
                     ms_json(v["learning_fraction_without_breaking_change"], "{:.1f}", 100), collapses_text(g),
                     g["shortfalls_after_breaking_change"].get<int>(), g["breaking_segments"].get<int>(),
                     g["shortfalls_elsewhere"].get<int>(), g["stuck"].get<int>(), g["segments"].get<int>());
  }
  return t + "\n";
}

std::string hallway_per_llp_table(const json& per_llp, const std::vector<std::int64_t>& llps,
                                  const std::vector<std::string>& groups) {
  std::string md = "| LLP |";
  for (const auto& g : groups) md += " " + g + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < groups.size(); ++i) md += "---|";
  md += "\n";
  for (auto p : llps) {
    md += fmt::format("| {} |", p);
    for (const auto& g : groups) {
      const json& v = per_llp[std::to_string(p)][g];
      md += fmt::format(" {:.3f}", v["success"]["mean"].get<double>());
      if (g.starts_with(learning_switch::mode_name(learning_switch::SwitchMode::kLearned)))  // its variants too
        md += fmt::format(", reacted {}/{}", v["reacted_within_20"].get<int>(), v["breaking_changes"].get<int>());
      md += " |";
    }
    md += "\n";
  }
  return md + "\n";
}

std::string hallway_deployment_section(const ReproducePlan& plan, double run_seconds, json& report) {
  json cross = score_cross_evaluation(plan.hallway, plan.hallway_runs, run_seconds);
  cross.erase("wall_time_s");
  for (auto& run : cross["runs"]) run["out"] = rel(plan.hallway.out / run["out"].get<std::string>(), plan.out);
  std::string note;
  for (const auto& v : plan.hallway.variants)
    note += fmt::format(" `learned, {}`: switches trained and deployed with `{}` on top of the default configuration "
                        "(same LLPs, seeds, schedules and budget).", v.name, v.origin);
  std::string md =
      "## Hallway: deployment, every switch mode and detector\n\n"
      "The cross-LLP protocol (`tdswitch evaluate --pretrain-seeds`, `docs/results/cross-llp.md` for the "
      "definitions): a change is *breaking* when the `off` run of the same LLP and seed succeeds less than 95 % "
      "of its segment; *reacted* when learning goes on at most 20 episodes after the segment's first failure. "
      "Each segment's last 100 episodes (its *tail*) are compared with `off` and `on` of the same LLP and seed: a "
      "*collapse* is more than 0.05 below both, a *shortfall* more than 0.05 below the better, *stuck* under 0.5 "
      "with learning off through its last 20 episodes (every such segment: `hallway/cross_evaluation.md`). "
      "Success and learning fraction are per run: mean (sd, min-max) over LLPs, switch seeds and deployment "
      "seeds. The full tables are in `hallway/cross_evaluation.md`." + note + "\n\n";
  const auto groups = hallway_deployment_groups(plan.hallway_modes, plan.hallway.variants, cross["overall"]);
  for (const auto& sc : plan.hallway_schedules)
    md += fmt::format("### {}\n\n", sc) + hallway_deployment_table(cross["schedules_summary"][sc], groups);
  md += "### Over every schedule\n\n" + hallway_deployment_table(cross["overall"], groups);
  md += "### Per LLP, pooled over the schedules: mean success\n\n" +
        hallway_per_llp_table(cross["per_llp"], plan.pretrain_seeds, groups);
  report["hallway"]["deploy"] = cross;
  // Fig. 6: the first switch's run on fig6 with the lowest success (the first of equals), so that
  // the figure shows a change that breaks the policy when there is one.
  double lowest = 2;
  for (const auto& run : cross["runs"])
    if (run["schedule"] == "fig6" && run["label"] == "learned-st1" && run["success"].get<double>() < lowest) {
      lowest = run["success"].get<double>();
      report["figures"]["fig6"] = {{"run", run["out"]}, {"agent", "sharon"}};
    }
  return md;
}

std::string hallway_per_change_section(const ReproducePlan& plan, json& report) {
  std::string md = fmt::format(
      "## Hallway: per change, beside the paper\n\nThe learned switch (every LLP, switch seed and deployment seed) on "
      "the fixed schedules. *Spike*: the largest raw per-episode td_std of each agent in the {} episodes from the "
      "change (*before*: the mean td_std of the {} episodes before it). The reaction and recovery columns count "
      "only runs that failed in the segment: episodes from the change and from the first failure until learning "
      "is on, and learning episodes from the change until the last-100 success is back at 0.95 and at 100 %. "
      "Values: mean (sd, min-max) [n; the spike counts each agent of each run].\n\n"
      "| schedule, change | environment | failed / runs | TD std spike (before) | change -> on | failure -> on | "
      "learning to 0.95 | learning to 100 % | paper |\n|---|---|---|---|---|---|---|---|---|\n",
      kSpikeEpisodes, kSpikeEpisodes);
  json per = json::object();
  ChangeStats pooled;
  for (const std::string sc : {"fig6", "hard"}) {
    json changes = json::array();
    const std::vector<ChangeStats> stats = schedule_change_stats(plan, sc, changes);
    for (std::size_t c = 0; c < stats.size(); ++c) {
      md += change_row(sc, c, changes[c], stats[c]);
      json j = change_stats_json(stats[c]);
      j["episode"] = changes[c]["episode"];
      j["environment"] = changes[c]["environment"];
      per[sc].push_back(j);
      pooled.add(stats[c]);
    }
  }
  md += paper_comparison(pooled);
  per["pooled"] = change_stats_json(pooled);
  report["hallway"]["per_change"] = per;
  return md;
}

}  // namespace tdswitch::studies
