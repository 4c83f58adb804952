#pragma once
// The files of a run: OUT/episodes.csv (one row per episode and agent, flushed after every episode
// so that an interrupted run keeps what it finished), OUT/config.yaml, OUT/summary.json and
// OUT/policies/. JSON and YAML are written atomically (temporary file, then rename).
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plant/episode_driver.hpp"

namespace tdswitch::experiments {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};


// Creates `dir` (and parents) and checks that a file can be written in it; throws RunError otherwise.
void prepare_output_folder(const std::filesystem::path& dir);
// Write `text` to `path` atomically; throws RunError.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

// FNV-1a of a run's effective config (its config.yaml), as run.json and the checkpoints record it.
std::string config_hash(const std::string& config_yaml);

// What OUT/run.json says of the run in `out` (status, experiment, config_hash); nullopt when there
// is no run.json. Throws RunError when it does not parse.
struct RunStatus {
  std::string status, experiment, config_hash;
};
std::optional<RunStatus> read_run_status(const std::filesystem::path& out);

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
  // --resume: takes over the run in `out` again. Refuses (std::invalid_argument, naming what is
  // wrong) a folder without run.json, a run of another experiment or with another config hash.
  // The caller checks first that the run is not complete. Writes status "running".
  struct Resume {};
  static void check_resume(const std::filesystem::path& out, const std::string& experiment, const std::string& config_yaml);
  RunRecord(Resume, const std::filesystem::path& out, const std::string& experiment, const std::string& config_yaml);
  void finish(const std::string& status);  // "complete", "failed" or "interrupted"

  static constexpr const char* kFile = "run.json";

 private:
  std::filesystem::path out_;
  std::string experiment_;
  std::string config_hash_;
};

// A deployed controller's or switch's own summary, OUT/nodes/<role>.json ("/" as "-"): role, run,
// status (complete, failed, interrupted), "dropped" (per reason) and, when `error` is not empty,
// "error": the node's own words on why it failed, which tdswitch-launch names in its error
// (launch/launch_status.hpp reads it back). tdswitch-launch merges them into OUT/summary.json ("nodes").
std::filesystem::path node_summary_path(const std::filesystem::path& out, const std::string& role);
void write_node_summary(const std::filesystem::path& out, const std::string& role, const std::string& run,
                        const std::string& status, const nlohmann::json& dropped, const std::string& error = "");

class EpisodeCsv final {
 public:
  // With `keep_rows` (a resumed run): the file must exist with this header and at least that many
  // rows; it is cut after them and appended to. Throws RunError naming what does not fit.
  EpisodeCsv(const std::filesystem::path& path, std::vector<std::string> agent_names,
             std::vector<std::string> environment_names, std::optional<std::size_t> keep_rows = std::nullopt);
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

}  // namespace tdswitch::experiments
