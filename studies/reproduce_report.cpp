// The reproduction report: its title and plan, the territory's sections (pretraining, the Fig. 7
// protocol, deployment), the figures and the timing; the hallway's are in reproduce_report_hallway.cpp.
#include "switch/switch_modes.hpp"
#include "studies/reproduce_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <thread>

#include "assembly/parameters.hpp"
#include "assembly/source_commit.hpp"
#include "studies/reproduce_format.hpp"
#include "studies/reproduce_metrics.hpp"

namespace tdswitch::studies {

using assembly::source_commit;

namespace {

using nlohmann::json;
using namespace report_format;
// The oracle's column: its mode name (switch/switch_modes).
const std::string kOracle = learning_switch::mode_name(learning_switch::SwitchMode::kOracle);

// Territory Fig. 7, issue 24's criteria for the learned switch, per run: its defender |TD mean| at
// most 1 % above the oracle's at the same learning budget, its TD std no higher than off's, and
// learning in at most 65 % of the episodes.
constexpr double kMatchedOracleMargin = 0.01;
constexpr double kMaxLearningFraction = 0.65;

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

std::string load_average() {  // other processes share the cores: the timings are read with it
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one.empty() ? std::string("unknown") : one + " " + five + " " + fifteen;
}

// ---- Fig. 7 ---------------------------------------------------------------------------------

// The Fig. 7 runs' values per mode, and how many runs meet each criterion.
struct Fig7Tally {
  std::map<std::string, std::vector<double>> abs_td_mean, td_std, learning;
  std::vector<double> vs_on, vs_matched;
  int within2 = 0, std_ok = 0, learn_ok = 0, oracle_within2 = 0, matched_ok = 0, all_ok = 0;
};

// The values of mode `mode`, none when no run has it (the modes' table has a row for each mode).
const std::vector<double>& values_of(const std::map<std::string, std::vector<double>>& by_mode, const std::string& mode) {
  static const std::vector<double> none;
  const auto it = by_mode.find(mode);
  return it == by_mode.end() ? none : it->second;
}

std::string fig7_intro(std::int64_t period, const std::string& input, const std::string& reward, bool sees_outcome) {
  return fmt::format(
      "## Territory: the Fig. 7 protocol\n\n`territory-switch-train --set switch.mode=learned|off|on|oracle` per "
      "LLP and switch seed. The defender's mean per-episode |TD mean| and TD std, and the share of its episodes "
      "with learning on, over the episodes after the first change. Two oracles (analysis only) know the schedule: "
      "*oracle 600* learns in the first {} episodes after each change; *matched oracle* learns in the first "
      "round({} x f) episodes after each change, f the learned run's own learning fraction (its span is given), so "
      "that both spend the same learning budget. Issue 24's criteria per run: (a) the learned switch's |TD mean| at "
      "most {:.0f} % above the matched oracle's; (b) its TD std no higher than `off`'s; (c) learning in at most "
      "{:.0f} % of the episodes. The switch receives each episode's success (the defender's: it won, or the time ran "
      "out); with `switch.input={}`, `switch.reward={}` it {}. Figure `fig7.png`.\n\n"
      "| LLP | seed | learned: abs TD mean / TD std / learning | off | on | oracle 600 | matched oracle: span / abs TD "
      "mean / TD std | (a) learned vs matched oracle | (b) learned std - off | (c) learning <= {:.0f} % | all three |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n",
      kFig7OracleSpan, period, 100 * kMatchedOracleMargin, 100 * kMaxLearningFraction, input, reward,
      sees_outcome ? "uses it" : "does not use it (its state and reward are the TD statistics only)",
      100 * kMaxLearningFraction);
}

// The metrics of every mode of one (LLP, seed), against the criteria: the JSON row, its values in
// `tally`, and its Markdown row in `md`.
json fig7_row(std::pair<std::int64_t, std::int64_t> key, const std::map<std::string, std::filesystem::path>& runs,
              std::int64_t period, Fig7Tally& tally, std::string& md) {
  json row{{"llp", key.first}, {"seed", key.second}};
  for (const auto& [label, run] : runs) {  // the modes, and the matched oracle's run
    const std::string name = label == "oracle-matched" ? "oracle_matched" : label;
    row[name] = territory_metrics(run);
    tally.abs_td_mean[name].push_back(row[name]["abs_td_mean"].get<double>());
    tally.td_std[name].push_back(row[name]["td_std"].get<double>());
    tally.learning[name].push_back(row[name]["learning_fraction"].get<double>());
  }
  const json &learned = row["learned"], &on = row["on"], &off = row["off"], &matched = row["oracle_matched"];
  const double l = learned["abs_td_mean"].get<double>(), o = on["abs_td_mean"].get<double>();
  const double rel_on = o > 0 ? l / o - 1 : 0.0;
  tally.vs_on.push_back(rel_on);
  tally.within2 += rel_on <= 0.02;
  row["learned_vs_on"] = rel_on;
  const double oracle = row[kOracle]["abs_td_mean"].get<double>(), oracle_vs_on = o > 0 ? oracle / o - 1 : 0.0;
  row["oracle_vs_on"] = oracle_vs_on;
  tally.oracle_within2 += oracle_vs_on <= 0.02;
  // Issue 24's criteria.
  const double lfrac = learned["learning_fraction"].get<double>();
  const auto span = std::lround(static_cast<double>(period) * lfrac);
  const double mo = matched["abs_td_mean"].get<double>(), rel_matched = mo > 0 ? l / mo - 1 : 0.0;
  const double std_minus_off = learned["td_std"].get<double>() - off["td_std"].get<double>();
  const bool ok_a = rel_matched <= kMatchedOracleMargin, ok_b = std_minus_off <= 0, ok_c = lfrac <= kMaxLearningFraction;
  tally.vs_matched.push_back(rel_matched);
  tally.matched_ok += ok_a;
  tally.std_ok += ok_b;
  tally.learn_ok += ok_c;
  tally.all_ok += ok_a && ok_b && ok_c;
  row["matched_oracle_span"] = span;
  row["learned_vs_matched_oracle"] = rel_matched;
  row["td_std_minus_off"] = std_minus_off;
  row["criteria"] = {{"within_1_percent_of_matched_oracle", ok_a},
                     {"std_at_most_off", ok_b},
                     {"learning_at_most_65_percent", ok_c},
                     {"all", ok_a && ok_b && ok_c}};
  auto yn = [](bool b) { return b ? "yes" : "**no**"; };
  md += fmt::format(
      "| {} | {} | {:.4f} / {:.4f} / {:.1f} % | {:.4f} / {:.4f} | {:.4f} / {:.4f} | {:.4f} / {:.4f} | {} / {:.4f} / "
      "{:.4f} | {:+.2f} % {} | {:+.4f} {} | {} | {} |\n",
      key.first, key.second, l, learned["td_std"].get<double>(), 100 * lfrac, off["abs_td_mean"].get<double>(),
      off["td_std"].get<double>(), o, on["td_std"].get<double>(), oracle, row[kOracle]["td_std"].get<double>(), span, mo,
      matched["td_std"].get<double>(), 100 * rel_matched, yn(ok_a), std_minus_off, yn(ok_b),
      ok_c ? std::string("yes") : fmt::format("**no** (+{:.1f} points)", 100 * (lfrac - kMaxLearningFraction)),
      yn(ok_a && ok_b && ok_c));
  return row;
}

// The modes' table over runs and the criteria's counts, as Markdown; the modes' JSON in `modes`.
std::string fig7_summary(const Fig7Tally& t, int n, json& modes) {
  std::string md = "\n| mode | abs TD mean | TD std | learning fraction |\n|---|---|---|---|\n";
  const std::string columns[] = {"learned", "on", "off", kOracle, "oracle_matched"};
  for (const std::string& column : columns) {
    const auto& m = values_of(t.abs_td_mean, column);
    const auto& sd = values_of(t.td_std, column);
    const auto& lf = values_of(t.learning, column);
    md += fmt::format("| {} | {} | {} | {} |\n",
                      column == "oracle_matched" ? "matched oracle" : column == kOracle ? "oracle 600" : column,
                      ms(m, "{:.4f}"), ms(sd, "{:.4f}"), ms(lf));
    modes[column] = {{"abs_td_mean", spread_json(m)}, {"td_std", spread_json(sd)}, {"learning_fraction", spread_json(lf)}};
  }
  const Spread vm = spread(t.vs_matched);
  md += fmt::format(
      "\nIssue 24's criteria, seed by seed: (a) within {:.0f} % of the matched oracle in {}/{} runs (learned against "
      "it: {:+.2f} % on average, {:+.2f} % to {:+.2f} %); (b) TD std <= off in {}/{}; (c) learning <= {:.0f} % in "
      "{}/{}; all three in {}/{}. Issue 11's, for comparison: within 2 % of on in {}/{} (learned against on: {:+.1f} % "
      "on average); the oracle 600 is within 2 % of on in {}/{}.\n\n",
      100 * kMatchedOracleMargin, t.matched_ok, n, 100 * vm.mean, 100 * vm.min, 100 * vm.max, t.std_ok, n,
      100 * kMaxLearningFraction, t.learn_ok, n, t.all_ok, n, t.within2, n, 100 * spread(t.vs_on).mean,
      t.oracle_within2, n);
  return md;
}

}  // namespace

std::string reproduce_header_section(const ReproducePlan& plan, json& report) {
  report["command"] = plan.command;
  report["commit"] = source_commit();
  report["plan"] = {{"pretrain_seeds", plan.pretrain_seeds},
                    {"switch_seeds", plan.switch_seeds},
                    {"deploy_seeds", plan.deploy_seeds},
                    {"hallway_schedules", plan.hallway_schedules},
                    {"hallway_modes", plan.hallway_modes},
                    {"multi_llp_train_llps", plan.hallway.train_llps},
                    {"hallway_variants", variants_json(plan.hallway.variants)},
                    {"quick", plan.quick},
                    {"quick_sets", quick_sets_json(plan.quick)}};
  return "# Reproduction: every experiment of docs/design.md 5\n\n" +
         fmt::format("Generated by `{}` at commit `{}` (`docs/results/reproduce.md` explains the plan). Pretraining "
                     "seeds {} for each game; switch-training seeds {}; deployment seeds {}.{} Spreads are over seeds: "
                     "mean (sd, min-max).\n\n",
                     plan.command, source_commit(), join(plan.pretrain_seeds), join(plan.switch_seeds),
                     join(plan.deploy_seeds),
                     plan.quick ? " **Quick budget** (for CI; the numbers are not results): " + quick_sets_text() + "." : "");
}

std::string territory_pretraining_section(const ReproducePlan& plan, json& report) {
  json rows = json::array();
  std::vector<double> inv, tri, trd;
  std::string md =
      "## Territory: pretraining\n\n`territory-pretrain` (self-play) per seed: the invader's last-100 win "
      "ratio at the end, and each side greedy against a scripted opponent (trained, untrained).\n\n"
      "| seed | invader last-100 win ratio | invader vs pure-pursuit defender | defender vs straight-to-goal invader |\n"
      "|---|---|---|---|\n";
  for (const auto& j : plan.territory_runs.pretrain) {
    const experiments::RunSummary summary = experiments::read_run_summary(j.run.out / "summary.json");
    const json& s = summary.sections;  // "scripted_evaluation"
    json row{{"seed", j.seed}, {"invader_final_win_ratio", agent_summary(summary, "invader").final_success_ratio}};
    inv.push_back(row["invader_final_win_ratio"].get<double>());
    std::string a = "-", b = "-";
    if (s.contains("scripted_evaluation")) {
      const json& e = s["scripted_evaluation"];
      row["scripted_evaluation"] = e;
      tri.push_back(e["invader_vs_pure_pursuit_defender"]["trained"].get<double>());
      trd.push_back(e["defender_vs_straight_to_goal_invader"]["trained"].get<double>());
      a = fmt::format("{:.3f} ({:.3f})", tri.back(), e["invader_vs_pure_pursuit_defender"]["untrained"].get<double>());
      b = fmt::format("{:.3f} ({:.3f})", trd.back(), e["defender_vs_straight_to_goal_invader"]["untrained"].get<double>());
    }
    md += fmt::format("| {} | {:.2f} | {} | {} |\n", j.seed, inv.back(), a, b);
    rows.push_back(row);
  }
  md += fmt::format("| mean (sd) | {} | {} | {} |\n\n", ms(inv), ms(tri), ms(trd));
  report["territory"]["pretrain"] = {{"runs", rows},
                                     {"invader_final_win_ratio", spread_json(inv)},
                                     {"invader_vs_pure_pursuit_trained", spread_json(tri)},
                                     {"defender_vs_straight_to_goal_trained", spread_json(trd)}};
  return md;
}

std::string territory_fig7_section(const ReproducePlan& plan, json& report) {
  const auto period = assembly::read_parameters(plan.territory.config).experiment.switch_train.change_every;
  const std::string input = plan.territory.config.choice("switch.input");
  const std::string reward = plan.territory.config.choice("switch.reward");
  const bool sees_outcome = input == "outcome" || reward == "outcome";
  std::string md = fig7_intro(period, input, reward, sees_outcome);
  json rows = json::array();
  Fig7Tally tally;
  for (const auto& [key, runs] : plan.fig7_runs) rows.push_back(fig7_row(key, runs, period, tally, md));
  const int n = static_cast<int>(rows.size());
  json modes;
  md += fig7_summary(tally, n, modes);
  report["territory"]["fig7"] = {{"runs", rows},
                                 {"modes", modes},
                                 {"switch_input", input},
                                 {"switch_reward", reward},
                                 {"switch_uses_outcome", sees_outcome},
                                 {"learned_vs_matched_oracle", spread_json(tally.vs_matched)},
                                 {"criteria",
                                  {{"runs", n},
                                   {"within_1_percent_of_matched_oracle", tally.matched_ok},
                                   {"std_at_most_off", tally.std_ok},
                                   {"learning_at_most_65_percent", tally.learn_ok},
                                   {"all", tally.all_ok}}},
                                 {"learned_vs_on", spread_json(tally.vs_on)},
                                 {"within_2_percent_of_on", tally.within2},
                                 {"oracle_within_2_percent_of_on", tally.oracle_within2}};
  if (!plan.fig7_runs.empty()) {
    const auto& first = plan.fig7_runs.begin()->second;
    report["figures"]["fig7"] = {{"learned", rel(first.at("learned"), plan.out)}, {"off", rel(first.at("off"), plan.out)},
                                 {"on", rel(first.at("on"), plan.out)}, {"agent", "defender"}};
  }
  return md;
}

std::string territory_deployment_section(const ReproducePlan& plan, double run_seconds, json& report) {
  score_cross_evaluation(plan.territory, plan.territory_runs, run_seconds);  // writes territory/cross_evaluation.*
  std::string md =
      "## Territory: deployment (`territory-deploy`, schedule `shifts`)\n\nFrozen switches per LLP and switch "
      "seed, deployed on seeds " + join(plan.deploy_seeds) +
      ". The defender's |TD mean|, TD std and share of episodes with learning on after the first change, and "
      "the invader's win ratio, over runs.\n\n| mode | runs | abs TD mean | TD std | learning fraction | invader win ratio |\n"
      "|---|---|---|---|---|---|\n";
  std::map<std::string, std::vector<double>> m, sd, lf, w;
  std::vector<std::string> order;
  json rows = json::array();
  for (const auto& j : plan.territory_runs.deploy) {
    const std::string& g = j.group;
    if (std::find(order.begin(), order.end(), g) == order.end()) order.push_back(g);
    json t = territory_metrics(j.run.out);
    m[g].push_back(t["abs_td_mean"].get<double>());
    sd[g].push_back(t["td_std"].get<double>());
    lf[g].push_back(t["learning_fraction"].get<double>());
    w[g].push_back(t["invader_win_ratio"].get<double>());
    t["llp"] = j.llp;
    t["label"] = j.label;
    t["seed"] = j.seed;
    rows.push_back(t);
  }
  json modes;
  for (const auto& g : order) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", g, m[g].size(), ms(m[g], "{:.4f}"), ms(sd[g], "{:.4f}"),
                      ms(lf[g]), ms(w[g]));
    modes[g] = {{"abs_td_mean", spread_json(m[g])}, {"td_std", spread_json(sd[g])},
                {"learning_fraction", spread_json(lf[g])}, {"invader_win_ratio", spread_json(w[g])}};
  }
  report["territory"]["deploy"] = {{"runs", rows}, {"modes", modes}};
  return md + "\n";
}

std::string figures_section() {
  return "## Figures\n\n"
         "![pretraining](figures/pretrain.png)\n\n![Fig. 4](figures/fig4.png)\n\n![Fig. 5](figures/fig5.png)\n\n"
         "![Fig. 6](figures/fig6.png)\n\n![Fig. 7](figures/fig7.png)\n\n";
}

std::string timing_section(const ReproducePlan& plan, const ExecutionRecord& execution, double report_seconds,
                           json& report) {
  std::map<std::string, double> all_seconds;
  std::map<std::string, int> all_runs;
  for (const auto& session : execution.history["sessions"])
    for (const auto& p : session["phases"]) {
      all_seconds[p["phase"].get<std::string>()] += p["seconds"].get<double>();
      all_runs[p["phase"].get<std::string>()] += p["runs"].get<int>();
    }
  const std::size_t sessions = execution.history["sessions"].size();
  std::string md = fmt::format("## Wall time and machine\n\n| phase | runs done now | runs reused | wall time now (s) | "
                               "over all {} invocation(s) on this folder: runs, wall time (s) |\n|---|---|---|---|---|\n",
                               sessions);
  int reused = 0, ran = 0;
  double all_total = 0;
  json phase_json = json::array();
  for (const auto& p : execution.phases) {
    md += fmt::format("| {} | {} | {} | {:.1f} | {}, {:.1f} |\n", p.name, p.runs, p.reused, p.seconds, all_runs[p.name],
                      all_seconds[p.name]);
    phase_json.push_back({{"phase", p.name}, {"runs", p.runs}, {"reused", p.reused}, {"seconds", p.seconds},
                          {"all_sessions_runs", all_runs[p.name]}, {"all_sessions_seconds", all_seconds[p.name]}});
    reused += p.reused;
    ran += static_cast<int>(p.runs);
    all_total += all_seconds[p.name];
  }
  const unsigned cores = std::thread::hardware_concurrency();
  md += fmt::format("| report (tables) | | | {:.1f} | |\n\nRuns: {} done now, {} reused; {} threads. The runs took {:.0f} s "
                    "now, {:.0f} s over every invocation (`timing_history.json`; a phase cut by an interrupt is not "
                    "counted). Machine: {} cores (nproc), {}; load average at the end {}.\n",
                    report_seconds, ran, reused, plan.jobs, execution.run_seconds, all_total, cores, cpu_model(),
                    load_average());
  report["timing"] = {{"phases", phase_json},  {"report_seconds", report_seconds}, {"runs_seconds", execution.run_seconds},
                      {"all_sessions_runs_seconds", all_total}, {"sessions", sessions},
                      {"jobs", plan.jobs},     {"nproc", cores},                   {"cpu", cpu_model()},
                      {"load_average", load_average()}};
  return md;
}

ReproduceReport make_reproduce_report(const ReproducePlan& plan, const ExecutionRecord& execution) {
  const auto start = std::chrono::steady_clock::now();
  ReproduceReport r;
  json& j = r.json;
  std::string& md = r.markdown;
  md = reproduce_header_section(plan, j);
  md += hallway_pretraining_section(plan, j);
  md += hallway_switch_training_section(plan, j);
  md += hallway_deployment_section(plan, execution.run_seconds, j);
  md += hallway_per_change_section(plan, j);
  md += territory_pretraining_section(plan, j);
  md += territory_fig7_section(plan, j);
  md += territory_deployment_section(plan, execution.run_seconds, j);
  md += figures_section();
  const double report_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Timing last: everything above is a function of the runs; this is not.
  md += timing_section(plan, execution, report_seconds, j);
  return r;
}

}  // namespace tdswitch::studies
