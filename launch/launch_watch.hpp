#pragma once
// What tdswitch-launch watches while its nodes run: the plant's OUT/episodes.csv, for the
// progress line and for the --cpus auto trial that picks where the nodes run in lockstep.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/progress.hpp"
#include "launch/launch_plan.hpp"

namespace tdswitch::launch {

// The deployed phase's progress, read from the plant's OUT/episodes.csv (flushed after every
// episode; a row per agent): the rows of the first agent are the episodes, their steps column (+1)
// the plant's exchanges. Reads only what was appended since the last call, and only whole lines; a file
// cut shorter (a resumed attempt) is read again from its start.
class EpisodesCsvTail final {
 public:
  // Episodes up to `played_before` (a resumed attempt's checkpoint) count as done, not as exchanges.
  EpisodesCsvTail(std::filesystem::path path, std::string first_agent, int played_before)
      : path_(std::move(path)), agent_(std::move(first_agent)), played_before_(played_before) {}
  void poll();
  int episodes() const { return episodes_; }
  std::uint64_t exchanges() const { return exchanges_; }

 private:
  std::filesystem::path path_;
  std::string agent_;
  int played_before_;
  std::uintmax_t offset_ = 0;
  bool header_ = true;
  int episodes_ = 0;
  std::uint64_t exchanges_ = 0;
};

// --cpus auto in lockstep (issue 23): whether a hand-off between the nodes is cheaper as a context
// switch on one CPU or as a wake-up of another depends on the host and on its load (here, 21 Dec:
// 7,200 exchanges/s on one CPU against 2,100 not pinned under other builds, 7,200 against 9,000 on
// a quieter day), and a small probe of its own (a pipe ping-pong) picked the wrong one. So the trial
// measures the nodes themselves: it moves every thread of every node between the one CPU and all
// allowed ones, in kWindows alternated windows of kEpisodes episodes each (the episode under way
// at a move is not counted), and keeps the one CPU unless not pinned was more than 10 % faster.
// About 3 x kWindows episodes, at most half of them in the slower placement.
class PlacementTrial final {
 public:
  static constexpr int kWindows = 4;
  static constexpr int kEpisodes = 2;
  static constexpr double kSpreadMargin = 1.10;

  PlacementTrial(int cpu, std::vector<int> all, std::vector<pid_t> nodes)
      : cpu_(cpu), all_(std::move(all)), nodes_(std::move(nodes)) {}

  bool decided() const { return decided_; }
  bool pinned() const { return pinned_; }
  const std::string& note() const { return note_; }

  // After every read of the episodes: the exchanges and episodes done so far.
  void observe(std::uint64_t exchanges, int episodes);

  // The run ended before the trial did: the nodes stayed where they were.
  void unfinished();

 private:
  void move(bool to_one_cpu);
  void decide(int episodes);

  int cpu_;
  std::vector<int> all_;
  std::vector<pid_t> nodes_;
  int window_ = 0;  // even: on one CPU (where the nodes start), odd: not pinned
  int last_episodes_ = 0;
  int window_start_episodes_ = -1;
  std::uint64_t window_start_exchanges_ = 0;
  std::chrono::steady_clock::time_point window_start_;
  std::vector<double> pinned_rates_, spread_rates_;
  bool decided_ = false;
  bool pinned_ = true;
  std::string note_;
};

// What carries over from one attempt to the next.
struct WatchState {
  std::optional<experiments::Progress> progress;  // from the first start of the nodes
  std::uint64_t played_exchanges = 0;  // by the nodes of this launch, every attempt
  bool placement_decided = false;  // --cpus auto in lockstep: a respawn keeps what the trial found
  std::string placement_note;  // how auto chose, for summary.json
};

// One attempt's watch. The trial's verdict "not pinned" sets the deployment's cpus to "none", so
// that a respawned attempt starts there.
class AttemptWatch final {
 public:
  AttemptWatch(Deployment& d, WatchState& state, const std::vector<pid_t>& nodes, int resume_from);
  // Called every few ms: reads the episodes every 200 ms, and at every call while the trial runs
  // (its windows are a few episodes of a fraction of a second).
  void poll();
  // After the attempt: the last rows read, the live line ended, an unfinished trial noted.
  void finish();

 private:
  std::uint64_t read_episodes();  // the exchanges new since the last read

  Deployment& d_;
  WatchState& state_;
  EpisodesCsvTail tail_;
  std::optional<PlacementTrial> trial_;
  std::chrono::steady_clock::time_point last_poll_;
};

}  // namespace tdswitch::launch
