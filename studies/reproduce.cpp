#include "studies/reproduce.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "studies/cross_evaluation.hpp"
#include "assembly/embedded_configs.hpp"
#include "experiments/experiments.hpp"
#include "studies/parallel_runs.hpp"
#include "experiments/run_output.hpp"
#include "experiments/segment_judgement.hpp"
#include "assembly/source_commit.hpp"
#include "studies/spread.hpp"

extern char** environ;

namespace tdswitch::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The cost of an episode (a weight unit of the plan: switch training counts its candidates and
// validations) relative to a hallway deployment episode, roughly measured on this machine, so that
// the progress bar's ETA holds over a mix of phases and games: pretraining episodes start long
// (an untrained LLP times out), territory episodes are short.
double episode_cost(const std::string& experiment) {
  if (experiment == "hallway-pretrain") return 1.6;
  if (experiment == "hallway-switch-train") return 0.9;
  if (experiment.rfind("territory", 0) == 0) return 0.7;
  return 1.0;
}
constexpr int kSpikeEpisodes = 20;  // the TD-std spike: the largest td_std in this many episodes after a change
constexpr double kFull = 1.0 - 1e-9;
constexpr int kOracleSpan = 600;  // territory Fig. 7: the fixed oracle's learning span after each change
// Territory Fig. 7, issue 24's criteria for the learned switch, per run: its defender |TD mean| at
// most 1 % above the oracle's at the same learning budget, its TD std no higher than off's, and
// learning in at most 65 % of the episodes.
constexpr double kMatchedOracleMargin = 0.01;
constexpr double kMaxLearningFraction = 0.65;

// The quick budget (--quick): the same plan with shorter training, for CI.
const std::vector<std::pair<std::string, std::string>> kQuickSets{
    {"pretrain.episodes", "3000"},         {"pretrain.checkpoint_episodes", "30"},
    {"pretrain.eval_episodes", "30"},      {"switch_train.episodes", "4000"},
    {"switch_train.candidates", "1"},      {"switch_train.validation_episodes", "600"},
    {"switch_train.screen_episodes", "10"}, {"switch.calibration_episodes", "50"}};
const std::vector<std::pair<std::string, std::string>> kQuickHallwaySets{{"pretrain.checkpoint_every", "1000"},
                                                                         {"switch_train.validate_every", "2000"}};

// The learned switches reported beside the hallway's default one (issue 24): the same LLPs, seeds,
// schedules and budget, with the config files of configs on top. Embedded: found from any
// working directory.
std::vector<SwitchVariant> hallway_variants() {
  std::vector<SwitchVariant> variants;
  for (const auto& [name, file] : {std::pair{"TD-only", "td-switch.yaml"}, {"paper", "paper-switch.yaml"}})
    variants.push_back({name, embedded_config(file), std::string("configs/") + file});
  return variants;
}
std::string variants_note(const std::vector<SwitchVariant>& variants) {
  std::string note;
  for (const auto& v : variants)
    note += fmt::format(" `learned, {}`: switches trained and deployed with `{}` on top of the default configuration "
                        "(same LLPs, seeds, schedules and budget).", v.name, v.origin);
  return note;
}

std::string quick_sets() {
  std::string s;
  for (const auto& [k, v] : kQuickSets) s += (s.empty() ? "" : ", ") + k + "=" + v;
  for (const auto& [k, v] : kQuickHallwaySets) s += ", " + k + "=" + v + " (hallway)";
  return s;
}
json quick_sets_json(bool quick) {  // per game, as --set arguments
  json out{{"hallway", json::array()}, {"territory", json::array()}};
  if (!quick) return out;
  for (const auto& [k, v] : kQuickSets)
    for (const char* game : {"hallway", "territory"}) out[game].push_back(k + "=" + v);
  for (const auto& [k, v] : kQuickHallwaySets) out["hallway"].push_back(k + "=" + v);
  out["territory"].push_back("switch_train.change_every=1000");
  return out;
}
json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw RunError(fmt::format("reproduce: cannot read {}", p.string()));
  return json::parse(in);
}
std::string rel(const fs::path& p, const fs::path& base) { return p.lexically_relative(base).generic_string(); }

// The columns of episodes.csv the report reads, per agent (episode e at index e - 1).
struct Series {
  std::vector<std::string> agents;
  std::vector<std::vector<double>> td_mean, td_std, success_ratio;
  std::vector<std::vector<char>> learning, success;
  int agent(const std::string& name) const {
    const auto it = std::find(agents.begin(), agents.end(), name);
    if (it == agents.end()) throw RunError("reproduce: episodes.csv has no agent " + name);
    return static_cast<int>(it - agents.begin());
  }
};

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

json spread_json(const std::vector<double>& v) { return to_json(spread(v)); }
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}
std::string ms(const std::vector<double>& v, const char* f = "{:.3f}") {  // "mean (sd)"
  if (v.empty()) return "-";
  const Spread s = spread(v);
  return fmt::format(fmt::runtime(std::string(f) + " (" + f + ")"), s.mean, s.std);
}
std::string ms_json(const json& s, const char* f = "{:.3f}", double scale = 1) {
  if (s.is_null() || s["n"].get<int>() == 0) return "-";
  return fmt::format(fmt::runtime(std::string(f) + " (sd " + f + ", " + f + "-" + f + ")"), scale * s["mean"].get<double>(),
                     scale * s["std"].get<double>(), scale * s["min"].get<double>(), scale * s["max"].get<double>());
}
std::string join(const std::vector<std::int64_t>& v) { return fmt::format("{}", fmt::join(v, ",")); }

struct Phase {
  std::string name;
  std::vector<CrossEvaluationJob> jobs;
  double seconds = 0;
  int reused = 0;
};

double cost(const CrossEvaluationJob& j) { return j.weight * episode_cost(j.run.experiment); }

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

// ---- Per change of a hallway deployment (the comparison with the paper's Fig. 4-6) -------------

struct ChangeStats {
  std::vector<double> spike, before, on_after_change, on_after_failure, learning_to_95, learning_to_100;
  int runs = 0, failed = 0, never_on = 0, not_95 = 0, not_100 = 0;
};

void add_change_stats(const json& change, const Series& s, ChangeStats& st) {
  const int begin = change["episode"].get<int>(), end = change["segment_end"].get<int>();
  ++st.runs;
  std::optional<int> failure, learning;
  for (const auto& [name, a] : change["agents"].items()) {
    if (!a["first_failure"].is_null()) failure = std::min(failure.value_or(1 << 30), a["first_failure"].get<int>());
    if (!a["first_learning"].is_null()) learning = std::min(learning.value_or(1 << 30), a["first_learning"].get<int>());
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
  const std::size_t i0 = static_cast<std::size_t>(s.agent(change["agents"].begin().key()));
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
  const json& a0 = change["agents"].begin().value();
  auto learning_until = [&](int stop) {
    int n = 0;
    for (int e = begin; e < stop; ++e) n += s.learning[i0][e - 1];
    return static_cast<double>(n);
  };
  if (a0["recovered_episode"].is_null()) ++st.not_95;
  else st.learning_to_95.push_back(learning_until(a0["recovered_episode"].get<int>()));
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

// The paper's values for the changes of `fig6` (its Fig. 6 text; the switch-training Figs. 4/5 give
// the general ones).
const char* paper_fig6(int change) {
  switch (change) {
    case 0: return "on after 13 episodes (514); 3 learning episodes in all";
    case 1: return "on the next episode; 184 episodes to adapt";
    case 2: return "134 learning episodes in all, settled at 2034";
    default: return "-";
  }
}

// ---- Hallway switch training (Figs. 4/5) ---------------------------------------------------

// A row of the switch-training table: the LLP(s) a switch is for ("llp6", "llps1-2-3"), and the variant.
std::string switch_row(const CrossEvaluationJob& j) {
  const std::string who = j.run.out.filename().string();
  const std::string llps = j.group == "learned, multi-LLP" ? who.substr(0, who.rfind("-seed")) : fmt::format("llp{}", j.llp);
  return j.variant.empty() ? llps : llps + ", " + j.variant;
}

// The switch-training runs of one table row.
struct TrainingRow {
  std::vector<double> learning, success, kept;
  std::string cells() const {
    return fmt::format("{} | {} | {} | {}", learning.size(), ms(learning), ms(success), ms(kept));
  }
};

std::string switch_training_section(const CrossEvaluationPlan& plan, const fs::path& out, json& report) {
  json runs = json::array();
  std::map<std::string, TrainingRow> rows;  // per LLP(s) and variant
  std::map<std::string, TrainingRow> pooled;  // over the plan's LLPs, per variant ("": the default switch)
  std::vector<std::string> order, variants;
  for (const auto& j : plan.train) {
    const json s = read_json(j.run.out / "summary.json");
    const double lf = s["team"]["learning_episodes"].get<double>() / s["team"]["episodes"].get<double>();
    const double su = s["team"]["success_overall"].get<double>();
    json entry{{"run", j.run.out.filename().string()}, {"group", j.group}, {"learning_fraction", lf}, {"success", su}};
    const std::string row = switch_row(j);
    std::vector<TrainingRow*> into{&rows[row]};
    if (std::find(order.begin(), order.end(), row) == order.end()) order.push_back(row);
    if (j.group != "learned, multi-LLP") {
      into.push_back(&pooled[j.variant]);
      if (std::find(variants.begin(), variants.end(), j.variant) == variants.end()) variants.push_back(j.variant);
    }
    for (TrainingRow* t : into) {
      t->learning.push_back(lf);
      t->success.push_back(su);
      if (s.contains("validation")) t->kept.push_back(s["validation"]["kept_score"].get<double>());
    }
    if (s.contains("validation")) entry["kept_score"] = s["validation"]["kept_score"];
    runs.push_back(entry);
  }
  std::string md =
      "## Hallway: switch training (Figs. 4 and 5)\n\n`hallway-switch-train` per LLP and switch seed, default "
      "pipeline and each variant (`learned, NAME` in the deployment tables): learning fraction and success over the "
      "training run, and the kept checkpoint's validation score. Figures `fig4.png` (the whole run of the first LLP's "
      "first default switch) and `fig5.png` (episodes 4,500-10,000 of it).\n\n| switches for | runs | learning "
      "fraction | success | kept validation score |\n|---|---|---|---|---|\n";
  for (const auto& row : order) md += fmt::format("| {} | {} |\n", row, rows[row].cells());
  json& section = report["hallway"]["switch_train"];
  section = {{"runs", runs}, {"learning_fraction", spread_json(pooled[""].learning)},
             {"success", spread_json(pooled[""].success)}, {"variants", json::object()}};
  for (const auto& v : variants) {
    md += fmt::format("| every LLP of the plan{} | {} |\n", v.empty() ? "" : ", " + v, pooled[v].cells());
    if (!v.empty())
      section["variants"][v] = {{"learning_fraction", spread_json(pooled[v].learning)}, {"success", spread_json(pooled[v].success)}};
  }
  if (!plan.train.empty()) report["figures"]["fig4"] = {{"run", rel(plan.train.front().run.out, out)}, {"agent", "sharon"}};
  return md + "\n";
}

// ---- The territory's Fig. 7 metrics ---------------------------------------------------------

json territory_metrics(const fs::path& run) {
  const json s = read_json(run / "summary.json");
  const Series series = read_series(run / "episodes.csv");
  const int d = series.agent("defender");
  const int first = s["changes"].empty() ? 1 : s["changes"][0]["episode"].get<int>();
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
          {"team_learning_fraction", s["team"]["learning_episodes"].get<double>() / s["team"]["episodes"].get<double>()},
          {"invader_win_ratio", s["agents"]["invader"]["success_overall"].get<double>()}};
}

// The oracle at a learned run's own learning budget: learning in the first round(P x f) episodes of
// every period of P episodes after a change, f the learned run's defender learning fraction after
// the first change (the oracle's own fraction there is then span / P). It depends on the learned
// run, so it is planned once that run is complete. A budget of 0 episodes is learning off.
CrossEvaluationJob matched_oracle_job(const CrossEvaluationJob& learned, const fs::path& out) {
  const double fraction = territory_metrics(learned.run.out)["learning_fraction"].get<double>();
  const auto period = learned.run.config.integer("switch_train.change_every");
  const auto span = static_cast<std::int64_t>(std::lround(static_cast<double>(period) * fraction));
  CrossEvaluationJob k = learned;
  k.run.out = out;
  k.run.config.set("switch.mode", span > 0 ? "oracle" : "off", "reproduce");
  if (span > 0) k.run.config.set("switch.min_on", std::to_string(span), "reproduce");
  k.label = "oracle-matched";
  return k;
}

void run_figures(const fs::path& out) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string tool = (self.parent_path() / "tdswitch-plot-report").string();
  const std::string dir = out.string();
  std::vector<char*> argv{const_cast<char*>(tool.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw RunError(fmt::format("reproduce: cannot start '{}'", tool));
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("reproduce: '{}' failed (exit status {})", tool, WEXITSTATUS(status)));
}

}  // namespace

void run_reproduce(const ReproduceRequest& r) {
  if (r.seeds < 1) throw ConfigError("reproduce: --seeds must be at least 1");
  if (r.jobs < 1) throw ConfigError("reproduce: --jobs must be at least 1");
  prepare_output_folder(r.out);
  const int seeds = r.quick ? 1 : r.seeds;
  const bool multi = r.multi_llp && !r.quick;
  std::vector<std::int64_t> pretrain_seeds;
  for (int i = 0; i < seeds; ++i) pretrain_seeds.push_back(6 + i);
  const std::vector<std::int64_t> switch_seeds = r.quick ? std::vector<std::int64_t>{1} : std::vector<std::int64_t>{1, 2, 3};
  const std::vector<std::int64_t> deploy_seeds =
      r.quick ? std::vector<std::int64_t>{11} : std::vector<std::int64_t>{11, 12, 13};
  const std::vector<std::string> hallway_modes{"learned",   "off",         "on",           "threshold",
                                               "scaled-threshold", "cusum", "page-hinkley", "adwin", "success-threshold"};
  const std::vector<std::string> hallway_schedules{"fig6", "hard", "random500", "every300"};

  auto request_for = [&](const std::string& game) {
    CrossEvaluationRequest c;
    c.out = r.out / game;
    c.game = game;
    c.config = Config(game);
    if (r.quick) {
      for (const auto& [k, v] : kQuickSets) c.config.set(k, v, "reproduce --quick");
      if (game == "hallway")
        for (const auto& [k, v] : kQuickHallwaySets) c.config.set(k, v, "reproduce --quick");
      else
        c.config.set("switch_train.change_every", "1000", "reproduce --quick");
    }
    c.pretrain_seeds = pretrain_seeds;
    c.switch_seeds = switch_seeds;
    c.seeds = deploy_seeds;
    c.jobs = r.jobs;
    c.quiet = true;
    return c;
  };
  CrossEvaluationRequest hallway = request_for("hallway");
  hallway.schedules = hallway_schedules;
  hallway.modes = hallway_modes;
  if (multi) hallway.train_llps = {1, 2, 3};
  hallway.variants = hallway_variants();
  CrossEvaluationRequest territory = request_for("territory");
  territory.schedules = {"shifts"};
  territory.modes = {"learned", "off", "on"};
  prepare_output_folder(hallway.out);
  const CrossEvaluationPlan hplan = plan_cross_evaluation(hallway);
  const CrossEvaluationPlan tplan = plan_cross_evaluation(territory);
  // Fig. 7: territory-switch-train with learning off and always on, beside the learned switch's run
  // (the cross-LLP plan's switch training of the same LLP and seed).
  std::vector<CrossEvaluationJob> fig7;
  std::map<std::pair<std::int64_t, std::int64_t>, std::map<std::string, fs::path>> fig7_runs;  // (llp, seed) -> mode -> run
  std::vector<std::pair<const CrossEvaluationJob*, fs::path>> fig7_matched;  // learned run -> its matched oracle's out
  for (const auto& j : tplan.train) {
    const std::int64_t llp = j.llp;
    fig7_runs[{llp, j.seed}]["learned"] = j.run.out;
    for (const std::string mode : {"off", "on", "oracle"}) {
      CrossEvaluationJob k = j;
      k.run.out = territory.out / "fig7" / fmt::format("llp{}-seed{}-{}", llp, j.seed, mode);
      k.run.config.set("switch.mode", mode, "reproduce");
      // The oracle knows the schedule: on for the first 600 of every 1,000 episodes after a change,
      // the most a switch learning 60 % of the time could do (docs/results/cross-llp.md).
      if (mode == "oracle") k.run.config.set("switch.min_on", std::to_string(kOracleSpan), "reproduce");
      k.llp = llp;
      k.label = mode;
      fig7_runs[{llp, j.seed}][mode] = k.run.out;
      fig7.push_back(std::move(k));
    }
    // The oracle at this run's own learning budget (issue 24): planned once the learned run is done.
    const fs::path matched = territory.out / "fig7" / fmt::format("llp{}-seed{}-oracle-matched", llp, j.seed);
    fig7_runs[{llp, j.seed}]["oracle-matched"] = matched;
    fig7_matched.emplace_back(&j, matched);
  }

  std::vector<Phase> phases(3);
  phases[0].name = "pretraining";
  phases[1].name = "switch training";
  phases[2].name = "deployment";
  for (const auto* plan : {&hplan, &tplan}) {
    phases[0].jobs.insert(phases[0].jobs.end(), plan->pretrain.begin(), plan->pretrain.end());
    phases[1].jobs.insert(phases[1].jobs.end(), plan->train.begin(), plan->train.end());
    phases[2].jobs.insert(phases[2].jobs.end(), plan->deploy.begin(), plan->deploy.end());
  }
  phases[1].jobs.insert(phases[1].jobs.end(), fig7.begin(), fig7.end());
  // Only what is left to do counts for the bar; the longest runs first keep both threads busy.
  double total = 0;
  int count = 0;
  auto keep_todo = [](Phase& p, std::vector<CrossEvaluationJob> jobs) {
    std::vector<CrossEvaluationJob> todo = std::move(p.jobs);
    for (auto& j : jobs)
      if (run_is_complete(j.run)) ++p.reused;
      else todo.push_back(std::move(j));
    std::stable_sort(todo.begin(), todo.end(), [](const auto& a, const auto& b) { return cost(a) > cost(b); });
    p.jobs = std::move(todo);
  };
  for (auto& p : phases) {
    keep_todo(p, std::exchange(p.jobs, {}));
    for (const auto& j : p.jobs) total += cost(j);
    count += static_cast<int>(p.jobs.size());
  }
  // The territory's budget-matched oracles run with the deployments, once the switch training that
  // sets their budget is done; the bar counts those whose learned run is not done yet as to do.
  std::vector<std::pair<const CrossEvaluationJob*, fs::path>> matched_later;
  {
    std::vector<CrossEvaluationJob> now;
    for (const auto& [learned, out] : fig7_matched)
      if (run_is_complete(learned->run)) {
        now.push_back(matched_oracle_job(*learned, out));
      } else {
        matched_later.emplace_back(learned, out);
        total += cost(*learned);
        ++count;
      }
    const std::size_t before = phases[2].jobs.size();
    keep_todo(phases[2], std::move(now));
    for (std::size_t i = before; i < phases[2].jobs.size(); ++i) ++count;
    for (const auto& j : phases[2].jobs)
      if (j.label == "oracle-matched") total += cost(j);
  }
  RunsProgress progress(total, count, r.quiet, "reproduce");
  const auto start = std::chrono::steady_clock::now();
  // The wall time of every invocation on this folder, phase by phase as each ends, so that a
  // reproduction made in several sessions still reports what its runs cost.
  const fs::path history_file = r.out / "timing_history.json";
  json history = fs::exists(history_file) ? read_json(history_file) : json{{"sessions", json::array()}};
  history["sessions"].push_back({{"jobs", r.jobs}, {"phases", json::array()}});
  for (auto& p : phases) {
    const auto t0 = std::chrono::steady_clock::now();
    if (&p == &phases[2] && !matched_later.empty()) {
      std::vector<CrossEvaluationJob> now;
      for (const auto& [learned, out] : matched_later) now.push_back(matched_oracle_job(*learned, out));
      const int reused = p.reused;
      keep_todo(p, std::move(now));
      for (int i = reused; i < p.reused; ++i) progress.finished(cost(*matched_later.front().first));  // done before
    }
    run_in_parallel(
        p.jobs.size(), r.jobs, [&](std::size_t i) { run_unless_complete(p.jobs[i].run); },
        [&](std::size_t i) { return cost(p.jobs[i]); }, [&](std::size_t i) { return p.jobs[i].run.out.string(); },
        progress);
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    history["sessions"].back()["phases"].push_back({{"phase", p.name}, {"runs", p.jobs.size()}, {"seconds", p.seconds}});
    write_file_atomically(history_file, history.dump(2) + "\n");
  }
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // ---- The report --------------------------------------------------------------------------
  const auto report_start = std::chrono::steady_clock::now();
  json report;
  report["command"] = r.quick ? std::string("tdswitch reproduce --quick")
                              : fmt::format("tdswitch reproduce --seeds {}{}", r.seeds, multi ? "" : " --no-multi-llp");
  report["commit"] = source_commit();
  report["plan"] = {{"pretrain_seeds", pretrain_seeds},
                    {"switch_seeds", switch_seeds},
                    {"deploy_seeds", deploy_seeds},
                    {"hallway_schedules", hallway_schedules},
                    {"hallway_modes", hallway_modes},
                    {"multi_llp_train_llps", hallway.train_llps},
                    {"hallway_variants", variants_json(hallway.variants)},
                    {"quick", r.quick},
                    {"quick_sets", quick_sets_json(r.quick)}};
  std::string md = "# Reproduction: every experiment of SPEC section 5\n\n";
  md += fmt::format(
      "Generated by `{}` at commit `{}` (`docs/results/reproduce.md` explains the plan). Pretraining seeds {} for each game; "
      "switch-training seeds {}; deployment seeds {}.{} Spreads are over seeds: mean (sd, min-max).\n\n",
      report["command"].get<std::string>(), source_commit(), join(pretrain_seeds), join(switch_seeds), join(deploy_seeds),
      r.quick ? " **Quick budget** (for CI; the numbers are not results): " + quick_sets() + "." : "");

  // Hallway pretraining.
  {
    json rows = json::array();
    std::vector<double> kept, greedy, first95;
    md += "## Hallway: pretraining\n\n`hallway-pretrain` per seed: the greedy success at every checkpoint "
          "(figure `pretrain.png`), the checkpoint kept and a greedy evaluation of it.\n\n"
          "| seed | first checkpoint >= 0.95 | kept checkpoint (greedy success) | greedy evaluation |\n|---|---|---|---|\n";
    for (const auto& j : hplan.pretrain) {
      const json s = read_json(j.run.out / "summary.json");
      json row{{"seed", j.seed}, {"curve", json::array()}};
      std::optional<int> f95;
      if (s.contains("checkpoints")) {
        for (const auto& c : s["checkpoints"]["list"]) {
          row["curve"].push_back({c["episode"], c["greedy_success"]});
          if (!f95 && c["greedy_success"].get<double>() >= 0.95) f95 = c["episode"].get<int>();
        }
        row["kept_episode"] = s["checkpoints"]["kept_episode"];
        row["kept_greedy_success"] = s["checkpoints"]["kept_greedy_success"];
        kept.push_back(s["checkpoints"]["kept_greedy_success"].get<double>());
      }
      row["first_checkpoint_95"] = f95 ? json(*f95) : json(nullptr);
      if (f95) first95.push_back(*f95);
      row["greedy_evaluation"] = s.contains("greedy_evaluation") ? s["greedy_evaluation"]["success_ratio"] : json(nullptr);
      const bool in_plan = std::find(pretrain_seeds.begin(), pretrain_seeds.end(), j.seed) != pretrain_seeds.end();
      row["for_multi_llp_switch_only"] = !in_plan;
      if (!in_plan) {  // LLPs 1-3 of the multi-LLP switch: listed, not in the plan's means
        if (f95) first95.pop_back();
        if (row.contains("kept_greedy_success")) kept.pop_back();
      } else if (!row["greedy_evaluation"].is_null()) {
        greedy.push_back(row["greedy_evaluation"].get<double>());
      }
      md += fmt::format("| {}{} | {} | {} ({}) | {} |\n", j.seed, in_plan ? "" : " (multi-LLP switch)", f95 ? fmt::format("{}", *f95) : "never",
                        row.value("kept_episode", json(nullptr)).dump(),
                        row.contains("kept_greedy_success") ? fmt::format("{:.2f}", row["kept_greedy_success"].get<double>()) : "-",
                        row["greedy_evaluation"].is_null() ? "-" : fmt::format("{:.3f}", row["greedy_evaluation"].get<double>()));
      rows.push_back(row);
    }
    md += fmt::format("| mean (sd), seeds {} | {} | ({}) | {} |\n\n", join(pretrain_seeds), ms(first95, "{:.0f}"),
                      ms(kept, "{:.3f}"), ms(greedy));
    report["hallway"]["pretrain"] = {{"runs", rows},
                                     {"kept_greedy_success", spread_json(kept)},
                                     {"greedy_evaluation", spread_json(greedy)}};
  }
  // Hallway switch training (Figs. 4/5).
  md += switch_training_section(hplan, r.out, report);
  // Hallway deployment: the cross-LLP tables.
  {
    json cross = score_cross_evaluation(hallway, hplan, run_seconds);
    cross.erase("wall_time_s");
    for (auto& run : cross["runs"]) run["out"] = rel(hallway.out / run["out"].get<std::string>(), r.out);
    md += "## Hallway: deployment, every switch mode and detector\n\n"
          "The cross-LLP protocol (`tdswitch evaluate --pretrain-seeds`, `docs/results/cross-llp.md` for the "
          "definitions): a change is *breaking* when the `off` run of the same LLP and seed succeeds less than 95 % "
          "of its segment; *reacted* when learning goes on at most 20 episodes after the segment's first failure. "
          "Each segment's last 100 episodes (its *tail*) are compared with `off` and `on` of the same LLP and seed: a "
          "*collapse* is more than 0.05 below both, a *shortfall* more than 0.05 below the better, *stuck* under 0.5 "
          "with learning off through its last 20 episodes (every such segment: `hallway/cross_evaluation.md`). "
          "Success and learning fraction are per run: mean (sd, min-max) over LLPs, switch seeds and deployment "
          "seeds. The full tables are in `hallway/cross_evaluation.md`." + variants_note(hallway.variants) + "\n\n";
    const char* head =
        "| mode | runs | success | learning fraction (%) | reacted within 20 / breaking | never on / runs with a "
        "breaking change | learning without a breaking change (%) | segments: collapsed (summed depth, worst tail) / "
        "short after a breaking change / short elsewhere / stuck |\n|---|---|---|---|---|---|---|---|\n";
    std::vector<std::string> groups;  // the plan's order, not the JSON's
    for (const auto& m : hallway_modes) {
      if (cross["overall"].contains(m)) groups.push_back(m);
      if (m != "learned") continue;
      if (cross["overall"].contains("learned, multi-LLP")) groups.push_back("learned, multi-LLP");
      for (const auto& v : hallway.variants) groups.push_back("learned, " + v.name);
    }
    auto rows = [&](const json& table) {
      std::string t = head;
      for (const auto& mode : groups) {
        if (!table.contains(mode)) continue;
        const json& v = table[mode];
        const json& g = v["segments"];
        t += fmt::format("| {} | {} | {} | {} | {}/{} | {}/{} | {} | {} / {} of {} / {} / {} of {} |\n", mode,
                         v["runs"].get<int>(), ms_json(v["success"]), ms_json(v["learning_fraction"], "{:.1f}", 100),
                         v["reacted_within_20"].get<int>(), v["breaking_changes"].get<int>(),
                         v["never_on_with_breaking_change"].get<int>(), v["runs_with_breaking_change"].get<int>(),
                         ms_json(v["learning_fraction_without_breaking_change"], "{:.1f}", 100),
                         collapses_text(g), g["shortfalls_after_breaking_change"].get<int>(),
                         g["breaking_segments"].get<int>(), g["shortfalls_elsewhere"].get<int>(), g["stuck"].get<int>(),
                         g["segments"].get<int>());
      }
      return t + "\n";
    };
    for (const auto& sc : hallway_schedules) md += fmt::format("### {}\n\n", sc) + rows(cross["schedules_summary"][sc]);
    md += "### Over every schedule\n\n" + rows(cross["overall"]);
    md += "### Per LLP, pooled over the schedules: mean success\n\n| LLP |";
    for (const auto& g : groups) md += " " + g + " |";
    md += "\n|---|" + [&] { std::string s; for (size_t i = 0; i < groups.size(); ++i) s += "---|"; return s; }() + "\n";
    for (auto p : pretrain_seeds) {
      md += fmt::format("| {} |", p);
      for (const auto& g : groups) {
        const json& v = cross["per_llp"][std::to_string(p)][g];
        md += fmt::format(" {:.3f}", v["success"]["mean"].get<double>());
        if (g.rfind("learned", 0) == 0) md += fmt::format(", reacted {}/{}", v["reacted_within_20"].get<int>(), v["breaking_changes"].get<int>());
        md += " |";
      }
      md += "\n";
    }
    md += "\n";
    report["hallway"]["deploy"] = cross;
    // Fig. 6: the first switch's run on fig6 with the lowest success (the first of equals), so that
    // the figure shows a change that breaks the policy when there is one.
    double lowest = 2;
    for (const auto& run : cross["runs"])
      if (run["schedule"] == "fig6" && run["label"] == "learned-st1" && run["success"].get<double>() < lowest) {
        lowest = run["success"].get<double>();
        report["figures"]["fig6"] = {{"run", run["out"]}, {"agent", "sharon"}};
      }
  }
  // Per change, beside the paper.
  {
    md += fmt::format(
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
      std::vector<ChangeStats> stats;
      json env = json::array();
      for (const auto& j : hplan.deploy) {
        if (j.schedule != sc || j.group != "learned") continue;
        const json s = read_json(j.run.out / "summary.json");
        const Series series = read_series(j.run.out / "episodes.csv");
        if (stats.empty()) {
          stats.resize(s["changes"].size());
          for (const auto& c : s["changes"]) env.push_back({{"episode", c["episode"]}, {"environment", c["environment"]}});
        }
        for (std::size_t c = 0; c < stats.size() && c < s["changes"].size(); ++c)
          add_change_stats(s["changes"][c], series, stats[c]);
      }
      for (std::size_t c = 0; c < stats.size(); ++c) {
        const ChangeStats& st = stats[c];
        auto cell = [](const std::vector<double>& v, const char* f) {
          if (v.empty()) return std::string("-");
          const Spread s = spread(v);
          return fmt::format(fmt::runtime(std::string(f) + " (" + f + ", " + f + "-" + f + ") [{}]"), s.mean, s.std, s.min,
                             s.max, s.n);
        };
        std::string e;
        for (const auto& [k, v] : env[c]["environment"].items()) e += fmt::format("{}{} {:g}", e.empty() ? "" : ", ", k, v.get<double>());
        md += fmt::format("| {} at {} | {} | {}/{} | {} ({}) | {} | {} | {}{} | {}{} | {} |\n", sc,
                          env[c]["episode"].get<int>(), e, st.failed, st.runs, cell(st.spike, "{:.3f}"),
                          st.before.empty() ? "-" : fmt::format("{:.3f}", spread(st.before).mean),
                          cell(st.on_after_change, "{:.1f}"), cell(st.on_after_failure, "{:.1f}"),
                          cell(st.learning_to_95, "{:.1f}"), st.not_95 ? fmt::format(", {} not back", st.not_95) : "",
                          cell(st.learning_to_100, "{:.1f}"), st.not_100 ? fmt::format(", {} not back", st.not_100) : "",
                          sc == "fig6" ? paper_fig6(static_cast<int>(c)) : "-");
        json j = change_stats_json(st);
        j["episode"] = env[c]["episode"];
        j["environment"] = env[c]["environment"];
        per[sc].push_back(j);
        for (auto [dst, src] : {std::pair{&pooled.spike, &st.spike}, {&pooled.before, &st.before},
                                {&pooled.on_after_change, &st.on_after_change}, {&pooled.on_after_failure, &st.on_after_failure},
                                {&pooled.learning_to_95, &st.learning_to_95}, {&pooled.learning_to_100, &st.learning_to_100}})
          dst->insert(dst->end(), src->begin(), src->end());
        pooled.runs += st.runs;
        pooled.failed += st.failed;
        pooled.never_on += st.never_on;
        pooled.not_95 += st.not_95;
        pooled.not_100 += st.not_100;
      }
    }
    const Spread spike = spread(pooled.spike), before = spread(pooled.before), on = spread(pooled.on_after_change),
                 l95 = spread(pooled.learning_to_95), l100 = spread(pooled.learning_to_100);
    md += fmt::format(
        "| paper (Figs. 4-6) | | | about 2.07 | 1-14 | next episode | | 3-5 (small changes) to 134-184 (large) | |\n\n"
        "**Where ours differ.** Our TD-std spike after a change is {:.3f} on average ({:.3f}-{:.3f}), {:.1f} times the "
        "level before the change ({:.3f}). The paper reports one spike to 2.07 (Fig. 5) and a std settling near 0.3 "
        "after a large change (Fig. 6): its TD scale is about ten times ours, which SPEC's prototype found too (it "
        "never saw 2.07). The TD scale follows the reward scale and the critic's inputs, which the paper does not "
        "fully give, so only the rise relative to the level before a change compares. Where the policy failed, learning "
        "went on {:.1f} episodes after the first failure on average (median {:.0f}) and {:.1f} after the change "
        "(median {:.0f}, range {:.0f}-{:.0f}; the first failure can come long after the change); {} of {} failing "
        "segments never turned it on. The paper's switch was on within 1-14 episodes of its changes. Recovery to 0.95 took {:.1f} learning episodes on average and to 100 % {:.1f} ({:.0f}-{:.0f}; "
        "{} segments not back at 100 % before the next change), against the paper's 3-5 for small changes and "
        "134-184 for large ones: the paper's counts are single runs, ours are over every run that failed.\n\n",
        spike.mean, spike.min, spike.max, before.mean > 0 ? spike.mean / before.mean : 0.0, before.mean,
        spread(pooled.on_after_failure).mean, median(pooled.on_after_failure), on.mean, median(pooled.on_after_change),
        on.min, on.max, pooled.never_on, pooled.failed, l95.mean, l100.mean, l100.min, l100.max, pooled.not_100);
    per["pooled"] = change_stats_json(pooled);
    report["hallway"]["per_change"] = per;
  }
  // Territory pretraining.
  {
    json rows = json::array();
    std::vector<double> inv, tri, trd;
    md += "## Territory: pretraining\n\n`territory-pretrain` (self-play) per seed: the invader's last-100 win "
          "ratio at the end, and each side greedy against a scripted opponent (trained, untrained).\n\n"
          "| seed | invader last-100 win ratio | invader vs pure-pursuit defender | defender vs straight-to-goal invader |\n"
          "|---|---|---|---|\n";
    for (const auto& j : tplan.pretrain) {
      const json s = read_json(j.run.out / "summary.json");
      json row{{"seed", j.seed}, {"invader_final_win_ratio", s["agents"]["invader"]["final_success_ratio"]}};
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
  }
  // Territory Fig. 7.
  {
    const auto period = territory.config.integer("switch_train.change_every");
    const std::string input = territory.config.choice("switch.input"), reward = territory.config.choice("switch.reward");
    const bool sees_outcome = input == "outcome" || input == "outcome-span" || reward == "outcome";
    md += fmt::format(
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
        kOracleSpan, period, 100 * kMatchedOracleMargin, 100 * kMaxLearningFraction, input, reward,
        sees_outcome ? "uses it" : "does not use it (its state and reward are the TD statistics only)",
        100 * kMaxLearningFraction);
    json rows = json::array();
    std::map<std::string, std::vector<double>> m, sd, lf;
    std::vector<double> vs_on, vs_matched;
    int within2 = 0, std_ok = 0, learn_ok = 0, oracle_within2 = 0, matched_ok = 0, all_ok = 0;
    for (const auto& [key, runs] : fig7_runs) {
      json row{{"llp", key.first}, {"seed", key.second}};
      for (const auto& [mode, run] : runs) {
        const std::string name = mode == "oracle-matched" ? "oracle_matched" : mode;
        row[name] = territory_metrics(run);
        m[name].push_back(row[name]["abs_td_mean"].get<double>());
        sd[name].push_back(row[name]["td_std"].get<double>());
        lf[name].push_back(row[name]["learning_fraction"].get<double>());
      }
      const json &learned = row["learned"], &on = row["on"], &off = row["off"], &matched = row["oracle_matched"];
      const double l = learned["abs_td_mean"].get<double>(), o = on["abs_td_mean"].get<double>();
      const double rel_on = o > 0 ? l / o - 1 : 0.0;
      vs_on.push_back(rel_on);
      within2 += rel_on <= 0.02;
      row["learned_vs_on"] = rel_on;
      const double oracle = row["oracle"]["abs_td_mean"].get<double>(), oracle_vs_on = o > 0 ? oracle / o - 1 : 0.0;
      row["oracle_vs_on"] = oracle_vs_on;
      oracle_within2 += oracle_vs_on <= 0.02;
      // Issue 24's criteria.
      const double lfrac = learned["learning_fraction"].get<double>();
      const auto span = std::lround(static_cast<double>(period) * lfrac);
      const double mo = matched["abs_td_mean"].get<double>(), rel_matched = mo > 0 ? l / mo - 1 : 0.0;
      const double std_minus_off = learned["td_std"].get<double>() - off["td_std"].get<double>();
      const bool ok_a = rel_matched <= kMatchedOracleMargin, ok_b = std_minus_off <= 0, ok_c = lfrac <= kMaxLearningFraction;
      vs_matched.push_back(rel_matched);
      matched_ok += ok_a;
      std_ok += ok_b;
      learn_ok += ok_c;
      all_ok += ok_a && ok_b && ok_c;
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
          off["td_std"].get<double>(), o, on["td_std"].get<double>(), oracle, row["oracle"]["td_std"].get<double>(), span,
          mo, matched["td_std"].get<double>(), 100 * rel_matched, yn(ok_a), std_minus_off, yn(ok_b),
          ok_c ? std::string("yes") : fmt::format("**no** (+{:.1f} points)", 100 * (lfrac - kMaxLearningFraction)),
          yn(ok_a && ok_b && ok_c));
      rows.push_back(row);
    }
    md += "\n| mode | abs TD mean | TD std | learning fraction |\n|---|---|---|---|\n";
    json modes;
    for (const std::string mode : {"learned", "on", "off", "oracle", "oracle_matched"}) {
      md += fmt::format("| {} | {} | {} | {} |\n", mode == "oracle_matched" ? "matched oracle" : mode == "oracle" ? "oracle 600" : mode,
                        ms(m[mode], "{:.4f}"), ms(sd[mode], "{:.4f}"), ms(lf[mode]));
      modes[mode] = {{"abs_td_mean", spread_json(m[mode])}, {"td_std", spread_json(sd[mode])},
                     {"learning_fraction", spread_json(lf[mode])}};
    }
    const int n = static_cast<int>(rows.size());
    const Spread vm = spread(vs_matched);
    md += fmt::format(
        "\nIssue 24's criteria, seed by seed: (a) within {:.0f} % of the matched oracle in {}/{} runs (learned against "
        "it: {:+.2f} % on average, {:+.2f} % to {:+.2f} %); (b) TD std <= off in {}/{}; (c) learning <= {:.0f} % in "
        "{}/{}; all three in {}/{}. Issue 11's, for comparison: within 2 % of on in {}/{} (learned against on: {:+.1f} % "
        "on average); the oracle 600 is within 2 % of on in {}/{}.\n\n",
        100 * kMatchedOracleMargin, matched_ok, n, 100 * vm.mean, 100 * vm.min, 100 * vm.max, std_ok, n,
        100 * kMaxLearningFraction, learn_ok, n, all_ok, n, within2, n, 100 * spread(vs_on).mean, oracle_within2, n);
    report["territory"]["fig7"] = {{"runs", rows},
                                   {"modes", modes},
                                   {"switch_input", input},
                                   {"switch_reward", reward},
                                   {"switch_uses_outcome", sees_outcome},
                                   {"learned_vs_matched_oracle", spread_json(vs_matched)},
                                   {"criteria",
                                    {{"runs", n},
                                     {"within_1_percent_of_matched_oracle", matched_ok},
                                     {"std_at_most_off", std_ok},
                                     {"learning_at_most_65_percent", learn_ok},
                                     {"all", all_ok}}},
                                   {"learned_vs_on", spread_json(vs_on)},
                                   {"within_2_percent_of_on", within2},
                                   {"oracle_within_2_percent_of_on", oracle_within2}};
    if (!fig7_runs.empty()) {
      const auto& first = fig7_runs.begin()->second;
      report["figures"]["fig7"] = {{"learned", rel(first.at("learned"), r.out)}, {"off", rel(first.at("off"), r.out)},
                                   {"on", rel(first.at("on"), r.out)}, {"agent", "defender"}};
    }
  }
  // Territory deployment.
  {
    json cross = score_cross_evaluation(territory, tplan, run_seconds);
    md += "## Territory: deployment (`territory-deploy`, schedule `shifts`)\n\nFrozen switches per LLP and switch "
          "seed, deployed on seeds " + join(deploy_seeds) +
          ". The defender's |TD mean|, TD std and share of episodes with learning on after the first change, and "
          "the invader's win ratio, over runs.\n\n| mode | runs | abs TD mean | TD std | learning fraction | invader win ratio |\n"
          "|---|---|---|---|---|---|\n";
    std::map<std::string, std::vector<double>> m, sd, lf, w;
    std::vector<std::string> order;
    json rows = json::array();
    for (const auto& j : tplan.deploy) {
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
    md += "\n";
    report["territory"]["deploy"] = {{"runs", rows}, {"modes", modes}};
  }
  md += "## Figures\n\n"
        "![pretraining](figures/pretrain.png)\n\n![Fig. 4](figures/fig4.png)\n\n![Fig. 5](figures/fig5.png)\n\n"
        "![Fig. 6](figures/fig6.png)\n\n![Fig. 7](figures/fig7.png)\n\n";
  const double report_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - report_start).count();

  // Timing last: everything above is a function of the runs; this is not.
  int reused = 0, ran = 0;
  json phase_json = json::array();
  std::map<std::string, double> all_seconds;
  std::map<std::string, int> all_runs;
  for (const auto& session : history["sessions"])
    for (const auto& p : session["phases"]) {
      all_seconds[p["phase"].get<std::string>()] += p["seconds"].get<double>();
      all_runs[p["phase"].get<std::string>()] += p["runs"].get<int>();
    }
  const std::size_t sessions = history["sessions"].size();
  md += fmt::format("## Wall time and machine\n\n| phase | runs done now | runs reused | wall time now (s) | over all {} "
                    "invocation(s) on this folder: runs, wall time (s) |\n|---|---|---|---|---|\n",
                    sessions);
  double all_total = 0;
  for (const auto& p : phases) {
    md += fmt::format("| {} | {} | {} | {:.1f} | {}, {:.1f} |\n", p.name, p.jobs.size(), p.reused, p.seconds,
                      all_runs[p.name], all_seconds[p.name]);
    phase_json.push_back({{"phase", p.name}, {"runs", p.jobs.size()}, {"reused", p.reused}, {"seconds", p.seconds},
                          {"all_sessions_runs", all_runs[p.name]}, {"all_sessions_seconds", all_seconds[p.name]}});
    reused += p.reused;
    ran += static_cast<int>(p.jobs.size());
    all_total += all_seconds[p.name];
  }
  const unsigned cores = std::thread::hardware_concurrency();
  md += fmt::format("| report (tables) | | | {:.1f} | |\n\nRuns: {} done now, {} reused; {} threads. The runs took {:.0f} s "
                    "now, {:.0f} s over every invocation (`timing_history.json`; a phase cut by an interrupt is not "
                    "counted). Machine: {} cores (nproc), {}; load average at the end {}.\n",
                    report_seconds, ran, reused, r.jobs, run_seconds, all_total, cores, cpu_model(), load_average());
  report["timing"] = {{"phases", phase_json},  {"report_seconds", report_seconds}, {"runs_seconds", run_seconds},
                      {"all_sessions_runs_seconds", all_total}, {"sessions", sessions},
                      {"jobs", r.jobs},        {"nproc", cores},                   {"cpu", cpu_model()},
                      {"load_average", load_average()}};
  write_file_atomically(r.out / "report.json", report.dump(2) + "\n");
  write_file_atomically(r.out / "report.md", md);
  if (r.figures) {
    const auto t0 = std::chrono::steady_clock::now();
    run_figures(r.out);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report["timing"]["figures_seconds"] = s;
    md += fmt::format("Figures: {:.1f} s.\n", s);
    write_file_atomically(r.out / "report.json", report.dump(2) + "\n");
    write_file_atomically(r.out / "report.md", md);
  }
  if (!r.quiet) fmt::print(stderr, "reproduce: wrote {} and {}\n", (r.out / "report.md").string(), (r.out / "report.json").string());
}

}  // namespace tdswitch::app
