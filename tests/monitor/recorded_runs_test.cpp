// serve's recorded runs (monitor/recorded_runs): episodes.csv parsed by column name, its errors
// naming file and line, paths kept inside --runs, decimation, and the bad segments of an
// evaluation folder placed on the run's episodes.
#include "monitor/recorded_runs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace tdswitch::monitor {
namespace {
namespace fs = std::filesystem;

const char* kHeader =
    "episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio,mass,friction,hlp_output,hlp_reward\n";

std::string rows(int episodes, int change_at) {
  std::string text = kHeader;
  for (int e = 1; e <= episodes; ++e)
    for (const char* a : {"diana", "sharon"})
      text += std::to_string(e) + "," + a + "," + (e % 3 == 0 ? "1" : "0") + ",0.5,0." + std::to_string(e) +
              ",1,1,1,timeout,0,0.25," + (e >= change_at ? "2" : "1") + ",0.1,0,0\n";
  return text;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(RecordedRuns, ParsesByColumnNameWithChanges) {
  const RecordedRun r = parse_episodes_csv(rows(10, 6), "x/episodes.csv");
  EXPECT_EQ(r.agents, (std::vector<std::string>{"diana", "sharon"}));
  ASSERT_EQ(r.rows.at("sharon").size(), 10u);
  EXPECT_EQ(r.episodes, 10);
  EXPECT_TRUE(r.rows.at("diana")[2].learning_on);
  EXPECT_DOUBLE_EQ(r.rows.at("diana")[3].td_std, 0.4);
  ASSERT_EQ(r.changes.size(), 2u);  // the first environment, then the change at 6
  EXPECT_EQ(r.changes[1]["episode"], 6);
  EXPECT_EQ(r.changes[1]["environment"]["mass"], 2.0);
}

TEST(RecordedRuns, ErrorsNameTheLine) {
  std::string text = rows(3, 99);
  text.replace(text.find("0.5,0.2"), 3, "abc");
  try {
    parse_episodes_csv(text, "r/episodes.csv");
    FAIL() << "no error";
  } catch (const BadRunFile& e) {
    EXPECT_STREQ(e.what(), "r/episodes.csv line 4: column td_mean: 'abc' is not a number");
  }
  EXPECT_THROW(parse_episodes_csv(std::string(kHeader) + "1,diana,0\n", "r"), BadRunFile);            // short row
  EXPECT_THROW(parse_episodes_csv("episode,agent\n1,diana\n", "r"), BadRunFile);                      // no td_std
  EXPECT_THROW(parse_episodes_csv(rows(2, 9) + "1,diana,0,0,0,1,1,1,t,0,0,1,0.1,0,0\n", "r"), BadRunFile);  // episode back
  EXPECT_THROW(parse_episodes_csv("", "r"), BadRunFile);
}

TEST(RecordedRuns, PathsStayInside) {
  const fs::path root = fs::temp_directory_path() / ("recorded_runs_test_" + std::to_string(::getpid()));
  fs::remove_all(root);
  write(root / "runs/a/episodes.csv", rows(2, 9));
  write(root / "outside/episodes.csv", rows(2, 9));
  fs::create_directory_symlink(root / "outside", root / "runs/link");
  const fs::path runs = root / "runs";
  EXPECT_TRUE(inside(runs, "a"));
  EXPECT_TRUE(inside(runs, "a/episodes.csv"));
  EXPECT_FALSE(inside(runs, "../outside"));
  EXPECT_FALSE(inside(runs, "a/../../outside"));
  EXPECT_FALSE(inside(runs, "/etc"));
  EXPECT_FALSE(inside(runs, ""));
  EXPECT_FALSE(inside(runs, "link"));  // a symlink out of the folder
  EXPECT_FALSE(inside(runs, "link/episodes.csv"));
  RecordedRuns rr(runs);
  const auto list = rr.list();
  ASSERT_EQ(list["runs"].size(), 1u);  // the link is not listed
  EXPECT_EQ(list["runs"][0]["path"], "a");
  EXPECT_THROW(rr.series("link", std::nullopt, std::nullopt, 10), std::invalid_argument);
  fs::remove_all(root);
}

TEST(RecordedRuns, DecimatesAndZooms) {
  const fs::path root = fs::temp_directory_path() / ("recorded_runs_dec_" + std::to_string(::getpid()));
  fs::remove_all(root);
  write(root / "a/episodes.csv", rows(1000, 2000));
  RecordedRuns rr(root);
  const auto all = rr.series("a", std::nullopt, std::nullopt, 100);
  EXPECT_TRUE(all["decimated"]);
  ASSERT_EQ(all["agents"]["diana"].size(), 100u);
  EXPECT_EQ(all["agents"]["diana"][1][0], 11);  // buckets of 10 episodes
  EXPECT_EQ(all["agents"]["diana"][1][4], 1);   // learning in any of them
  const auto window = rr.series("a", 500, 549, 100);
  EXPECT_FALSE(window["decimated"]);
  ASSERT_EQ(window["agents"]["diana"].size(), 50u);
  EXPECT_EQ(window["agents"]["diana"][0][0], 500);
  fs::remove_all(root);
}

TEST(RecordedRuns, BadSegmentsFromTheEvaluationFolder) {
  const fs::path root = fs::temp_directory_path() / ("recorded_runs_eval_" + std::to_string(::getpid()));
  fs::remove_all(root);
  write(root / "eval/deploy/llp1-hard-learned-s3/episodes.csv", rows(20, 11));
  write(root / "eval/cross_evaluation.json", R"({"game": "hallway",
    "runs": [{"llp": 1, "schedule": "hard", "label": "learned", "seed": 3, "success": 0.5, "out": "deploy/llp1-hard-learned-s3"}],
    "bad_segments": [{"llp": 1, "schedule": "hard", "label": "learned", "seed": 3, "segment": 1, "episode": 11,
                      "collapse": true, "shortfall": false, "stuck": true},
                     {"llp": 2, "schedule": "hard", "label": "learned", "seed": 3, "segment": 0, "episode": 1,
                      "collapse": true, "shortfall": false, "stuck": false}]})");
  RecordedRuns rr(root);
  const auto s = rr.series("eval/deploy/llp1-hard-learned-s3", std::nullopt, std::nullopt, 100);
  ASSERT_EQ(s["bad_segments"].size(), 1u);  // the other LLP's segment is not this run's
  EXPECT_EQ(s["bad_segments"][0]["from"], 11);
  EXPECT_EQ(s["bad_segments"][0]["to"], 20);
  EXPECT_EQ(s["bad_segments"][0]["verdict"], "collapse, stuck");
  const auto e = rr.evaluation("eval");
  ASSERT_EQ(e["runs"].size(), 1u);
  EXPECT_EQ(e["runs"][0]["run"], "eval/deploy/llp1-hard-learned-s3");
  EXPECT_EQ(rr.list()["evaluations"][0]["path"], "eval");
  fs::remove_all(root);
}

}  // namespace
}  // namespace tdswitch::monitor
