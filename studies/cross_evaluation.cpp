#include "studies/cross_evaluation.hpp"

#include "switch/switch_modes.hpp"
#include "assembly/parameters.hpp"

#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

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
using assembly::read_parameters;
using experiments::RunSummary;
using experiments::SegmentTally;
using experiments::SegmentView;
using experiments::judge_run;
using experiments::kCriteria;
using experiments::read_run_summary;
using experiments::segments_of;
using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using learning_switch::is_learned_mode;
using learning_switch::mode_name;
using learning_switch::SwitchMode;

using Job = CrossEvaluationJob;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const DeploymentSchedule& schedule_named(const std::string& name, const std::string& game) {
  for (const auto& s : deployment_schedules())
    if (s.name == name && s.game == game) return s;
  std::string known;
  for (const auto& s : deployment_schedules())
    if (s.game == game) known += (known.empty() ? "" : ", ") + s.name;
  throw ConfigError(fmt::format("evaluate: --schedules: '{}' is not a {} schedule ({})", name, game, known));
}

// What one group of runs (an LLP, a schedule, a label) scores.
struct Tally {
  std::vector<double> success, learning;  // per run; learning as a fraction of episodes
  int breaking = 0, reacted = 0, zero_with_breaking = 0, runs_with_breaking = 0;
  std::vector<double> learning_without_breaking;
  SegmentTally segments;
  void add(const Tally& o) {
    segments.add(o.segments);
    success.insert(success.end(), o.success.begin(), o.success.end());
    learning.insert(learning.end(), o.learning.begin(), o.learning.end());
    learning_without_breaking.insert(learning_without_breaking.end(), o.learning_without_breaking.begin(),
                                     o.learning_without_breaking.end());
    breaking += o.breaking;
    reacted += o.reacted;
    zero_with_breaking += o.zero_with_breaking;
    runs_with_breaking += o.runs_with_breaking;
  }
  json to_json() const {
    return {{"runs", success.size()},
            {"success", studies::to_json(spread(success))},
            {"learning_fraction", studies::to_json(spread(learning))},
            {"breaking_changes", breaking},
            {"reacted_within_20", reacted},
            {"runs_with_breaking_change", runs_with_breaking},
            {"never_on_with_breaking_change", zero_with_breaking},
            {"learning_fraction_without_breaking_change", studies::to_json(spread(learning_without_breaking))},
            {"segments", segments.to_json()}};
  }
};

std::string pct(int a, int b) { return b ? fmt::format("{}/{} ({:.0f} %)", a, b, 100.0 * a / b) : "-"; }

std::string row(const std::string& head, const Tally& t) {
  const Spread s = spread(t.success), l = spread(t.learning), n = spread(t.learning_without_breaking);
  const SegmentTally& g = t.segments;
  return fmt::format("| {} | {} | {:.3f} ({:.3f}-{:.3f}) | {:.2f} % | {} | {} | {} | {} | {} | {}/{} | {} | {} |\n", head,
                     t.success.size(), s.mean, s.min, s.max, 100 * l.mean, pct(t.reacted, t.breaking),
                     t.runs_with_breaking ? fmt::format("{}/{}", t.zero_with_breaking, t.runs_with_breaking) : "-",
                     n.n ? fmt::format("{:.2f} % ({} runs)", 100 * n.mean, n.n) : "-", g.segments,
                     experiments::collapses_text(g.to_json()),
                     g.shortfalls_breaking, g.breaking_segments, g.shortfalls - g.shortfalls_breaking, g.stuck);
}

// The head of every group table.
std::string table_header() {
  return fmt::format(
      "| {{}} | runs | success mean (min-max) | learning fraction | reacted within {} episodes / breaking changes | "
      "never on / runs with a breaking change | learning fraction without a breaking change | segments | "
      "collapses (summed depth below the worse of off and on, worst tail) | "
      "shortfalls / segments after a breaking change | shortfalls elsewhere | stuck |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      kCriteria.reaction_episodes);
}

std::string join(const std::vector<std::int64_t>& v) { return fmt::format("{}", fmt::join(v, ",")); }

std::string variants_text(const std::vector<SwitchVariant>& variants) {
  std::string text;
  for (const auto& v : variants)
    text += fmt::format(" `learned, {}` is a switch trained and deployed with `{}` on top of the configuration.", v.name,
                        v.origin);
  return text;
}


// ---- Scoring --------------------------------------------------------------------------------------

// What the deployments score, per group and per learned switch, and the runs' own lines.
struct Scores {
  std::vector<std::string> groups;  // in the order of the plan
  std::map<std::tuple<std::int64_t, std::string, std::string>, Tally> tallies;  // llp, schedule, group
  std::map<std::pair<std::int64_t, std::string>, Tally> per_switch;  // llp, label (learned switches)
  json runs = json::array(), bad_segments = json::array();
};

using RunKey = std::tuple<std::int64_t, std::string, std::int64_t>;  // llp, schedule, seed

// One deployment against `off` and `on` of the same LLP, schedule and seed: its segments, its
// reactions to the breaking changes (those where `off` fails), its learning.
Tally score_run(const Job& j, const RunSummary& s, const std::vector<SegmentView>& off,
                const std::vector<SegmentView>& on, json& bad_segments) {
  const auto segs = segments_of(s);
  Tally t;
  judge_run(segs, off, on, {{"llp", j.llp}, {"schedule", j.schedule}, {"label", j.label}, {"seed", j.seed}}, t.segments,
            bad_segments);
  const double episodes = s.team.episodes;
  const int learning = s.team.learning_episodes;
  t.success.push_back(s.team.success_overall);
  t.learning.push_back(learning / episodes);
  bool any_breaking = false;
  for (size_t c = 0; c < segs.size() && c < off.size(); ++c) {
    if (!(off[c].success < kCriteria.breaking)) continue;
    any_breaking = true;
    if (!segs[c].first_failure) continue;
    ++t.breaking;
    if (segs[c].first_learning && *segs[c].first_learning - *segs[c].first_failure <= kCriteria.reaction_episodes)
      ++t.reacted;
  }
  if (any_breaking) {
    ++t.runs_with_breaking;
    t.zero_with_breaking += learning == 0;
  } else {
    t.learning_without_breaking.push_back(learning / episodes);
  }
  return t;
}

Scores score_deployments(const std::vector<Job>& deploy, const fs::path& out) {
  std::map<RunKey, std::vector<SegmentView>> off, on;
  for (const auto& j : deploy) {
    if (j.label == mode_name(SwitchMode::kOff)) off[{j.llp, j.schedule, j.seed}] = segments_of(read_run_summary(j.run.out / "summary.json"));
    if (j.label == mode_name(SwitchMode::kOn)) on[{j.llp, j.schedule, j.seed}] = segments_of(read_run_summary(j.run.out / "summary.json"));
  }
  Scores scores;
  for (const auto& j : deploy) {
    const std::string& g = j.group;
    if (std::find(scores.groups.begin(), scores.groups.end(), g) == scores.groups.end()) scores.groups.push_back(g);
    const RunSummary s = read_run_summary(j.run.out / "summary.json");
    const Tally t = score_run(j, s, off.at({j.llp, j.schedule, j.seed}), on.at({j.llp, j.schedule, j.seed}),
                              scores.bad_segments);
    scores.tallies[{j.llp, j.schedule, g}].add(t);
    if (g != j.label) scores.per_switch[{j.llp, j.label}].add(t);
    scores.runs.push_back({{"llp", j.llp}, {"schedule", j.schedule}, {"label", j.label}, {"group", g}, {"seed", j.seed},
                           {"success", t.success[0]}, {"learning_episodes", s.team.learning_episodes},
                           {"breaking_changes", t.breaking}, {"reacted", t.reacted}, {"segments", t.segments.to_json()},
                           {"out", j.run.out.lexically_relative(out).generic_string()}});
  }
  return scores;
}

// ---- The report -----------------------------------------------------------------------------------

std::string introduction_md(const CrossEvaluationRequest& r) {
  const experiments::EvaluationCriteria& k = kCriteria;
  return fmt::format("# Cross-LLP evaluation: {}\n\n", r.game) +
         fmt::format(
             "Pretraining seeds {}; switch-training seeds {}; deployment seeds {}; schedules {}.{} A change is *breaking* "
             "when the `off` run of the same LLP and seed succeeds less than {:.0f} % of its segment; it is *reacted to* "
             "when learning goes on at most {} episodes after the segment's first failure. Segment by segment, the *tail* "
             "is the success over a segment's last {} episodes; against `off` and `on` of the same LLP and seed, a "
             "*collapse* is a tail more than {} below both, a *shortfall* more than {} below the better, and a segment "
             "is *stuck* when its tail is under {} with learning off in each of its last {} episodes. Every such segment "
             "is listed at the end and in the JSON (`bad_segments`).\n\n",
             join(r.pretrain_seeds), join(r.switch_seeds), join(r.seeds), fmt::join(r.schedules, ", "),
             (r.train_llps.empty() ? "" : fmt::format(" The multi-LLP switch was trained over LLPs {}.", join(r.train_llps))) +
                 variants_text(r.variants),
             100 * k.breaking, k.reaction_episodes, k.tail_episodes, k.margin, k.margin, k.stuck_tail, k.stuck_window);
}

// The tables of the groups, pooled per schedule, over everything, per LLP, per LLP and schedule,
// and per trained switch; each table's rows also go into `out`.
std::string grouped_tables_md(const CrossEvaluationRequest& r, const Scores& scores, json& out) {
  const std::string header = table_header();
  auto tally = [&](std::int64_t p, const std::string& sc, const std::string& g) {
    const auto it = scores.tallies.find({p, sc, g});
    return it == scores.tallies.end() ? Tally{} : it->second;
  };
  std::string md = "## Over every LLP, per schedule\n\n";
  for (const auto& sc : r.schedules) {
    md += fmt::format("### {}\n\n", sc) + fmt::format(fmt::runtime(header), "mode");
    for (const auto& g : scores.groups) {
      Tally all;
      for (auto p : r.pretrain_seeds) all.add(tally(p, sc, g));
      md += row(g, all);
      out["schedules_summary"][sc][g] = all.to_json();
    }
    md += "\n";
  }
  md += "## Over everything\n\n" + fmt::format(fmt::runtime(header), "mode");
  for (const auto& g : scores.groups) {
    Tally all;
    for (auto p : r.pretrain_seeds)
      for (const auto& sc : r.schedules) all.add(tally(p, sc, g));
    md += row(g, all);
    out["overall"][g] = all.to_json();
  }
  md += "\n## Per LLP (pooled over schedules)\n\n" + fmt::format(fmt::runtime(header), "LLP / mode");
  for (auto p : r.pretrain_seeds)
    for (const auto& g : scores.groups) {
      Tally all;
      for (const auto& sc : r.schedules) all.add(tally(p, sc, g));
      md += row(fmt::format("{} / {}", p, g), all);
      out["per_llp"][std::to_string(p)][g] = all.to_json();
    }
  md += "\n## Per LLP and schedule\n\n" + fmt::format(fmt::runtime(header), "LLP / schedule / mode");
  for (auto p : r.pretrain_seeds)
    for (const auto& sc : r.schedules)
      for (const auto& g : scores.groups) {
        md += row(fmt::format("{} / {} / {}", p, sc, g), tally(p, sc, g));
        out["per_llp_schedule"][std::to_string(p)][sc][g] = tally(p, sc, g).to_json();
      }
  if (!scores.per_switch.empty()) {
    md += "\n## Per trained switch (pooled over schedules)\n\n" + fmt::format(fmt::runtime(header), "LLP / switch");
    for (const auto& [key, t] : scores.per_switch) {
      md += row(fmt::format("{} / {}", key.first, key.second), t);
      out["per_switch"][std::to_string(key.first)][key.second] = t.to_json();
    }
  }
  return md;
}

std::string bad_segments_md(const json& bad_segments) {
  std::string md = "\n## Collapsed, stuck and short segments\n\n";
  if (bad_segments.empty()) md += "None.\n";
  else
    md += fmt::format(
        "| LLP | schedule | run | seed | segment (first episode) | tail | off | on | off's segment success | verdict | "
        "learning in its last {} | its tail: greedy and learning episodes apart |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        kCriteria.stuck_window);
  for (const auto& b : bad_segments) {
    std::string verdict;
    for (const char* what : {"collapse", "shortfall", "stuck"})
      if (b[what].get<bool>()) verdict += (verdict.empty() ? "" : ", ") + std::string(what);
    md += fmt::format("| {} | {} | {} | {} | {} ({}) | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {} | {} | {} |\n", b["llp"].get<std::int64_t>(),
                      b["schedule"].get<std::string>(), b["label"].get<std::string>(), b["seed"].get<std::int64_t>(),
                      b["segment"].get<int>(), b["episode"].get<int>(), b["tail"].get<double>(), b["off_tail"].get<double>(),
                      b["on_tail"].get<double>(), b["off_segment_success"].get<double>(), verdict,
                      b["learning_in_last20"].get<int>(), experiments::tail_split_text(b));
  }
  return md;
}

}  // namespace

const std::vector<DeploymentSchedule>& deployment_schedules() {
  static const std::vector<DeploymentSchedule> list{
      {"hard", "hallway", "hard", 0, 0, 2000},
      {"fig6", "hallway", "fig6", 0, 0, 2000},
      {"random500", "hallway", "random", 500, 777, 5000},
      {"every300", "hallway", "random", 300, 778, 3000},
      {"random1000", "hallway", "random", 1000, 777, 4000},
      {"shifts", "territory", "shifts", 0, 0, 2500},
      {"random500", "territory", "random", 500, 777, 5000},
  };
  return list;
}

namespace {

// A variant's name names run folders.
bool usable_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '-' || c == '_';
  });
}

Config variant_config(const Config& base, const SwitchVariant& v) {
  Config c = base;
  c.load_yaml_text(v.overlay, v.origin);
  return c;
}

void check_variants(const CrossEvaluationRequest& r, bool learned) {
  if (!r.variants.empty() && !learned) throw ConfigError("evaluate: --variant needs mode 'learned'");
  std::set<std::string> names;
  for (const auto& v : r.variants) {
    auto refuse = [&](const std::string& why) {
      return ConfigError(fmt::format("evaluate: --variant '{}' ({}): {}", v.name, v.origin, why));
    };
    if (!usable_name(v.name)) throw refuse("the name must be letters, digits, '-' or '_' (it names run folders)");
    if (!names.insert(v.name).second) throw refuse("that name is given twice");
    try {
      variant_config(r.config, v);
    } catch (const ConfigError& e) {
      throw refuse(e.what());
    }
  }
}

void check_request(const CrossEvaluationRequest& r) {
  if (r.pretrain_seeds.empty()) throw ConfigError("evaluate: --pretrain-seeds is empty");
  if (r.seeds.empty()) throw ConfigError("evaluate: --seeds is empty");
  if (r.schedules.empty()) throw ConfigError("evaluate: --schedules is empty");
  if (r.modes.empty()) throw ConfigError("evaluate: --modes is empty");
  const bool learned = std::any_of(r.modes.begin(), r.modes.end(), is_learned_mode);
  if (learned && r.switch_seeds.empty()) throw ConfigError("evaluate: mode 'learned' needs --switch-seeds");
  if (!r.train_llps.empty() && !learned) throw ConfigError("evaluate: --train-llps needs mode 'learned'");
  check_variants(r, learned);
  for (const auto& m : r.modes) Config(r.config).set("switch.mode", m, "evaluate --modes");  // refuses a bad one
  for (const auto& s : r.schedules) schedule_named(s, r.game);
}

Job base_job(const CrossEvaluationRequest& r, const Config& config, const std::string& experiment, std::int64_t seed,
             const fs::path& out) {
  Job j;
  j.run.experiment = r.game + "-" + experiment;
  j.run.out = out;
  j.run.config = config;
  j.run.config.set("seed", std::to_string(seed), "evaluate");
  j.run.quiet = true;
  j.seed = seed;
  return j;
}

fs::path llp_of(const CrossEvaluationRequest& r, std::int64_t p) {
  return r.out / "pretrain" / fmt::format("seed{}", p) / "policies" / "llp.tdp";
}

// Who a switch is for, as its folder says: "llp6", or "llps1-2-3" for the multi-LLP switch.
std::string multi_name(const CrossEvaluationRequest& r) {
  std::string multi = "llps" + join(r.train_llps);
  std::replace(multi.begin(), multi.end(), ',', '-');
  return multi;
}
fs::path switch_folder(const CrossEvaluationRequest& r, const std::string& who, std::int64_t seed,
                       const std::string& variant) {
  return r.out / "switch-train" / fmt::format("{}-seed{}{}", who, seed, variant.empty() ? "" : "-" + variant);
}
std::string learned_group(const std::string& variant) { return variant.empty() ? "learned" : "learned, " + variant; }

// Switch training plays its candidates and their validations too.
double switch_train_weight(const Config& c) {
  const assembly::Parameters p = read_parameters(c);
  const auto& validation_settings = p.experiment.switch_train.validation;
  const double every = static_cast<double>(validation_settings.every);
  const double validation = every > 0 ? validation_settings.episodes / every : 0.0;
  return static_cast<double>(p.episodes.switch_train) * p.experiment.switch_train.candidates * (1.0 + validation);
}

// One switch training over `llps` (one LLP, or the multi-LLP switch's); `variant` null: the default.
Job switch_train_job(const CrossEvaluationRequest& r, const std::string& who, const std::vector<std::int64_t>& llps,
                     std::int64_t seed, const SwitchVariant* variant) {
  const std::string name = variant ? variant->name : "";
  Job j = base_job(r, variant ? variant_config(r.config, *variant) : r.config, "switch-train", seed,
                   switch_folder(r, who, seed, name));
  j.run.llp = llp_of(r, llps[0]);
  for (size_t i = 1; i < llps.size(); ++i) j.run.more_llps.push_back(llp_of(r, llps[i]));
  j.weight = switch_train_weight(j.run.config);
  j.variant = name;
  j.group = who == multi_name(r) ? "learned, multi-LLP" : learned_group(name);
  return j;
}

std::vector<Job> plan_pretraining(const CrossEvaluationRequest& r) {
  std::vector<std::int64_t> llps = r.pretrain_seeds;
  for (auto p : r.train_llps)
    if (std::find(llps.begin(), llps.end(), p) == llps.end()) llps.push_back(p);
  std::vector<Job> pretrain;
  for (auto p : llps) {
    Job j = base_job(r, r.config, "pretrain", p, r.out / "pretrain" / fmt::format("seed{}", p));
    j.weight = static_cast<double>(read_parameters(j.run.config).episodes.pretrain);
    pretrain.push_back(std::move(j));
  }
  return pretrain;
}

// The default switches first (per seed: one per LLP, then the multi-LLP one), then each variant's.
std::vector<Job> plan_switch_training(const CrossEvaluationRequest& r) {
  std::vector<Job> train;
  // Only mode `learned` deploys a trained switch; the others need none.
  if (std::none_of(r.modes.begin(), r.modes.end(), is_learned_mode)) return train;
  auto per_llp = [&](std::int64_t s, const SwitchVariant* v) {
    for (auto p : r.pretrain_seeds) {
      train.push_back(switch_train_job(r, fmt::format("llp{}", p), {p}, s, v));
      train.back().llp = p;
    }
  };
  for (auto s : r.switch_seeds) {
    per_llp(s, nullptr);
    if (!r.train_llps.empty()) train.push_back(switch_train_job(r, multi_name(r), r.train_llps, s, nullptr));
  }
  for (const auto& v : r.variants)
    for (auto s : r.switch_seeds) per_llp(s, &v);
  return train;
}

// One deployment of LLP `p` on schedule `sc` with seed `d`.
Job deploy_job(const CrossEvaluationRequest& r, const Config& config, std::int64_t p, const DeploymentSchedule& sc,
               std::int64_t d, const std::string& mode, const std::string& label) {
  Job j = base_job(r, config, "deploy", d, r.out / "runs" / fmt::format("llp{}", p) / sc.name / fmt::format("{}-seed{}", label, d));
  j.run.llp = llp_of(r, p);
  j.run.config.set("switch.mode", mode, "evaluate");
  j.run.config.set("env.schedule", sc.schedule, "evaluate");
  if (sc.change_every > 0) j.run.config.set("env.change_every", std::to_string(sc.change_every), "evaluate");
  j.run.config.set("env.seed", std::to_string(sc.env_seed), "evaluate");
  j.run.config.set("deploy.episodes", std::to_string(sc.episodes), "evaluate");
  j.weight = sc.episodes;
  j.llp = p;
  j.schedule = sc.name;
  j.label = label;
  j.group = mode;
  return j;
}

// Every trained switch of LLP `p` deployed on `sc` with seed `d`: the default ones, the multi-LLP
// ones, each variant's.
void add_learned_deployments(const CrossEvaluationRequest& r, std::int64_t p, const DeploymentSchedule& sc,
                             std::int64_t d, std::vector<Job>& deploy) {
  auto add = [&](const Config& config, const std::string& label, const std::string& group, const fs::path& hlp,
                 const std::string& variant) {
    deploy.push_back(deploy_job(r, config, p, sc, d, "learned", label));
    deploy.back().run.hlp = hlp;
    deploy.back().group = group;
    deploy.back().variant = variant;
  };
  const fs::path hlp = fs::path("policies") / "hlp.tdp";
  const std::string llp = fmt::format("llp{}", p);
  for (auto s : r.switch_seeds)
    add(r.config, fmt::format("learned-st{}", s), "learned", switch_folder(r, llp, s, "") / hlp, "");
  if (!r.train_llps.empty())
    for (auto s : r.switch_seeds)
      add(r.config, fmt::format("multi-st{}", s), "learned, multi-LLP", switch_folder(r, multi_name(r), s, "") / hlp, "");
  for (const auto& v : r.variants) {
    const Config config = variant_config(r.config, v);
    for (auto s : r.switch_seeds)
      add(config, fmt::format("learned-{}-st{}", v.name, s), learned_group(v.name), switch_folder(r, llp, s, v.name) / hlp,
          v.name);
  }
}

std::vector<Job> plan_deployments(const CrossEvaluationRequest& r) {
  const auto has = [&](SwitchMode m) { return std::find(r.modes.begin(), r.modes.end(), mode_name(m)) != r.modes.end(); };
  std::vector<Job> deploy;
  for (auto p : r.pretrain_seeds)
    for (const auto& name : r.schedules) {
      const DeploymentSchedule& sc = schedule_named(name, r.game);
      for (auto d : r.seeds) {
        for (const auto& m : r.modes)
          if (is_learned_mode(m)) add_learned_deployments(r, p, sc, d, deploy);
          else deploy.push_back(deploy_job(r, r.config, p, sc, d, m, m));
        // The segment judgement compares every mode with `off` and `on` of the same LLP and seed.
        for (const SwitchMode fixed : {SwitchMode::kOff, SwitchMode::kOn})
          if (!has(fixed)) deploy.push_back(deploy_job(r, r.config, p, sc, d, mode_name(fixed), mode_name(fixed)));
      }
    }
  return deploy;
}

}  // namespace

json variants_json(const std::vector<SwitchVariant>& variants) {
  json out = json::array();
  for (const auto& v : variants) out.push_back({{"name", v.name}, {"config", v.origin}});
  return out;
}

std::vector<SwitchVariant> read_switch_variants(const std::vector<std::string>& arguments, const Config& base) {
  std::vector<SwitchVariant> variants;
  for (const auto& a : arguments) {
    auto refuse = [&](const std::string& why) { return ConfigError(fmt::format("evaluate: --variant '{}': {}", a, why)); };
    const auto eq = a.find('=');
    if (eq == std::string::npos) throw refuse("not of the form NAME=FILE");
    SwitchVariant v{a.substr(0, eq), "", a.substr(eq + 1)};
    if (v.name.empty()) throw refuse("the name before '=' is empty");
    if (!usable_name(v.name)) throw refuse("the name must be letters, digits, '-' or '_' (it names run folders)");
    for (const auto& o : variants)
      if (o.name == v.name) throw refuse(fmt::format("the name '{}' is given twice", v.name));
    std::ifstream in(v.origin);
    if (v.origin.empty() || !fs::is_regular_file(v.origin) || !in)
      throw refuse(fmt::format("cannot read file '{}'", v.origin));
    v.overlay = read_text(v.origin);
    try {
      variant_config(base, v);
    } catch (const ConfigError& e) {
      throw refuse(e.what());
    }
    variants.push_back(std::move(v));
  }
  return variants;
}

CrossEvaluationPlan plan_cross_evaluation(const CrossEvaluationRequest& r) {
  check_request(r);
  experiments::prepare_output_folder(r.out);
  // Every pretraining, then every switch training, then every deployment.
  return {plan_pretraining(r), plan_switch_training(r), plan_deployments(r)};
}

void run_cross_evaluation(const CrossEvaluationRequest& r) {
  run_and_collect_locally(cross_evaluation_sweep(r, this_executable()), r.jobs, r.quiet, "evaluate");
}

json score_cross_evaluation(const CrossEvaluationRequest& r, const CrossEvaluationPlan& plan, double wall,
                            const std::string& timing) {
  const int count = static_cast<int>(plan.pretrain.size() + plan.train.size() + plan.deploy.size());
  const Scores scores = score_deployments(plan.deploy, r.out);
  json out{{"game", r.game},
           {"pretrain_seeds", r.pretrain_seeds},
           {"switch_seeds", r.switch_seeds},
           {"seeds", r.seeds},
           {"schedules", r.schedules},
           {"modes", r.modes},
           {"train_llps", r.train_llps},
           {"variants", variants_json(r.variants)},
           {"wall_time_s", wall},
           {"runs", scores.runs},
           {"bad_segments", scores.bad_segments}};
  std::string md = introduction_md(r);
  md += grouped_tables_md(r, scores, out);
  md += bad_segments_md(scores.bad_segments);
  md += fmt::format("\nWall time {:.0f} s ({} runs, {} threads{}).\n", wall, count, r.jobs, timing);
  write_file_atomically(r.out / "cross_evaluation.json", out.dump(2) + "\n");
  write_file_atomically(r.out / "cross_evaluation.md", md);
  return out;
}

}  // namespace tdswitch::studies
