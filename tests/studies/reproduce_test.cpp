// `tdswitch reproduce` without its runs: the plan built from the request (seeds, budget, variants,
// the Fig. 7 runs), the per-change measures on a hand-made run, and report sections on hand-made
// scores, row by row.
#include "studies/reproduce_plan.hpp"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "experiments/test_support.hpp"
#include "studies/paper_reference.hpp"
#include "studies/reproduce_metrics.hpp"
#include "studies/reproduce_report.hpp"

namespace tdswitch::studies {

using assembly::ConfigError;
using experiments::AgentChangeSummary;
using experiments::ChangeSummary;

namespace {

using experiments::testing::TempDir;
using nlohmann::json;
using Seeds = std::vector<std::int64_t>;

ReproducePlan plan_for(const std::filesystem::path& out, bool quick, bool multi_llp = true) {
  ReproduceRequest r;
  r.out = out;
  r.quick = quick;
  r.multi_llp = multi_llp;
  return plan_reproduce(r);
}

TEST(ReproducePlan, QuickHasOneSeedOfEachKindAndTheShortBudget) {
  TempDir dir("reproduce-plan");
  const ReproducePlan plan = plan_for(dir.path, true);
  EXPECT_EQ(plan.pretrain_seeds, Seeds{6});
  EXPECT_EQ(plan.switch_seeds, Seeds{1});
  EXPECT_EQ(plan.deploy_seeds, Seeds{11});
  EXPECT_FALSE(plan.multi_llp);  // never with --quick
  EXPECT_TRUE(plan.hallway.train_llps.empty());
  EXPECT_EQ(plan.command, "tdswitch reproduce --quick");
  EXPECT_EQ(plan.hallway.config.integer("pretrain.episodes"), 3000);
  EXPECT_EQ(plan.hallway.config.integer("switch_train.validate_every"), 2000);
  EXPECT_EQ(plan.territory.config.integer("switch_train.change_every"), 1000);
  EXPECT_EQ(plan.hallway_runs.pretrain.size(), 1u);  // the variants share the one LLP
  EXPECT_EQ(plan.hallway_runs.train.size(), 3u);     // default, TD-only, paper
  std::set<std::string> made;  // the game folders, empty: planning runs nothing
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) {
    made.insert(e.path().filename().string());
    EXPECT_TRUE(std::filesystem::is_empty(e.path())) << e.path();
  }
  EXPECT_EQ(made, (std::set<std::string>{"hallway", "territory"}));
}

TEST(ReproducePlan, DefaultHasTheDocumentedSeedsAndTheMultiLlpSwitch) {
  TempDir dir("reproduce-plan");
  const ReproducePlan plan = plan_for(dir.path, false);
  EXPECT_EQ(plan.pretrain_seeds, (Seeds{6, 7, 8, 9, 10}));
  EXPECT_EQ(plan.switch_seeds, (Seeds{1, 2, 3}));
  EXPECT_EQ(plan.deploy_seeds, (Seeds{11, 12, 13}));
  EXPECT_TRUE(plan.multi_llp);
  EXPECT_EQ(plan.hallway.train_llps, (Seeds{1, 2, 3}));
  EXPECT_EQ(plan.command, "tdswitch reproduce --seeds 5");
  EXPECT_NE(plan.hallway.config.integer("pretrain.episodes"), 3000);  // the full budget
  EXPECT_EQ(quick_sets_json(false)["hallway"], json::array());
  const ReproducePlan single = plan_for(dir.path, false, false);
  EXPECT_TRUE(single.hallway.train_llps.empty());
  EXPECT_EQ(single.command, "tdswitch reproduce --seeds 5 --no-multi-llp");
}

TEST(ReproducePlan, QuickSetsPerGameAsTheCommandLineTakesThem) {
  const json sets = quick_sets_json(true);
  const auto has = [&](const char* game, const std::string& set) {
    const auto& list = sets[game];
    return std::find(list.begin(), list.end(), set) != list.end();
  };
  EXPECT_TRUE(has("hallway", "pretrain.episodes=3000"));
  EXPECT_TRUE(has("territory", "pretrain.episodes=3000"));
  EXPECT_TRUE(has("hallway", "pretrain.checkpoint_every=1000"));
  EXPECT_FALSE(has("territory", "pretrain.checkpoint_every=1000"));  // the hallway's only
  EXPECT_TRUE(has("territory", "switch_train.change_every=1000"));
  EXPECT_FALSE(has("hallway", "switch_train.change_every=1000"));
  EXPECT_EQ(sets["hallway"].size(), 10u);
  EXPECT_EQ(sets["territory"].size(), 9u);
}

TEST(ReproducePlan, HallwayHasEveryScheduleModeAndBothVariants) {
  TempDir dir("reproduce-plan");
  const ReproducePlan plan = plan_for(dir.path, true);
  EXPECT_EQ(plan.hallway_schedules, (std::vector<std::string>{"fig6", "hard", "random500", "every300"}));
  EXPECT_EQ(plan.hallway_modes.size(), 9u);
  ASSERT_EQ(plan.hallway.variants.size(), 2u);
  EXPECT_EQ(plan.hallway.variants[0].name, "TD-only");
  EXPECT_EQ(plan.hallway.variants[1].name, "paper");
  EXPECT_EQ(plan.territory.schedules, std::vector<std::string>{"shifts"});
  EXPECT_EQ(plan.territory.modes, (std::vector<std::string>{"learned", "off", "on"}));
}

TEST(ReproducePlan, Fig7HasOffOnAndTheOracleBesideEachTerritorySwitchTraining) {
  TempDir dir("reproduce-plan");
  const ReproducePlan plan = plan_for(dir.path, true);
  const auto& train = plan.territory_runs.train;
  ASSERT_EQ(train.size(), 1u);
  ASSERT_EQ(plan.fig7.size(), 3u);
  std::set<std::string> modes;
  for (const auto& j : plan.fig7) {
    modes.insert(j.run.config.choice("switch.mode"));
    EXPECT_EQ(j.run.llp, train[0].run.llp);  // the learned switch's LLP
    EXPECT_EQ(j.run.out.parent_path(), dir.path / "territory" / "fig7");
    if (j.label == "oracle") {
      EXPECT_EQ(j.run.config.integer("switch.oracle_span"), kFig7OracleSpan);
    }
  }
  EXPECT_EQ(modes, (std::set<std::string>{"off", "on", "oracle"}));
  ASSERT_EQ(plan.fig7_matched.size(), 1u);
  EXPECT_EQ(plan.fig7_matched[0].learned, 0u);
  const auto& runs = plan.fig7_runs.at({train[0].llp, train[0].seed});
  EXPECT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs.at("learned"), train[0].run.out);
  EXPECT_EQ(runs.at("oracle-matched"), plan.fig7_matched[0].out);
}

TEST(ReproducePlan, RefusesSeedsOrJobsBelowOne) {
  ReproduceRequest r;
  r.out = "/nonexistent";
  r.seeds = 0;
  EXPECT_THROW(plan_reproduce(r), ConfigError);
  r.seeds = 1;
  r.jobs = 0;
  EXPECT_THROW(plan_reproduce(r), ConfigError);
}

// One agent, ten episodes; a change at episode 3 whose segment ends at 10: the first failure at 4,
// learning on from 5 to 7, the last-100 success back at 0.95 at 8 and at 1 at 9.
TEST(ReproduceChangeStats, ReactionAndRecoveryOfAHandMadeRun) {
  Series s;
  s.agents = {"sharon"};
  s.td_std = {{0.1, 0.3, 0.5, 0.9, 0.4, 0.2, 0.2, 0.2, 0.2, 0.2}};
  s.learning = {{0, 0, 0, 0, 1, 1, 1, 0, 0, 0}};
  s.success_ratio = {{1, 1, 1, 0.9, 0.9, 0.9, 0.9, 0.96, 1, 1}};
  ChangeSummary change;
  change.episode = 3;
  change.segment_end = 10;
  AgentChangeSummary& sharon = change.agents["sharon"];
  sharon.first_failure = 4;
  sharon.first_learning = 5;
  sharon.recovered_episode = 8;
  ChangeStats st;
  add_change_stats(change, s, st);
  EXPECT_EQ(st.runs, 1);
  EXPECT_EQ(st.failed, 1);
  EXPECT_EQ(st.spike, std::vector<double>{0.9});  // the largest td_std from the change on
  ASSERT_EQ(st.before.size(), 1u);
  EXPECT_DOUBLE_EQ(st.before[0], 0.2);  // the mean of episodes 1 and 2
  EXPECT_EQ(st.on_after_change, std::vector<double>{2});
  EXPECT_EQ(st.on_after_failure, std::vector<double>{1});
  EXPECT_EQ(st.learning_to_95, std::vector<double>{3});   // episodes 5-7, before 8
  EXPECT_EQ(st.learning_to_100, std::vector<double>{3});  // the same three, before 9
  EXPECT_EQ(st.never_on + st.not_95 + st.not_100, 0);
}

TEST(ReproduceChangeStats, AChangeSurvivedCountsNoReaction) {
  Series s;
  s.agents = {"sharon"};
  s.td_std = {{0.1, 0.1, 0.4, 0.1}};
  s.learning = {{0, 0, 0, 0}};
  s.success_ratio = {{1, 1, 1, 1}};
  ChangeSummary change;
  change.episode = 2;
  change.segment_end = 4;
  change.agents["sharon"] = AgentChangeSummary{};  // no failure, no learning, never below 0.95
  ChangeStats st;
  add_change_stats(change, s, st);
  EXPECT_EQ(st.runs, 1);
  EXPECT_EQ(st.failed, 0);
  EXPECT_EQ(st.spike, std::vector<double>{0.4});
  EXPECT_TRUE(st.on_after_change.empty());
  EXPECT_EQ(st.never_on, 0);
}

json spread_json(double mean, double sd, double lo, double hi, int n) {
  return {{"mean", mean}, {"std", sd}, {"min", lo}, {"max", hi}, {"n", n}};
}

json deployment_scores() {
  return {{"runs", 3},
          {"success", spread_json(0.9, 0.05, 0.85, 0.95, 3)},
          {"learning_fraction", spread_json(0.25, 0.05, 0.2, 0.3, 3)},
          {"reacted_within_20", 2},
          {"breaking_changes", 3},
          {"never_on_with_breaking_change", 1},
          {"runs_with_breaking_change", 2},
          {"learning_fraction_without_breaking_change", spread_json(0, 0, 0, 0, 0)},
          {"segments",
           {{"collapses", 1},
            {"collapse_depth", 0.25},
            {"worst_collapse_tail", 0.4},
            {"shortfalls_after_breaking_change", 2},
            {"breaking_segments", 3},
            {"shortfalls_elsewhere", 0},
            {"stuck", 1},
            {"segments", 12}}}};
}

TEST(ReproduceReport, HallwayDeploymentTableRowsOfHandMadeScores) {
  const json table{{"learned", deployment_scores()}};
  const std::string md = hallway_deployment_table(table, {"learned", "off"});  // no `off` scores: no row
  const std::string header_end = "|---|---|---|---|---|---|---|---|\n";
  const auto rows = md.substr(md.find(header_end) + header_end.size());
  EXPECT_EQ(rows,
            "| learned | 3 | 0.900 (sd 0.050, 0.850-0.950) | 25.0 (sd 5.0, 20.0-30.0) | 2/3 | 1/2 | - | "
            "1 (depth 0.25, worst 0.40) / 2 of 3 / 0 / 1 of 12 |\n\n");
}

TEST(ReproduceReport, HallwayDeploymentGroupsPutTheLearnedSwitchesTogether) {
  const json overall{{"learned", 1}, {"off", 1}, {"learned, multi-LLP", 1}, {"threshold", 1}};
  const std::vector<SwitchVariant> variants{{"TD-only", "", ""}, {"paper", "", ""}};
  EXPECT_EQ(hallway_deployment_groups({"learned", "off", "on", "threshold"}, variants, overall),
            (std::vector<std::string>{"learned", "learned, multi-LLP", "learned, TD-only", "learned, paper", "off",
                                      "threshold"}));
}

TEST(ReproduceReport, PerLlpTableShowsTheReactionOfLearnedSwitchesOnly) {
  const json per_llp{{"6",
                      {{"learned", {{"success", {{"mean", 0.9}}}, {"reacted_within_20", 2}, {"breaking_changes", 3}}},
                       {"off", {{"success", {{"mean", 0.5}}}, {"reacted_within_20", 0}, {"breaking_changes", 3}}}}}};
  EXPECT_EQ(hallway_per_llp_table(per_llp, {6}, {"learned", "off"}),
            "| LLP | learned | off |\n|---|---|---|\n| 6 | 0.900, reacted 2/3 | 0.500 |\n\n");
}

TEST(PaperReference, Fig6ReactionsInScheduleOrder) {
  EXPECT_EQ(paper_fig6_reaction(0), "on after 13 episodes (514); 3 learning episodes in all");
  EXPECT_EQ(paper_fig6_reaction(2), "134 learning episodes in all, settled at 2034");
  EXPECT_EQ(paper_fig6_reaction(3), "-");  // the paper describes three changes
}

}  // namespace
}  // namespace tdswitch::studies
