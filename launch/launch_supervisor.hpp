#pragma once
// tdswitch-launch's supervision of its children, whatever they are: a child is an argv, a log file
// and a status file (launch/launch_status.hpp). Starts them, reaps them, notes the first that
// fails, stops the rest by pid (a grace to end on their own, then SIGTERM, then SIGKILL) and says
// how a child ended in words: its own, from its status file, or its exit status when it wrote
// none. No DDS and no configuration: the unit tests start `sh -c ...` as children.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "launch/launch_status.hpp"

namespace tdswitch::launch {

struct ChildSpec {
  std::string role;                   // "plant", "controller/diana", ...
  std::vector<std::string> argv;      // argv[0]: the executable's path
  std::filesystem::path log;          // its stdout and stderr
  std::filesystem::path status_file;  // where it says how it ended
};

// A file's identity as of one moment. The status file left by an earlier attempt or run is not
// the word of the child started since: every node replaces its file (write_file_atomically), so a
// file the child wrote has another inode or modification time than the one seen before its start.
struct FileStamp {
  bool exists = false;
  std::uintmax_t inode = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileStamp&) const = default;
  static FileStamp of(const std::filesystem::path& path);
};

struct Child {
  ChildSpec spec;
  pid_t pid = -1;
  bool running = false;
  int wait_status = 0;        // waitpid's, once it ended
  FileStamp status_before;  // its status file just before it started
  bool exited_ok() const;     // ended, with exit status 0
};

// How long each way of stopping the children waits.
struct StopTimes {
  std::chrono::milliseconds after_main_failure{1000};
  // A node failed: the plant (the main child) names the lost peer itself within its own timeouts.
  std::chrono::milliseconds after_other_failure{4000};
  // The main child completed: the others end after the last episode on their own.
  std::chrono::milliseconds after_main_success{10000};
  std::chrono::milliseconds after_sigterm{5000};  // then SIGKILL
  std::chrono::milliseconds after_sigkill{5000};
};

// What the supervision loop runs besides reaping (either may be empty).
struct SupervisionHooks {
  std::function<void()> poll;             // about every 10 ms: the progress line, the CPU trial
  std::function<bool()> stop_requested;   // true: every child gets SIGTERM (once)
};

class Supervisor final {
 public:
  explicit Supervisor(StopTimes times = {}) : times_(times) {}
  // Whatever still runs gets SIGTERM and, after StopTimes::after_sigterm, SIGKILL; all reaped.
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // fork and exec; the child's stdout and stderr go to spec.log, and it gets SIGTERM when the
  // launcher dies. Throws std::runtime_error when fork fails; a child whose exec fails exits 127.
  void start(ChildSpec spec);

  // Until every child has ended: the first child that does not exit with 0 stops the others
  // (after StopTimes::after_main_failure or after_other_failure); the main child's success stops
  // them after after_main_success, and the first of them that then did not exit with 0 is the
  // failure. With a `deadline`, every child still running then is stopped (SIGTERM, SIGKILL).
  std::optional<std::size_t> supervise(std::size_t main, const SupervisionHooks& hooks = {},
                                       std::optional<std::chrono::milliseconds> deadline = std::nullopt);
  bool timed_out() const { return timed_out_; }  // the last supervise() reached its deadline

  // Waits up to `grace` for every child to end on its own, then SIGTERM, then SIGKILL.
  void stop_all(std::chrono::milliseconds grace);
  void signal_all(int sig);
  bool any_running() const;
  const std::vector<Child>& children() const { return children_; }

  // What child `i` said in its status file, if it wrote one since its start; throws
  // NodeStatusError naming the file when it is malformed.
  std::optional<NodeStatus> status_of(std::size_t i) const;
  // How child `i` ended: "controller/diana (pid 42) exited with status 1: <its error>", or "...
  // was killed by signal 9 (Killed) before writing its status file OUT/nodes/controller-diana.json".
  std::string describe_end(std::size_t i) const;

 private:
  std::optional<std::size_t> reap_one();
  std::optional<std::size_t> first_not_ok() const;

  StopTimes times_;
  std::vector<Child> children_;
  bool timed_out_ = false;
};

// The launcher's error for a failed child: how it ended, in its own words; the words of the
// `witness` (the plant, which names a lost peer) when it is another child and said something else;
// and the failed child's log.
std::string failure_message(const Supervisor& supervisor, std::size_t failed, std::optional<std::size_t> witness);

}  // namespace tdswitch::launch
