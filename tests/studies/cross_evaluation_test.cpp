// The cross-LLP plan with learned-switch variants (`tdswitch evaluate --variant NAME=FILE`): each
// variant gets its own switch training and deployments with its overlay applied, on the default's
// LLPs (never pretrained twice); bad --variant arguments are refused naming them. Plans only: no
// run is made.
#include "studies/cross_evaluation.hpp"

#include <algorithm>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "assembly/embedded_configs.hpp"
#include "experiments/test_support.hpp"

namespace tdswitch::studies {

using assembly::Config;
using assembly::ConfigError;
using assembly::embedded_config;

namespace {

using experiments::testing::TempDir;
namespace fs = std::filesystem;

const std::string kSource = TDSWITCH_SOURCE_DIR;

CrossEvaluationRequest request(const fs::path& out) {
  CrossEvaluationRequest r;
  r.out = out;
  r.pretrain_seeds = {6, 7};
  r.switch_seeds = {1, 2};
  r.seeds = {11};
  r.schedules = {"hard", "fig6"};
  r.modes = {"learned", "off", "on"};
  r.variants = read_switch_variants({"td=" + kSource + "/configs/td-switch.yaml"}, r.config);
  return r;
}

const CrossEvaluationJob& job_in(const std::vector<CrossEvaluationJob>& jobs, const fs::path& out) {
  const auto it = std::find_if(jobs.begin(), jobs.end(), [&](const auto& j) { return j.run.out == out; });
  if (it == jobs.end()) throw std::runtime_error("no job for " + out.string());
  return *it;
}

TEST(CrossEvaluationVariants, SwitchTrainingHasTheOverlayTheDefaultHasNot) {
  TempDir dir("cross-plan");
  const CrossEvaluationPlan plan = plan_cross_evaluation(request(dir.path));
  ASSERT_EQ(plan.train.size(), 8u);  // 2 LLPs x 2 seeds, default and td
  const auto& def = job_in(plan.train, dir.path / "switch-train" / "llp6-seed1");
  const auto& td = job_in(plan.train, dir.path / "switch-train" / "llp6-seed1-td");
  EXPECT_EQ(def.run.config.choice("switch.input"), "outcome");
  EXPECT_EQ(td.run.config.choice("switch.input"), "level");
  EXPECT_EQ(td.run.config.choice("switch.reward"), "td");
  EXPECT_EQ(td.run.llp, def.run.llp);  // the same pretrained LLP
  EXPECT_EQ(td.run.config.integer("seed"), 1);
  EXPECT_EQ(td.group, "learned, td");
  EXPECT_EQ(td.variant, "td");
  EXPECT_EQ(def.group, "learned");
}

TEST(CrossEvaluationPlan, NoSwitchTrainingWithoutModeLearned) {
  TempDir dir("cross-plan");
  CrossEvaluationRequest r = request(dir.path);
  r.variants.clear();
  r.modes = {"oracle", "off", "on"};
  const CrossEvaluationPlan plan = plan_cross_evaluation(r);
  EXPECT_TRUE(plan.train.empty());
  EXPECT_EQ(plan.pretrain.size(), 2u);
  EXPECT_EQ(plan.deploy.size(), 2u * 2u * 3u);  // LLPs x schedules x modes, one deployment seed
}

TEST(CrossEvaluationVariants, PretrainingIsNotDuplicated) {
  TempDir dir("cross-plan");
  const CrossEvaluationPlan plan = plan_cross_evaluation(request(dir.path));
  ASSERT_EQ(plan.pretrain.size(), 2u);
  std::set<fs::path> llps;
  for (const auto& j : plan.pretrain) llps.insert(j.run.out / "policies" / "llp.tdp");
  for (const auto* list : {&plan.train, &plan.deploy})
    for (const auto& j : *list) EXPECT_TRUE(llps.count(*j.run.llp)) << j.run.out;
  std::set<fs::path> folders;  // and no two runs share a folder
  for (const auto* list : {&plan.pretrain, &plan.train, &plan.deploy})
    for (const auto& j : *list) EXPECT_TRUE(folders.insert(j.run.out).second) << j.run.out;
}

TEST(CrossEvaluationVariants, DeploymentsUseTheVariantsSwitchAndOverlay) {
  TempDir dir("cross-plan");
  const CrossEvaluationPlan plan = plan_cross_evaluation(request(dir.path));
  // Per LLP, schedule and seed: off, on, 2 default and 2 td switches.
  ASSERT_EQ(plan.deploy.size(), 2u * 2u * 6u);
  const fs::path runs = dir.path / "runs" / "llp7" / "hard";
  const auto& td = job_in(plan.deploy, runs / "learned-td-st2-seed11");
  EXPECT_EQ(td.label, "learned-td-st2");
  EXPECT_EQ(td.group, "learned, td");
  EXPECT_EQ(td.run.config.choice("switch.mode"), "learned");
  EXPECT_EQ(td.run.config.choice("switch.input"), "level");
  EXPECT_EQ(*td.run.hlp, dir.path / "switch-train" / "llp7-seed2-td" / "policies" / "hlp.tdp");
  const auto& def = job_in(plan.deploy, runs / "learned-st2-seed11");
  EXPECT_EQ(def.group, "learned");
  EXPECT_EQ(def.run.config.choice("switch.input"), "outcome");
  EXPECT_EQ(job_in(plan.deploy, runs / "off-seed11").run.config.choice("switch.input"), "outcome");
  EXPECT_EQ(job_in(plan.deploy, runs / "on-seed11").group, "on");
}

TEST(CrossEvaluationVariants, TheEmbeddedConfigsAreTheSourceFiles) {
  for (const char* name : {"td-switch.yaml", "paper-switch.yaml"})
    EXPECT_EQ(embedded_config(name), experiments::testing::bytes(kSource + "/configs/" + name)) << name;
  try {
    embedded_config("nope.yaml");
    FAIL() << "an unknown embedded config was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("td-switch.yaml"), std::string::npos) << e.what();
  }
}

TEST(CrossEvaluationVariants, NoVariantWithoutModeLearned) {
  TempDir dir("cross-plan");
  CrossEvaluationRequest r = request(dir.path);
  r.modes = {"off", "on"};
  EXPECT_THROW(plan_cross_evaluation(r), ConfigError);
}

// read_switch_variants refuses `argument` with a message that names it.
void expect_refused(const std::vector<std::string>& arguments, const std::string& argument, const std::string& why) {
  try {
    read_switch_variants(arguments, Config("hallway"));
    FAIL() << "accepted " << argument;
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--variant '" + argument + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(why), std::string::npos) << m;
  }
}

TEST(CrossEvaluationVariants, BadArgumentsAreRefusedByName) {
  TempDir dir("cross-plan");
  fs::create_directories(dir.path);
  const std::string good = kSource + "/configs/td-switch.yaml";
  const fs::path bad_key = dir.path / "bad-key.yaml", bad_value = dir.path / "bad-value.yaml",
                 bad_yaml = dir.path / "bad.yaml";
  std::ofstream(bad_key) << "switch:\n  nope: 1\n";
  std::ofstream(bad_value) << "switch:\n  input: sometimes\n";
  std::ofstream(bad_yaml) << "switch: [unclosed\n";
  expect_refused({"td"}, "td", "NAME=FILE");
  expect_refused({"=" + good}, "=" + good, "empty");
  expect_refused({"a/b=" + good}, "a/b=" + good, "letters, digits");
  expect_refused({"td=" + good, "td=" + good}, "td=" + good, "twice");
  expect_refused({"td=/nonexistent/x.yaml"}, "td=/nonexistent/x.yaml", "cannot read");
  expect_refused({"td=" + dir.path.string()}, "td=" + dir.path.string(), "cannot read");
  expect_refused({"td=" + bad_key.string()}, "td=" + bad_key.string(), "nope");
  expect_refused({"td=" + bad_value.string()}, "td=" + bad_value.string(), "sometimes");
  expect_refused({"td=" + bad_yaml.string()}, "td=" + bad_yaml.string(), "YAML");
  const auto ok = read_switch_variants({"td=" + good, "paper=" + kSource + "/configs/paper-switch.yaml"}, Config());
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[1].name, "paper");
  EXPECT_EQ(ok[1].overlay, embedded_config("paper-switch.yaml"));
}

}  // namespace
}  // namespace tdswitch::studies
