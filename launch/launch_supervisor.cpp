#include "launch/launch_supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace tdswitch::launch {

namespace {

// In the forked child, before exec: only async-signal-safe calls.
[[noreturn]] void become(const ChildSpec& spec, std::vector<char*>& argv, pid_t parent) {
  // A launcher killed with -9 takes its children with it: each gets SIGTERM (and writes its
  // status) instead of running on into OUT. If the launcher died before prctl, leave.
  if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(1);
  const int fd = ::open(spec.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
  }
  ::signal(SIGINT, SIG_DFL);  // the launcher's own handlers are not the child's
  ::signal(SIGTERM, SIG_DFL);
  ::execv(argv[0], argv.data());
  std::fprintf(stderr, "tdswitch-launch: cannot start %s\n", argv[0]);
  ::_exit(127);
}

}  // namespace

FileStamp FileStamp::of(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {true, static_cast<std::uintmax_t>(st.st_ino),
          static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
}

bool Child::exited_ok() const { return !running && WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0; }

Supervisor::~Supervisor() {
  signal_all(SIGTERM);
  stop_all(std::chrono::milliseconds(0));
}

void Supervisor::start(ChildSpec spec) {
  if (spec.argv.empty()) throw std::invalid_argument("child " + spec.role + ": no executable");
  std::vector<char*> argv;  // built before fork: the child only execs
  for (auto& a : spec.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  const FileStamp before = FileStamp::of(spec.status_file);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) become(spec, argv, parent);
  children_.push_back({std::move(spec), pid, true, 0, before});
}

std::optional<std::size_t> Supervisor::reap_one() {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& c = children_[i];
    if (!c.running || ::waitpid(c.pid, &c.wait_status, WNOHANG) != c.pid) continue;
    c.running = false;
    return i;
  }
  return std::nullopt;
}

bool Supervisor::any_running() const {
  for (const auto& c : children_)
    if (c.running) return true;
  return false;
}

void Supervisor::signal_all(int sig) {
  for (const auto& c : children_)
    if (c.running) ::kill(c.pid, sig);
}

void Supervisor::stop_all(std::chrono::milliseconds grace) {
  const std::chrono::milliseconds waits[] = {grace, times_.after_sigterm, times_.after_sigkill};
  const int signals[] = {0, SIGTERM, SIGKILL};  // 0: the grace, nothing sent
  for (int phase = 0; phase < 3 && any_running(); ++phase) {
    if (signals[phase] != 0) signal_all(signals[phase]);
    const auto until = std::chrono::steady_clock::now() + waits[phase];
    while (any_running() && std::chrono::steady_clock::now() < until)
      if (!reap_one()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::optional<std::size_t> Supervisor::first_not_ok() const {
  for (std::size_t i = 0; i < children_.size(); ++i)
    if (!children_[i].exited_ok()) return i;
  return std::nullopt;
}

std::optional<std::size_t> Supervisor::supervise(std::size_t main, const SupervisionHooks& hooks,
                                                 std::optional<std::chrono::milliseconds> deadline) {
  const auto until = deadline ? std::chrono::steady_clock::now() + *deadline : std::chrono::steady_clock::time_point::max();
  std::optional<std::size_t> failed;
  bool forwarded = false;
  timed_out_ = false;
  while (any_running()) {
    if (hooks.poll) hooks.poll();
    if (!forwarded && hooks.stop_requested && hooks.stop_requested()) {
      signal_all(SIGTERM);
      forwarded = true;
    }
    if (std::chrono::steady_clock::now() >= until) {
      timed_out_ = true;
      stop_all(std::chrono::milliseconds(0));
      break;
    }
    const auto i = reap_one();
    if (!i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    const bool ok = children_[*i].exited_ok();
    if (!ok && !failed) {
      failed = i;
      stop_all(*i == main ? times_.after_main_failure : times_.after_other_failure);
    } else if (ok && *i == main) {
      stop_all(times_.after_main_success);
      if (!failed) failed = first_not_ok();
    }
  }
  return failed;
}

std::optional<NodeStatus> Supervisor::status_of(std::size_t i) const {
  const Child& c = children_.at(i);
  if (FileStamp::of(c.spec.status_file) == c.status_before) return std::nullopt;  // none, or an earlier one
  return read_node_status(c.spec.status_file);
}

std::string Supervisor::describe_end(std::size_t i) const {
  const Child& c = children_.at(i);
  const int s = c.wait_status;
  std::string text = c.spec.role + " (pid " + std::to_string(c.pid) + ") ";
  text += WIFSIGNALED(s) ? "was killed by signal " + std::to_string(WTERMSIG(s)) + " (" + ::strsignal(WTERMSIG(s)) + ")"
                         : "exited with status " + std::to_string(WEXITSTATUS(s));
  try {
    const auto said = status_of(i);
    if (!said) return text + (WIFSIGNALED(s) ? " before writing" : " without writing") + " its status file " +
                      c.spec.status_file.string();
    return said->error.empty() ? text : text + ": " + said->error;
  } catch (const NodeStatusError& e) {
    return text + "; " + e.what();
  }
}

std::string failure_message(const Supervisor& supervisor, std::size_t failed, std::optional<std::size_t> witness) {
  std::string text = supervisor.describe_end(failed);
  if (witness && *witness != failed) {
    std::string own;
    try {
      if (const auto said = supervisor.status_of(failed)) own = said->error;
    } catch (const NodeStatusError&) {  // describe_end has said so
    }
    try {
      const auto seen = supervisor.status_of(*witness);
      if (seen && !seen->error.empty() && seen->error != own)
        text += "; " + supervisor.children().at(*witness).spec.role + ": " + seen->error;
    } catch (const NodeStatusError& e) {
      text += "; " + std::string(e.what());
    }
  }
  return text + " (its log: " + supervisor.children().at(failed).spec.log.string() + ")";
}

}  // namespace tdswitch::launch
