#pragma once
// What `tdswitch-monitor serve --runs DIR` shows of finished runs: the run folders under DIR (a
// folder with episodes.csv), their episodes as the page's series, the segments an evaluation judged
// bad, and a cross-LLP evaluation folder's table. Files only, no DDS; every path comes from a request
// and is checked to stay inside DIR (no "..", no absolute path, no symlink out).
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tdswitch::monitor {

// A malformed episodes.csv: the message names the file and the line.
class BadRunFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One row of episodes.csv as the page plots it.
struct EpisodeRow {
  std::int64_t episode = 0;
  bool learning_on = false;
  double td_mean = 0, td_std = 0, success_ratio = 0;
};

struct RecordedRun {
  std::vector<std::string> agents;  // in the CSV's order
  std::map<std::string, std::vector<EpisodeRow>> rows;  // per agent, by episode
  nlohmann::ordered_json changes = nlohmann::ordered_json::array();  // [{episode, environment{name: value}}]
  std::int64_t episodes = 0;
};

// Parses an episodes.csv (its columns by name: episode, agent, learning_on, td_mean, td_std,
// success_ratio; the environment is the columns between success_ratio and hlp_output).
RecordedRun parse_episodes_csv(const std::string& text, const std::string& name);

// `request` ("a/b/c", relative) resolved inside `root`: nullopt for an absolute path, a ".."
// component, or a path whose real location (symlinks followed) is outside root's.
std::optional<std::filesystem::path> inside(const std::filesystem::path& root, const std::string& request);

class RecordedRuns final {
 public:
  explicit RecordedRuns(std::filesystem::path root);

  // {"runs": [{path, experiment, episodes, error?}], "evaluations": [{path}]}, paths relative to root.
  nlohmann::ordered_json list() const;
  // The run folder `path`'s series for episodes in [from, to] (all when unset), at most
  // `max_points` per agent (buckets of consecutive episodes: learning and TD std their maximum, the
  // rest their mean), its changes and the bad segments. Throws BadRunFile, std::invalid_argument
  // (no such run folder under root).
  nlohmann::ordered_json series(const std::string& path, std::optional<std::int64_t> from,
                                std::optional<std::int64_t> to, std::size_t max_points) const;
  // A cross-LLP evaluation folder: its runs' table (with each run's folder) and its bad segments.
  nlohmann::ordered_json evaluation(const std::string& path) const;

 private:
  std::shared_ptr<const RecordedRun> load(const std::filesystem::path& folder) const;
  nlohmann::ordered_json bad_segments(const std::filesystem::path& folder, const RecordedRun& run) const;

  std::filesystem::path root_;
  mutable std::mutex mutex_;
  // Parsed runs by folder, with the file's modification time and size they were parsed at.
  struct Cached {
    std::filesystem::file_time_type mtime;
    std::uintmax_t size = 0;
    std::shared_ptr<const RecordedRun> run;
  };
  mutable std::map<std::filesystem::path, Cached> cache_;
};

}  // namespace tdswitch::monitor
