// Checkpoints and --resume in one process: a run stopped at an episode and resumed writes the same
// episodes.csv and policy files as one that was not stopped (pretraining, and deployments with the
// learned switch and a change detector); a corrupt newest checkpoint falls back to the one before;
// another config, a folder without checkpoints and a switch-training run are refused.
#include "experiments/checkpoints.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stop_token>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include "experiments/experiments.hpp"
#include "experiments/run_output.hpp"
#include "facl/interrupted.hpp"

namespace tdswitch::experiments {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("checkpoints") {}
};
using testing::bytes;

RunRequest request(const std::string& experiment, const fs::path& out) {
  RunRequest r = testing::quiet_request(experiment, out);
  r.claim_output = true;
  r.checkpoint_role = "run";
  r.config.set("pretrain.checkpoint_every", "10", "test");
  r.config.set("pretrain.checkpoint_episodes", "5", "test");
  r.config.set("pretrain.eval_episodes", "5", "test");
  return r;
}

// Runs `r` but stops it (as SIGINT does) after episode `stop_at`.
void run_stopped_at(RunRequest r, int stop_at) {
  std::stop_source source;
  r.stop = source.get_token();
  r.on_episode = [stop_at, &source](std::span<const plant::EpisodeRecord> records) {
    if (records[0].episode == stop_at) source.request_stop();
  };
  EXPECT_THROW(run_experiment(r), facl::Interrupted);
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(bytes(a / "episodes.csv"), bytes(b / "episodes.csv"));
  for (const auto& f : fs::directory_iterator(a / "policies"))
    EXPECT_EQ(bytes(f.path()), bytes(b / "policies" / f.path().filename())) << f.path().filename();
  EXPECT_THAT(bytes(b / "run.json"), HasSubstr("\"complete\""));
}

TEST(Checkpoints, StoreKeepsTheNewestThreeAndRefusesAnotherRun) {
  TempDir t;
  const CheckpointStore store(t.path, {"hallway-deploy", "abc", "controller/diana"});
  for (const int e : {0, 5, 10, 12}) {
    facl::Checkpoint c;
    c.add("state", std::to_string(e));
    store.save(e, c);
  }
  EXPECT_EQ(store.episodes(), (std::vector<int>{5, 10, 12}));
  EXPECT_EQ(store.load(10).section("state", "t"), "10");
  EXPECT_EQ(store.load_latest()->first, 12);
  const CheckpointStore other_config(t.path, {"hallway-deploy", "abd", "controller/diana"});
  EXPECT_THAT([&] { other_config.load(10); },
              ::testing::ThrowsMessage<facl::CheckpointError>(HasSubstr("another configuration")));
  const CheckpointStore other_experiment(t.path, {"territory-deploy", "abc", "controller/diana"});
  EXPECT_THAT([&] { other_experiment.load(10); },
              ::testing::ThrowsMessage<facl::CheckpointError>(HasSubstr("of the experiment 'hallway-deploy'")));
  const CheckpointStore plant(t.path, {"hallway-deploy", "abc", "plant"});
  for (const int e : {5, 10, 11}) plant.save(e, {});
  EXPECT_EQ(latest_common_checkpoint(t.path, {"plant", "controller/diana"}), 10);
  EXPECT_EQ(latest_common_checkpoint(t.path, {"plant", "switch/team"}), std::nullopt);
}

TEST(Checkpoints, ResumedPretrainingEqualsAnUninterruptedOne) {
  TempDir t;
  RunRequest twin = request("hallway-pretrain", t.path / "twin");
  twin.config.set("pretrain.episodes", "40", "test");
  run_experiment(twin);
  RunRequest cut = twin;
  cut.out = t.path / "cut";
  cut.checkpoint_cadence.every_seconds = 1e9;  // only episode 0 and the stop: the stop must save
  run_stopped_at(cut, 17);
  EXPECT_THAT(bytes(cut.out / "run.json"), HasSubstr("\"interrupted\""));
  EXPECT_EQ(CheckpointStore(cut.out, {"hallway-pretrain", "", "run"}).episodes(), (std::vector<int>{0, 17}));
  cut.resume = true;
  run_experiment(cut);
  expect_same_outputs(twin.out, cut.out);
}

class ResumedDeploy : public ::testing::TestWithParam<const char*> {};

TEST_P(ResumedDeploy, EqualsAnUninterruptedOne) {
  TempDir t;
  RunRequest pre = request("hallway-pretrain", t.path / "pre");
  pre.config.set("pretrain.episodes", "100", "test");
  run_experiment(pre);
  RunRequest st = request("hallway-switch-train", t.path / "st");
  st.config.set("switch_train.episodes", "60", "test");
  st.config.set("switch_train.validate_every", "0", "test");
  st.config.set("switch_train.candidates", "1", "test");
  st.llp = t.path / "pre" / "policies" / "llp.tdp";
  run_experiment(st);

  RunRequest twin = request("hallway-deploy", t.path / "twin");
  twin.config.set("deploy.episodes", "30", "test");
  const std::string mode = GetParam();
  // oracle-review: learning spans of 3 after each change, each one reviewed by the LLP (a level of 3
  // greedy episodes), so that checkpoints fall inside pending spans with the fallback's weights.
  const bool review = mode == "oracle-review";
  twin.config.set("switch.mode", review ? "oracle" : mode, "test");
  if (review) {
    twin.config.set("switch.oracle_span", "3", "test");
    twin.config.set("llp.review_before", "3", "test");
  }
  twin.config.set("env.schedule", "random", "test");
  twin.config.set("env.change_every", "7", "test");
  twin.llp = st.llp;
  if (mode == "learned") twin.hlp = t.path / "st" / "policies" / "hlp.tdp";
  run_experiment(twin);
  RunRequest cut = twin;
  cut.out = t.path / "cut";
  cut.checkpoint_cadence.every_seconds = 0.0;  // after every episode
  run_stopped_at(cut, 12);
  // A corrupt newest checkpoint (a disk error) is skipped: the one before still resumes the run.
  const CheckpointStore store(cut.out, {"hallway-deploy", "", "run"});
  const fs::path newest = store.dir() / "ep-00000012.ckpt";
  std::string damaged = bytes(newest);
  damaged[damaged.size() / 2] ^= 1;
  std::ofstream(newest, std::ios::binary | std::ios::trunc) << damaged;
  cut.resume = true;
  run_experiment(cut);
  expect_same_outputs(twin.out, cut.out);
}

INSTANTIATE_TEST_SUITE_P(Modes, ResumedDeploy,
                         ::testing::Values("learned", "oracle-review", "cusum", "threshold", "adwin"));

TEST(Checkpoints, ResumeRefusesAnotherConfigNoCheckpointsAndSwitchTraining) {
  TempDir t;
  RunRequest r = request("hallway-pretrain", t.path / "a");
  r.config.set("pretrain.episodes", "30", "test");
  run_stopped_at(r, 10);
  RunRequest other = r;
  other.resume = true;
  other.config.set("seed", "99", "test");
  EXPECT_THAT([&] { run_experiment(other); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("the configuration differs from the run's")));
  RunRequest wrong = r;
  wrong.resume = true;
  wrong.experiment = "hallway-deploy";
  EXPECT_THAT([&] { run_experiment(wrong); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("holds a run of 'hallway-pretrain'")));
  const std::string csv = bytes(r.out / "episodes.csv");
  fs::remove_all(r.out / "checkpoints");
  RunRequest again = r;
  again.resume = true;
  EXPECT_THAT([&] { run_experiment(again); },
              ::testing::ThrowsMessage<facl::CheckpointError>(HasSubstr("no checkpoint in")));
  EXPECT_EQ(bytes(r.out / "episodes.csv"), csv);  // nothing written is touched
  EXPECT_THAT(bytes(r.out / "run.json"), HasSubstr("\"interrupted\""));
  RunRequest training = request("hallway-switch-train", t.path / "b");
  training.resume = true;
  EXPECT_THAT([&] { run_experiment(training); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not checkpointed")));
}

TEST(Checkpoints, ResumingACompleteRunDoesNothing) {
  TempDir t;
  RunRequest r = request("hallway-pretrain", t.path / "a");
  r.config.set("pretrain.episodes", "20", "test");
  run_experiment(r);
  const std::string csv = bytes(r.out / "episodes.csv");
  const auto written = fs::last_write_time(r.out / "summary.json");
  r.resume = true;
  run_experiment(r);
  EXPECT_EQ(bytes(r.out / "episodes.csv"), csv);
  EXPECT_EQ(fs::last_write_time(r.out / "summary.json"), written);
}

}  // namespace
}  // namespace tdswitch::experiments
