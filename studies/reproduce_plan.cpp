#include "studies/reproduce_plan.hpp"

#include <cmath>
#include <fmt/format.h>

#include "switch/switch_modes.hpp"
#include "assembly/parameters.hpp"
#include "assembly/embedded_configs.hpp"
#include "experiments/run_output.hpp"
#include "studies/reproduce_metrics.hpp"
#include "studies/run_job.hpp"

namespace tdswitch::studies {

using assembly::ConfigError;

namespace {

namespace fs = std::filesystem;
using learning_switch::mode_name;
using learning_switch::SwitchMode;

// The quick budget (--quick): the same plan with shorter training, for CI.
const std::vector<std::pair<std::string, std::string>> kQuickSets{
    {"pretrain.episodes", "3000"},         {"pretrain.checkpoint_episodes", "30"},
    {"pretrain.eval_episodes", "30"},      {"switch_train.episodes", "4000"},
    {"switch_train.candidates", "1"},      {"switch_train.validation_episodes", "600"},
    {"switch_train.screen_episodes", "10"}, {"switch.calibration_episodes", "50"}};
const std::vector<std::pair<std::string, std::string>> kQuickHallwaySets{{"pretrain.checkpoint_every", "1000"},
                                                                         {"switch_train.validate_every", "2000"}};
const std::pair<std::string, std::string> kQuickTerritorySet{"switch_train.change_every", "1000"};

// The learned switches reported beside the hallway's default one (issue 24): the same LLPs, seeds,
// schedules and budget, with the config files of configs on top. Embedded: found from any
// working directory.
std::vector<SwitchVariant> hallway_variants() {
  std::vector<SwitchVariant> variants;
  for (const auto& [name, file] : {std::pair{"TD-only", "td-switch.yaml"}, {"paper", "paper-switch.yaml"}})
    variants.push_back({name, assembly::embedded_config(file), std::string("configs/") + file});
  return variants;
}

// The request both games share: the budget (quick or full) and the seeds.
CrossEvaluationRequest game_request(const ReproducePlan& plan, const std::string& game) {
  CrossEvaluationRequest c;
  c.out = plan.out / game;
  c.game = game;
  c.config = assembly::Config(game);
  if (plan.quick) {
    for (const auto& [k, v] : kQuickSets) c.config.set(k, v, "reproduce --quick");
    if (game == "hallway")
      for (const auto& [k, v] : kQuickHallwaySets) c.config.set(k, v, "reproduce --quick");
    else
      c.config.set(kQuickTerritorySet.first, kQuickTerritorySet.second, "reproduce --quick");
  }
  c.pretrain_seeds = plan.pretrain_seeds;
  c.switch_seeds = plan.switch_seeds;
  c.seeds = plan.deploy_seeds;
  c.jobs = plan.jobs;
  c.quiet = true;
  return c;
}

// Fig. 7 beside each territory switch training: the same run with learning off, always on and the
// oracle, and the folder of its budget-matched oracle.
void plan_fig7(ReproducePlan& plan) {
  const auto& train = plan.territory_runs.train;
  for (std::size_t i = 0; i < train.size(); ++i) {
    const CrossEvaluationJob& j = train[i];
    auto& runs = plan.fig7_runs[{j.llp, j.seed}];
    runs["learned"] = j.run.out;
    for (const SwitchMode m : {SwitchMode::kOff, SwitchMode::kOn, SwitchMode::kOracle}) {
      const std::string mode = mode_name(m);
      CrossEvaluationJob k = j;
      k.run.out = plan.territory.out / "fig7" / fmt::format("llp{}-seed{}-{}", j.llp, j.seed, mode);
      k.run.config.set("switch.mode", mode, "reproduce");
      // The oracle knows the schedule: on for the first 600 of every 1,000 episodes after a change,
      // the most a switch learning 60 % of the time could do (docs/results/cross-llp.md).
      if (m == SwitchMode::kOracle) k.run.config.set("switch.oracle_span", std::to_string(kFig7OracleSpan), "reproduce");
      k.label = mode;
      runs[mode] = k.run.out;
      plan.fig7.push_back(std::move(k));
    }
    const fs::path matched = plan.territory.out / "fig7" / fmt::format("llp{}-seed{}-oracle-matched", j.llp, j.seed);
    runs["oracle-matched"] = matched;
    plan.fig7_matched.push_back({i, matched});
  }
}

}  // namespace

ReproducePlan plan_reproduce(const ReproduceRequest& r) {
  if (r.seeds < 1) throw ConfigError("reproduce: --seeds must be at least 1");
  if (r.jobs < 1) throw ConfigError("reproduce: --jobs must be at least 1");
  experiments::prepare_output_folder(r.out);  // before the game folders, so that its own error names it
  ReproducePlan plan;
  plan.out = r.out;
  plan.quick = r.quick;
  plan.multi_llp = r.multi_llp && !r.quick;
  plan.jobs = r.jobs;
  plan.command = r.quick ? std::string("tdswitch reproduce --quick")
                         : fmt::format("tdswitch reproduce --seeds {}{}", r.seeds, plan.multi_llp ? "" : " --no-multi-llp");
  for (int i = 0; i < (r.quick ? 1 : r.seeds); ++i) plan.pretrain_seeds.push_back(6 + i);
  plan.switch_seeds = r.quick ? std::vector<std::int64_t>{1} : std::vector<std::int64_t>{1, 2, 3};
  plan.deploy_seeds = r.quick ? std::vector<std::int64_t>{11} : std::vector<std::int64_t>{11, 12, 13};
  plan.hallway_modes.clear();  // every mode but the oracle (a reference for the territory's figure 7)
  for (const auto& m : learning_switch::switch_modes())
    if (m.mode != SwitchMode::kOracle) plan.hallway_modes.emplace_back(m.name);
  plan.hallway_schedules = {"fig6", "hard", "random500", "every300"};

  plan.hallway = game_request(plan, "hallway");
  plan.hallway.schedules = plan.hallway_schedules;
  plan.hallway.modes = plan.hallway_modes;
  if (plan.multi_llp) plan.hallway.train_llps = {1, 2, 3};
  plan.hallway.variants = hallway_variants();
  plan.territory = game_request(plan, "territory");
  plan.territory.schedules = {"shifts"};
  plan.territory.modes = {"learned", "off", "on"};
  plan.hallway_runs = plan_cross_evaluation(plan.hallway);
  plan.territory_runs = plan_cross_evaluation(plan.territory);
  plan_fig7(plan);
  return plan;
}

std::string quick_sets_text() {
  std::string s;
  for (const auto& [k, v] : kQuickSets) s += (s.empty() ? "" : ", ") + k + "=" + v;
  for (const auto& [k, v] : kQuickHallwaySets) s += ", " + k + "=" + v + " (hallway)";
  return s;
}

nlohmann::json quick_sets_json(bool quick) {
  nlohmann::json out{{"hallway", nlohmann::json::array()}, {"territory", nlohmann::json::array()}};
  if (!quick) return out;
  for (const auto& [k, v] : kQuickSets)
    for (const char* game : {"hallway", "territory"}) out[game].push_back(k + "=" + v);
  for (const auto& [k, v] : kQuickHallwaySets) out["hallway"].push_back(k + "=" + v);
  out["territory"].push_back(kQuickTerritorySet.first + "=" + kQuickTerritorySet.second);
  return out;
}

CrossEvaluationJob matched_oracle_job(const CrossEvaluationJob& learned, const fs::path& out) {
  CrossEvaluationJob k = learned;
  k.run.out = out;
  match_oracle_budget(k.run.config, learned.run.out);
  k.label = "oracle-matched";
  return k;
}

}  // namespace tdswitch::studies
