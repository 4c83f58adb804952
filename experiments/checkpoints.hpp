#pragma once
// A run's checkpoints on disk: OUT/checkpoints/<role>/ep-<episode>.ckpt, one folder per process
// ("run" in one process; "plant", "controller-diana", "switch-team" deployed). Each file is the
// state after that episode, with a header naming the experiment, the config hash and the role, so
// that nothing is loaded into another run. The newest kKept files are kept: a node's two newest
// periodic ones plus the one it saved when it was stopped, so that nodes that stopped an episode
// apart still share one (latest_common).
#include <filesystem>
#include <exception>
#include <mutex>
#include <thread>
#include <optional>
#include <string>
#include <vector>

#include "facl/checkpoint.hpp"

namespace tdswitch::experiments {

inline constexpr int kKeptCheckpoints = 3;

struct CheckpointIdentity {
  std::string experiment;
  std::string config_hash;
  std::string role;  // "run", "plant", "controller/diana", ...
};

// How often a run saves. Deployed nodes must all use the same every_episodes, so that their
// checkpoints fall on the same episodes.
struct CheckpointCadence {
  int every_episodes = 0;      // > 0: after every N-th episode
  double every_seconds = 1.0;  // with every_episodes = 0: at the first episode end this long after the last save
};

class CheckpointStore final {
 public:
  CheckpointStore(const std::filesystem::path& out, CheckpointIdentity identity);
  ~CheckpointStore();
  CheckpointStore(CheckpointStore&&) = default;

  const std::filesystem::path& dir() const { return dir_; }
  const CheckpointIdentity& identity() const { return identity_; }
  // Adds the header section, writes atomically, then prunes to the newest kKeptCheckpoints.
  // `durable`: facl::write_checkpoint's (false for the save of a node being stopped).
  void save(int episode, facl::Checkpoint c, bool durable = true) const;
  // The same on a thread of its own: `c` holds the state already (serialised by the caller at the
  // episode end), and the disk's fsync (50-100 ms on this VM) no longer holds the run up. A save
  // while one is in flight waits for it first.
  void save_async(int episode, facl::Checkpoint c);
  // Waits for the write in flight; throws its error, if it failed.
  void wait();
  // The episodes with a checkpoint file, ascending (not yet read: a file may still be corrupt).
  std::vector<int> episodes() const;
  // Reads and checks episode `e`'s file: CheckpointError when it is corrupt, of another
  // experiment, config or role, or of another episode.
  facl::Checkpoint load(int episode) const;
  // The newest checkpoint that loads; a corrupt newer one is skipped with a line on stderr.
  // nullopt when there is none at all; CheckpointError when none loads (each one's error named).
  std::optional<std::pair<int, facl::Checkpoint>> load_latest() const;

  static std::filesystem::path role_dir(const std::filesystem::path& out, const std::string& role);

 private:
  std::filesystem::path path_of(int episode) const;
  std::filesystem::path dir_;
  CheckpointIdentity identity_;
  std::thread writer_;
  std::exception_ptr error_;
};

// The newest episode every role has a checkpoint of that reads back whole (tdswitch-launch
// --resume; the nodes check the rest when they load it); nullopt if none.
std::optional<int> latest_common_checkpoint(const std::filesystem::path& out, const std::vector<std::string>& roles);

// Decides when a run saves: due(e) after episode e.
class CheckpointClock final {
 public:
  explicit CheckpointClock(CheckpointCadence cadence);
  bool due(int episode);
  void saved();

 private:
  CheckpointCadence cadence_;
  double last_ = 0.0;
};

// A deployed controller's or switch's checkpoints: its component's state after every episode is
// kept in memory (a node may be stopped in the middle of the next one), written after every N-th
// and the last episode, and, when the node stops early (a signal, a lost peer), the last one
// complete. Thread-safe: a controller calls episode_done from its listener.
class NodeCheckpoints final {
 public:
  NodeCheckpoints(const std::filesystem::path& out, CheckpointIdentity identity, int every, int episodes);
  // The "state" section of episode `e`'s checkpoint; throws CheckpointError.
  std::string load(int episode) const;
  void episode_done(int episode, std::string state);
  // Writes the last episode's state unless it is on disk already; best effort (a line on stderr).
  void save_last() noexcept;

 private:
  void write(int episode, const std::string& state);
  CheckpointStore store_;
  int every_, episodes_;
  mutable std::mutex mutex_;
  int last_ = -1, saved_ = -1;
  std::string state_;
};

}  // namespace tdswitch::experiments
