// The completion rule (studies/parallel_runs): a run is complete when its marker records the hashes
// of what it read, never by file times; a run killed before its marker is never complete; running
// it again gives the same bytes; a stopped run with a checkpoint resumes to an uninterrupted run's
// bytes.
#include "facl/interrupted.hpp"
#include "studies/parallel_runs.hpp"

#include <stop_token>
#include <chrono>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "experiments/run_output.hpp"
#include "experiments/test_support.hpp"

namespace tdswitch::studies {

using experiments::RunRequest;
using experiments::config_hash;

namespace {

namespace fs = std::filesystem;
using experiments::testing::bytes;
using experiments::testing::TempDir;

RunRequest small_pretraining(const fs::path& out) {
  RunRequest r = experiments::testing::quiet_request("hallway-pretrain", out);
  r.config.set("pretrain.episodes", "200", "test");
  r.config.set("pretrain.checkpoint_every", "100", "test");
  r.config.set("pretrain.checkpoint_episodes", "10", "test");
  r.config.set("pretrain.eval_episodes", "5", "test");
  return r;
}

RunRequest small_deployment(const fs::path& out, const fs::path& llp) {
  RunRequest r = experiments::testing::quiet_request("hallway-deploy", out);
  r.llp = llp;
  r.config.set("switch.mode", "threshold", "test");
  r.config.set("deploy.episodes", "300", "test");
  r.config.set("switch.calibration_episodes", "20", "test");
  return r;
}

// summary.json without its timing fields (agent_steps counts this session's steps, for steps/s).
nlohmann::json untimed(const fs::path& summary) {
  std::ifstream in(summary);
  nlohmann::json j = nlohmann::json::parse(in);
  j.erase("wall_time_s");
  j.erase("agent_steps_per_s");
  j.erase("agent_steps");
  return j;
}

void set_mtime(const fs::path& p, std::chrono::hours shift) {
  fs::last_write_time(p, fs::last_write_time(p) + shift);
}

TEST(Completion, HashesNotFileTimesDecide) {
  TempDir t("completion");
  const RunRequest pre = small_pretraining(t.path / "pre");
  EXPECT_FALSE(run_is_complete(pre));
  run_unless_complete(pre);
  ASSERT_TRUE(run_is_complete(pre));
  const fs::path llp = t.path / "pre" / "policies" / "llp.tdp";
  const RunRequest deploy = small_deployment(t.path / "deploy", llp);
  run_unless_complete(deploy);
  ASSERT_TRUE(run_is_complete(deploy));

  // Clock skew: an input newer than the marker (or a marker from the past) with the same bytes.
  set_mtime(llp, std::chrono::hours(5));
  set_mtime(t.path / "deploy" / "complete", -std::chrono::hours(5));
  EXPECT_TRUE(run_is_complete(deploy));
  // Other bytes in the input: not complete; the old bytes back: complete again.
  const std::string original = bytes(llp);
  std::ofstream(llp, std::ios::binary | std::ios::app) << "x";
  EXPECT_FALSE(run_is_complete(deploy));
  std::ofstream(llp, std::ios::binary | std::ios::trunc) << original;
  EXPECT_TRUE(run_is_complete(deploy));
  // A missing input, another configuration: not complete.
  fs::rename(llp, t.path / "moved.tdp");
  EXPECT_FALSE(run_is_complete(deploy));
  fs::rename(t.path / "moved.tdp", llp);
  RunRequest other = deploy;
  other.config.set("seed", "2", "test");
  EXPECT_FALSE(run_is_complete(other));
  // The marker names the input's hash, so that a reader sees what the run used.
  EXPECT_NE(bytes(t.path / "deploy" / "complete").find("input: " + llp.string() + " " + config_hash(original)),
            std::string::npos);
}

TEST(Completion, AKilledRunIsNeverCompleteAndRerunsToTheSameBytes) {
  TempDir t("completion");
  const RunRequest pre = small_pretraining(t.path / "pre");
  run_unless_complete(pre);
  const RunRequest deploy = small_deployment(t.path / "deploy", t.path / "pre" / "policies" / "llp.tdp");
  run_unless_complete(deploy);
  const std::string csv = bytes(t.path / "deploy" / "episodes.csv");
  const auto summary = untimed(t.path / "deploy" / "summary.json");
  // Killed after writing its results but before its marker; then half-written: a cut episodes.csv.
  fs::remove(t.path / "deploy" / "complete");
  EXPECT_FALSE(run_is_complete(deploy));
  fs::resize_file(t.path / "deploy" / "episodes.csv", csv.size() / 2);
  run_unless_complete(deploy);
  EXPECT_TRUE(run_is_complete(deploy));
  EXPECT_EQ(bytes(t.path / "deploy" / "episodes.csv"), csv);
  EXPECT_EQ(untimed(t.path / "deploy" / "summary.json"), summary);
}

TEST(Completion, AStoppedCommandRunResumesToAnUninterruptedRunsBytes) {
  TempDir t("completion");
  const RunRequest pre = small_pretraining(t.path / "pre");
  run_unless_complete(pre);
  auto command_run = [&](const fs::path& out) {
    RunRequest r = small_deployment(out, t.path / "pre" / "policies" / "llp.tdp");
    r.claim_output = true;
    r.checkpoint_role = "run";
    r.checkpoint_cadence.every_episodes = 40;
    return r;
  };
  run_unless_complete(command_run(t.path / "whole"));
  RunRequest stopped = command_run(t.path / "stopped");
  std::stop_source stop;
  stopped.stop = stop.get_token();
  stopped.on_episode = [&stop](std::span<const plant::EpisodeRecord> records) {
    if (!records.empty() && records.front().episode == 120) stop.request_stop();
  };
  EXPECT_THROW(run_unless_complete(stopped), facl::Interrupted);
  stopped.stop = {};
  EXPECT_FALSE(run_is_complete(stopped));
  ASSERT_EQ(experiments::read_run_status(t.path / "stopped")->status, "interrupted");
  stopped.on_episode = nullptr;
  run_unless_complete(stopped);  // resumes from its checkpoint
  EXPECT_TRUE(run_is_complete(stopped));
  EXPECT_EQ(bytes(t.path / "stopped" / "episodes.csv"), bytes(t.path / "whole" / "episodes.csv"));
  EXPECT_EQ(untimed(t.path / "stopped" / "summary.json"), untimed(t.path / "whole" / "summary.json"));
}

}  // namespace
}  // namespace tdswitch::studies
