// The in-process experiments on tiny budgets: what each writes, the checkpoint and candidate
// selection, the screened validation schedule, determinism, and the refusals.
#include "experiments/experiments.hpp"
#include "assembly/game_setup.hpp"
#include "experiments/segment_judgement.hpp"

#include "facl/policy_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tdswitch::experiments {

using assembly::Config;
using assembly::GameSetup;
using assembly::LearningPhase;
using assembly::make_game_setup;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("experiments") {}
};
using testing::bytes;

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

RunRequest request(const std::string& experiment, const fs::path& out) { return testing::quiet_request(experiment, out); }

// A hallway pretraining of 300 episodes into `out`.
RunRequest small_pretraining(const fs::path& out) {
  RunRequest r = request("hallway-pretrain", out);
  r.config.set("pretrain.episodes", "300", "test");
  r.config.set("pretrain.checkpoint_every", "100", "test");
  r.config.set("pretrain.checkpoint_episodes", "10", "test");
  r.config.set("pretrain.eval_episodes", "5", "test");
  return r;
}

// A pretrained hallway LLP of 300 episodes, shared by the tests below.
fs::path pretrained(const fs::path& dir) {
  run_experiment(small_pretraining(dir / "pre"));
  return dir / "pre" / "policies" / "llp.tdp";
}

TEST(Experiments, PretrainKeepsTheBestCheckpoint) {
  TempDir t;
  pretrained(t.path);
  const json s = read_json(t.path / "pre" / "summary.json");
  ASSERT_EQ(s["checkpoints"]["list"].size(), 3u);  // at 100, 200, 300
  double best = -1;
  for (const auto& c : s["checkpoints"]["list"]) best = std::max(best, c["greedy_success"].get<double>());
  EXPECT_EQ(s["checkpoints"]["kept_greedy_success"].get<double>(), best);
  EXPECT_EQ(s["episodes"], 300);
  for (const char* f : {"episodes.csv", "config.yaml", "policies/llp.tdp"}) EXPECT_TRUE(fs::exists(t.path / "pre" / f)) << f;
}

RunRequest switch_train(const fs::path& dir, const fs::path& llp, const std::string& out) {
  RunRequest r = request("hallway-switch-train", dir / out);
  r.llp = llp;
  r.config.set("switch_train.episodes", "300", "test");
  r.config.set("switch_train.change_every", "100", "test");
  r.config.set("switch_train.candidates", "2", "test");
  r.config.set("switch_train.validate_every", "150", "test");
  r.config.set("switch_train.validation_episodes", "401", "test");
  r.config.set("switch_train.validation_change_every", "100", "test");
  r.config.set("switch_train.screen_episodes", "3", "test");
  r.config.set("switch.calibration_episodes", "20", "test");
  return r;
}

TEST(Experiments, SwitchTrainKeepsTheBestCheckpointOfAllCandidates) {
  TempDir t;
  const fs::path llp = pretrained(t.path);
  run_experiment(switch_train(t.path, llp, "st"));
  const json s = read_json(t.path / "st" / "summary.json");
  const json& v = s["validation"];
  EXPECT_EQ(v["candidates"], 2);
  ASSERT_EQ(v["list"].size(), 4u);  // each candidate at 150 and 300
  double best = -1e300;
  json kept;
  for (const auto& x : v["list"])
    if (x["score"].get<double>() >= best) best = x["score"].get<double>(), kept = x;  // the last of equals wins
  EXPECT_EQ(v["kept_score"].get<double>(), best);
  EXPECT_EQ(v["kept_candidate"], kept["candidate"]);
  EXPECT_EQ(v["kept_episode"], kept["episode"]);
  for (const auto& x : v["list"]) {  // score = success - 0.1 learning + 0.1 reaction (the defaults)
    EXPECT_NEAR(x["score"].get<double>(),
                x["success"].get<double>() - 0.1 * x["learning_fraction"].get<double>() + 0.1 * x["reaction"].get<double>(),
                1e-12);
  }
  // The screened schedule: at most 4 changes in 401 episodes, alternately breaking and not while both
  // kinds last. This barely trained LLP breaks nearly everywhere, so the breaking ones are found first.
  const json& screen = s["validation_screen"];
  const int breaking = screen["breaking"].get<int>(), fine = screen["not_breaking"].get<int>();
  EXPECT_GE(breaking, 1);
  EXPECT_LE(breaking + fine, 4);
  EXPECT_GE(screen["screened"].get<int>(), breaking + fine);
  EXPECT_TRUE(fs::exists(t.path / "st" / "policies" / "hlp.tdp"));
  // Only the first candidate's episodes are written: one row per episode and agent, plus the header.
  std::ifstream csv(t.path / "st" / "episodes.csv");
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(csv), {}, '\n'), 1 + 300 * 2);
}

TEST(Experiments, SwitchTrainIsDeterministic) {
  TempDir t;
  const fs::path llp = pretrained(t.path);
  run_experiment(switch_train(t.path, llp, "a"));
  run_experiment(switch_train(t.path, llp, "b"));
  EXPECT_EQ(bytes(t.path / "a" / "episodes.csv"), bytes(t.path / "b" / "episodes.csv"));
  EXPECT_EQ(bytes(t.path / "a" / "policies" / "hlp.tdp"), bytes(t.path / "b" / "policies" / "hlp.tdp"));
  RunRequest other = switch_train(t.path, llp, "c");
  other.config.set("seed", "2", "test");
  run_experiment(other);
  EXPECT_NE(bytes(t.path / "a" / "policies" / "hlp.tdp"), bytes(t.path / "c" / "policies" / "hlp.tdp"));
}

TEST(Experiments, DeployEveryModeWritesItsRun) {
  TempDir t;
  const fs::path llp = pretrained(t.path);
  for (const char* mode : {"off", "on", "threshold", "scaled-threshold", "cusum", "page-hinkley", "adwin", "oracle"}) {
    RunRequest r = request("hallway-deploy", t.path / mode);
    r.llp = llp;
    r.config.set("deploy.episodes", "120", "test");
    r.config.set("switch.mode", mode, "test");
    r.config.set("switch.calibration_episodes", "20", "test");
    run_experiment(r);
    const json s = read_json(t.path / mode / "summary.json");
    EXPECT_EQ(s["team"]["episodes"], 120) << mode;
    const int learning = s["team"]["learning_episodes"].get<int>();
    if (std::string(mode) == "off") {
      EXPECT_EQ(learning, 0);
    }
    if (std::string(mode) == "on") {
      EXPECT_EQ(learning, 120);
    }
    if (std::string(mode) != "off" && std::string(mode) != "on" && std::string(mode) != "threshold" &&
        std::string(mode) != "oracle") {
      EXPECT_TRUE(s.contains("calibration")) << mode << ": the detectors calibrate on the LLP";
    }
  }
}

// Each segment's tail is split into its greedy and learning episodes, as episodes.csv has them:
// oracle 10 learns in the first 10 episodes of each 40-episode segment, so each tail is 10 learning
// and 30 greedy episodes.
TEST(Experiments, EachSegmentTailIsSplitIntoGreedyAndLearningEpisodes) {
  TempDir t;
  RunRequest r = request("hallway-deploy", t.path / "oracle");
  r.llp = pretrained(t.path);
  r.config.set("deploy.episodes", "120", "test");
  r.config.set("env.schedule", "random", "test");
  r.config.set("env.change_every", "40", "test");
  r.config.set("switch.mode", "oracle", "test");
  r.config.set("switch.oracle_span", "10", "test");
  r.config.set("hallway.tolerance", "2", "test");  // so that this short-trained LLP succeeds now and then
  run_experiment(r);
  const json s = read_json(t.path / "oracle" / "summary.json");
  // episode -> (learning, success) of one agent, from episodes.csv
  std::ifstream csv(t.path / "oracle" / "episodes.csv");
  std::string line, agent;
  std::getline(csv, line);
  std::map<int, std::pair<int, int>> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (agent.empty()) agent = f[1];
    if (f[1] == agent) rows[std::stoi(f[0])] = {std::stoi(f[2]), std::stoi(f[9])};
  }
  ASSERT_EQ(rows.size(), 120u);
  ASSERT_EQ(s["changes"].size(), 2u);  // at 41 and 81
  int successes = 0;
  for (const auto& c : s["changes"]) {
    const json& a = c["agents"][agent];
    int learning = 0, learning_successes = 0, greedy_successes = 0;
    for (int e = c["episode"].get<int>(); e <= c["segment_end"].get<int>(); ++e) {
      learning += rows[e].first;
      (rows[e].first ? learning_successes : greedy_successes) += rows[e].second;
    }
    successes += learning_successes + greedy_successes;
    EXPECT_EQ(learning, 10);
    EXPECT_EQ(a["last100_learning_episodes"], learning);
    EXPECT_DOUBLE_EQ(a["last100_learning_success"].get<double>(), learning_successes / 10.0);
    EXPECT_DOUBLE_EQ(a["last100_greedy_success"].get<double>(), greedy_successes / 30.0);
  }
  EXPECT_GT(successes, 0) << "the check above needs successes to tell the two parts apart";
  // The team's view: the split of the worst tail; a summary from before the split has none (it
  // reads as no learning episode and no rates, as from_json fills them in).
  AgentChangeSummary a, b, later;
  a.segment_success = 0.9, a.last100_success = 0.9, a.first_failure = 45, a.last100_greedy_success = 0.9;
  b.segment_success = 0.8, b.last100_success = 0.5, b.first_failure = 42, b.first_learning = 43;
  b.last100_learning_episodes = 20, b.last100_greedy_success = 0.6, b.last100_learning_success = 0.1;
  later.segment_success = 1.0, later.last100_success = 1.0;
  const std::vector<ChangeSummary> changes{{41, 80, {}, {{"a", a}, {"b", b}}}, {81, 120, {}, {{"a", later}}}};
  const auto segments = segments_of(changes);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_DOUBLE_EQ(segments[0].tail, 0.5);
  EXPECT_EQ(segments[0].tail_learning, 20);
  EXPECT_DOUBLE_EQ(segments[0].tail_greedy_success.value(), 0.6);
  EXPECT_DOUBLE_EQ(segments[0].tail_learning_success.value(), 0.1);
  EXPECT_EQ(segments[0].first_failure, 42);
  EXPECT_EQ(segments[1].tail_learning, 0);
  EXPECT_FALSE(segments[1].tail_greedy_success.has_value());
  EXPECT_FALSE(segments[1].tail_learning_success.has_value());
  // A collapse below both off and on, and its table text.
  SegmentView off = segments[1], on = segments[1];
  off.tail = 0.9;
  json bad = json::array();
  SegmentTally tally;
  judge_run({segments[0]}, {off}, {on}, {{"mode", "x"}}, tally, bad);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_TRUE(bad[0]["collapse"].get<bool>());
  EXPECT_EQ(tail_split_text(bad[0]), "20 learning episodes; greedy 0.60, learning 0.10");
  EXPECT_EQ(tail_split_text(json{{"tail", 0.2}, {"tail_learning_episodes", 100}, {"tail_greedy_success", nullptr},
                                 {"tail_learning_success", 0.2}}),
            "100 learning episodes; greedy -, learning 0.20");
  EXPECT_EQ(tail_split_text(json{{"tail", 0.2}}), "-");  // a summary from before the split
}

// A collapse's depth is how far its tail falls below the worse of off's and on's; a tally sums the
// depths and keeps the worst tail, shortfalls and good segments add no depth, and merged tallies
// add up.
TEST(Experiments, CollapsesAreCountedWithTheirDepthAndWorstTail) {
  auto view = [](double tail) {
    SegmentView v;
    v.tail = tail;
    v.success = tail;
    return v;
  };
  //                 collapse (0.9/0.8 -> 0.5)  shortfall only (0.9/0.6 -> 0.7)  fine  collapse (1.0/0.95 -> 0.85)
  const std::vector<SegmentView> mine{view(0.5), view(0.7), view(0.95), view(0.85)};
  const std::vector<SegmentView> off{view(0.9), view(0.9), view(0.95), view(1.0)};
  const std::vector<SegmentView> on{view(0.8), view(0.6), view(0.95), view(0.95)};
  json bad = json::array();
  SegmentTally tally;
  judge_run(mine, off, on, {{"mode", "x"}}, tally, bad);
  EXPECT_EQ(tally.collapses, 2);
  EXPECT_EQ(tally.shortfalls, 3);
  EXPECT_NEAR(tally.collapse_depth, 0.3 + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(tally.worst_collapse_tail.value(), 0.5);
  EXPECT_EQ(collapses_text(tally.to_json()), "2 (depth 0.40, worst 0.50)");
  SegmentTally none, sum;
  judge_run({view(1.0)}, {view(1.0)}, {view(1.0)}, {{"mode", "x"}}, none, bad);
  EXPECT_EQ(collapses_text(none.to_json()), "0");
  EXPECT_TRUE(none.to_json()["worst_collapse_tail"].is_null());
  sum.add(none);
  sum.add(tally);
  sum.add(tally);
  EXPECT_EQ(collapses_text(sum.to_json()), "4 (depth 0.80, worst 0.50)");
  EXPECT_EQ(collapses_text(json{{"collapses", 3}}), "3");  // a report from before the depth
}

// llp.deploy_sigma is the noise of the LLP's learning in deployment only: a deploy run that learns
// changes with it (the hallway default is 0.6; -1 is llp.sigma, 0.9); pretraining does not see it.
TEST(Experiments, TheDeployedLearningNoiseAppliesToDeployRunsOnly) {
  TempDir t;
  const fs::path llp = pretrained(t.path);
  auto deploy = [&](const std::string& name, const char* sigma) {
    RunRequest r = request("hallway-deploy", t.path / name);
    r.llp = llp;
    r.config.set("deploy.episodes", "40", "test");
    r.config.set("switch.mode", "on", "test");
    if (sigma) r.config.set("llp.deploy_sigma", sigma, "test");
    run_experiment(r);
    return bytes(t.path / name / "episodes.csv");
  };
  const std::string by_default = deploy("default", nullptr);
  EXPECT_EQ(deploy("less-noise", "0.6"), by_default);
  EXPECT_NE(deploy("paper-noise", "0.9"), by_default);

  RunRequest r = small_pretraining(t.path / "pre-deploy-sigma");
  r.config.set("llp.deploy_sigma", "0.2", "test");
  run_experiment(r);
  EXPECT_EQ(bytes(t.path / "pre-deploy-sigma" / "episodes.csv"), bytes(t.path / "pre" / "episodes.csv"));
}

TEST(Experiments, TheDeployedLearningSettingsAreThoseOfTheDeploymentPhaseOnly) {
  Config c{"hallway"};
  const GameSetup training = make_game_setup("hallway", c), deployed = make_game_setup("hallway", c, LearningPhase::kDeployment);
  EXPECT_DOUBLE_EQ(training.llp.sigma, 0.9);
  EXPECT_FALSE(training.llp.review.fallback);
  EXPECT_DOUBLE_EQ(deployed.llp.sigma, 0.6);
  EXPECT_TRUE(deployed.llp.review.fallback);
  c.set("llp.review_fallback_in", "none", "test");
  c.set("llp.deploy_sigma", "0.9", "test");
  const GameSetup as_trained = make_game_setup("hallway", c, LearningPhase::kDeployment);
  EXPECT_DOUBLE_EQ(as_trained.llp.sigma, 0.9);
  EXPECT_FALSE(as_trained.llp.review.fallback);
  c.set("llp.review_fallback_in", "training-and-deployment", "test");  // everywhere
  EXPECT_TRUE(make_game_setup("hallway", c).llp.review.fallback);
  EXPECT_TRUE(make_game_setup("hallway", c, LearningPhase::kDeployment).llp.review.fallback);
  const GameSetup territory = make_game_setup("territory", Config{"territory"}, LearningPhase::kDeployment);
  EXPECT_DOUBLE_EQ(territory.llp.sigma, 0.5);  // its own default, llp.sigma's (it was "-1": use llp.sigma)
  EXPECT_TRUE(territory.llp.review.fallback);
}

TEST(Experiments, AnLlpWhoseActorLeavesTheActionRangeIsRefused) {
  TempDir t;
  const fs::path llp = pretrained(t.path);
  facl::PolicyFile file = facl::read_policy_file(llp);
  file.entries[0].params[3] = 1e308;  // diana/actor: finite, checksummed, and far beyond |F| <= 2
  facl::write_policy_file(t.path / "forged.tdp", file);
  RunRequest r = request("hallway-deploy", t.path / "dep");
  r.llp = t.path / "forged.tdp";
  try {
    run_experiment(r);
    ADD_FAILURE() << "a forged LLP was accepted";
  } catch (const facl::PolicyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("weight 3 is 1e+308, outside the action range [-2, 2]"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(t.path / "dep")) << "refused before anything was written";
}

TEST(Experiments, Refusals) {
  TempDir t;
  EXPECT_THROW(run_experiment(request("hallway-play", t.path / "x")), std::invalid_argument);
  RunRequest r = request("hallway-pretrain", t.path / "x");
  r.config = Config("territory");  // a territory configuration for a hallway experiment
  EXPECT_THROW(run_experiment(r), std::invalid_argument);
  RunRequest clash = request("hallway-switch-train", t.path / "y");  // valid alone, not together
  clash.config.set("hallway.start_max", "20", "test");
  EXPECT_THROW(run_experiment(clash), assembly::ConfigError);
  EXPECT_FALSE(fs::exists(t.path / "y")) << "refused before anything was written";
}

}  // namespace
}  // namespace tdswitch::experiments
