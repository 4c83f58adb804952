#pragma once
// The files of a run: OUT/episodes.csv (one row per episode and agent, flushed after every episode
// so that an interrupted run keeps what it finished), OUT/config.yaml, OUT/summary.json and
// OUT/policies/. JSON and YAML are written atomically (temporary file, then rename).
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plant/episode_driver.hpp"

namespace tdswitch::app {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An in-process run stopped between two episodes because stop_signal() was set (tdswitch run's
// SIGINT/SIGTERM handler): every finished episode is on disk, run.json says "interrupted".
class RunInterrupted : public RunError {
 public:
  using RunError::RunError;
};
// Set (to the signal's number) by a signal handler; checked after every episode of a main run.
std::atomic<int>& stop_signal();

// Creates `dir` (and parents) and checks that a file can be written in it; throws RunError otherwise.
void prepare_output_folder(const std::filesystem::path& dir);
// Write `text` to `path` atomically; throws RunError.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

// OUT/run.json: which run the folder holds and how it ended, so that no folder mixes two runs:
// {"status": "running" | "complete" | "failed" | "interrupted", "experiment", "config_hash"}.
class RunRecord final {
 public:
  // Claims `out` for a run of `experiment` with the effective config `config_yaml`. Refuses
  // (std::invalid_argument, naming the folder) when `out` holds a run already (run.json,
  // episodes.csv or summary.json), unless `force`: then the old run's results are removed first.
  // Refuses an input file (a policy) that lies inside `out`, which the run would overwrite or
  // remove. Writes run.json with status "running".
  RunRecord(const std::filesystem::path& out, bool force, const std::vector<std::filesystem::path>& inputs,
            const std::string& experiment, const std::string& config_yaml);
  void finish(const std::string& status);  // "complete", "failed" or "interrupted"

  static constexpr const char* kFile = "run.json";

 private:
  std::filesystem::path out_;
  std::string experiment_;
  std::string config_hash_;
};

// A deployed controller's or switch's own summary, OUT/nodes/<role>.json ("/" as "-"): role, run,
// status (complete, failed, interrupted) and "dropped" (per reason). tdswitch-launch merges them
// into OUT/summary.json ("nodes").
std::filesystem::path node_summary_path(const std::filesystem::path& out, const std::string& role);
void write_node_summary(const std::filesystem::path& out, const std::string& role, const std::string& run,
                        const std::string& status, const nlohmann::json& dropped);

class EpisodeCsv final {
 public:
  EpisodeCsv(const std::filesystem::path& path, std::vector<std::string> agent_names,
             std::vector<std::string> environment_names);
  ~EpisodeCsv();
  EpisodeCsv(const EpisodeCsv&) = delete;
  EpisodeCsv& operator=(const EpisodeCsv&) = delete;

  void write(std::span<const plant::EpisodeRecord> records);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> agent_names_;
  std::vector<std::string> environment_names_;
  std::string line_;
};

}  // namespace tdswitch::app
