// OUT/summary.json as types: a summary survives to_json then from_json unchanged (its free-form
// sections included), a summary.json written by a run reads back and dumps to the same bytes, and a
// missing or mistyped field is refused with SummaryError naming the field's path.
#include "experiments/run_summary.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include "experiments/experiments.hpp"

namespace tdswitch::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

RunSummary example() {
  RunSummary s;
  s.experiment = "hallway-deploy";
  s.seed = 18446744073709551615ULL;  // the largest seed: stays unsigned
  s.episodes = 300;
  s.wall_time_s = 1.25;
  s.agent_steps = 123456789012;
  s.agent_steps_per_s = 98765.4321;
  s.agents["runner"] = {300, 12, 0.9, 0.9599999785423279, ReviewSummary{3, 1}};
  s.agents["blocker"] = {300, 0, 0.5, 0.5, std::nullopt};
  s.team = {300, 12, 0.45};
  AgentChangeSummary a;
  a.first_failure = 4;
  a.learning_episodes = 7;
  a.segment_success = 0.75;
  a.last100_success = 0.8;
  a.last100_learning_episodes = 2;
  a.last100_greedy_success = 0.81;
  a.last20_learning_episodes = 1;
  a.recovered_episode = 40;
  a.episodes_until_recovered = 39;
  AgentChangeSummary b;  // the optional fields left empty: written as null
  b.segment_success = 1;
  b.last100_success = 1;
  s.changes.push_back({1, 150, {{"friction", 0.3}}, {{"runner", a}, {"blocker", b}}});
  s.changes.push_back({151, 300, {}, {{"runner", b}}});
  s.sections = {{"calibration", {{"a", 0.5}}}, {"prerequisites", {{"pretrain", "OUT/pretrain"}}}};
  return s;
}

// The text of `j` with `edit` applied, as a summary: throws what from_json throws.
RunSummary parse_edited(const std::function<void(json&)>& edit) {
  json j = example();
  edit(j);
  return j.get<RunSummary>();
}

// The SummaryError that reading `edit`ed JSON throws (fails the test when none is thrown).
SummaryError refusal(const std::function<void(json&)>& edit) {
  try {
    parse_edited(edit);
  } catch (const SummaryError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return SummaryError("", "");
}

TEST(RunSummary, RoundTripsThroughJson) {
  const RunSummary s = example();
  EXPECT_EQ(json(s).get<RunSummary>(), s);
  // And through the text, as summary.json is written and read.
  EXPECT_EQ(json::parse(json(s).dump(2)).get<RunSummary>(), s);
}

TEST(RunSummary, WritesTheKeysOfSummaryJson) {
  const json j = example();
  EXPECT_TRUE(j["seed"].is_number_unsigned());
  EXPECT_EQ(j["calibration"]["a"], 0.5);  // the sections sit at the top level, beside the typed keys
  EXPECT_FALSE(j.contains("sections"));
  EXPECT_EQ(j["agents"]["runner"]["learning_spans_reviewed"], json({{"kept", 3}, {"undone", 1}}));
  EXPECT_FALSE(j["agents"]["blocker"].contains("learning_spans_reviewed"));
  const json& runner = j["changes"][0]["agents"]["runner"];
  EXPECT_EQ(runner["first_failure"], 4);
  EXPECT_TRUE(runner["first_learning"].is_null());
  EXPECT_TRUE(runner["last100_learning_success"].is_null());
  EXPECT_EQ(runner["last100_greedy_success"], 0.81);
  EXPECT_EQ(j["changes"][0]["environment"]["friction"], 0.3);
  EXPECT_FALSE(j["changes"][1].contains("environment"));  // an empty environment is left out
}

// What a run writes reads back to the same bytes: the summary.json of a run is written through
// RunSummary, and rewriting what it read changes nothing.
TEST(RunSummary, ARunsSummaryRereadsToTheSameBytes) {
  testing::TempDir t("run-summary");
  RunRequest r = testing::quiet_request("hallway-pretrain", t.path / "pre");
  r.config.set("pretrain.episodes", "120", "test");
  r.config.set("env.change_every", "50", "test");
  r.config.set("pretrain.checkpoint_every", "60", "test");
  r.config.set("pretrain.checkpoint_episodes", "5", "test");
  r.config.set("pretrain.eval_episodes", "5", "test");
  run_experiment(r);
  const auto file = t.path / "pre" / "summary.json";
  const RunSummary s = read_run_summary(file);
  EXPECT_EQ(s.experiment, "hallway-pretrain");
  EXPECT_EQ(s.episodes, 120);
  EXPECT_EQ(s.team.episodes, 120);
  EXPECT_TRUE(s.sections.contains("checkpoints"));
  EXPECT_EQ(json(s).dump(2) + "\n", testing::bytes(file));
}

TEST(RunSummary, RefusesAMissingFieldNamingIt) {
  const SummaryError e = refusal([](json& j) { j["changes"][1]["agents"]["runner"].erase("segment_success"); });
  EXPECT_EQ(e.field, "changes[1].agents.runner.segment_success");
  EXPECT_THAT(e.what(), HasSubstr("changes[1].agents.runner.segment_success: missing"));
  EXPECT_EQ(refusal([](json& j) { j.erase("team"); }).field, "team");
  EXPECT_EQ(refusal([](json& j) { j["agents"]["blocker"].erase("final_success_ratio"); }).field,
            "agents.blocker.final_success_ratio");
}

TEST(RunSummary, RefusesAMistypedFieldNamingIt) {
  const SummaryError e = refusal([](json& j) { j["team"]["learning_episodes"] = "many"; });
  EXPECT_EQ(e.field, "team.learning_episodes");
  EXPECT_THAT(e.what(), HasSubstr("team.learning_episodes: an integer expected, found string"));
  // A number where an integer belongs is no integer.
  EXPECT_EQ(refusal([](json& j) { j["changes"][0]["episode"] = 1.5; }).field, "changes[0].episode");
  EXPECT_EQ(refusal([](json& j) { j["seed"] = -1; }).field, "seed");
  EXPECT_EQ(refusal([](json& j) { j["changes"] = json::object(); }).field, "changes");
  EXPECT_EQ(refusal([](json& j) { j["changes"][0]["agents"]["runner"]["first_failure"] = true; }).field,
            "changes[0].agents.runner.first_failure");
  EXPECT_EQ(refusal([](json& j) { j["experiment"] = 3; }).field, "experiment");
}

// Summaries written before the tail split and the late-learning count lack those fields.
TEST(RunSummary, ReadsAnOlderSummaryWithoutTheTailSplit) {
  const RunSummary s = parse_edited([](json& j) {
    for (const char* key : {"last100_learning_episodes", "last100_greedy_success", "last100_learning_success",
                            "last20_learning_episodes"})
      j["changes"][0]["agents"]["runner"].erase(key);
  });
  const AgentChangeSummary& a = s.changes[0].agents.at("runner");
  EXPECT_EQ(a.last100_learning_episodes, 0);
  EXPECT_FALSE(a.last100_greedy_success);
  EXPECT_EQ(a.last20_learning_episodes, 0);
  EXPECT_EQ(a.segment_success, 0.75);
}

TEST(RunSummary, ReadRunSummaryNamesTheFile) {
  testing::TempDir t("run-summary");
  std::filesystem::create_directories(t.path);
  const auto file = t.path / "summary.json";
  std::ofstream(file) << R"({"experiment": "hallway-deploy"})";
  try {
    read_run_summary(file);
    FAIL() << "accepted";
  } catch (const SummaryError& e) {
    EXPECT_EQ(e.field, "seed");
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
  }
  EXPECT_THROW(read_run_summary(t.path / "absent.json"), SummaryError);
}

}  // namespace
}  // namespace tdswitch::experiments
