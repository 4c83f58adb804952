#include "runtime/stop_signal.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace tdswitch::runtime {

namespace detail {

// Process-wide, as signal dispositions are. Never destroyed, so a token outliving its StopSignal
// still reads a valid flag.
struct StopState {
  std::atomic<bool> installed{false};
  std::atomic<int> signal{0};
  std::atomic<int> pipe_write{-1};
  int pipe_read = -1;
  struct sigaction old_int {};
  struct sigaction old_term {};
  std::mutex mutex;  // callbacks, and the source while a StopSignal is installed
  std::vector<StopCallback*> callbacks;
  std::stop_source source;  // requested by the watcher, a fresh one per StopSignal

  void run_callbacks() {
    const std::lock_guard lock(mutex);
    source.request_stop();
    for (StopCallback* c : callbacks) run(*c);
  }
  static void run(StopCallback& c) {
    if (c.done_) return;
    c.done_ = true;
    c.on_stop_();
  }
};

}  // namespace detail

namespace {

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");

detail::StopState& state() {
  static auto* s = new detail::StopState;  // never destroyed: see StopState
  return *s;
}

constexpr char kSignalled = 'S';
constexpr char kQuit = 'Q';

extern "C" void on_stop_signal(int sig) {
  // Async-signal-safe only: lock-free atomics and write(2).
  const int saved_errno = errno;
  detail::StopState& s = state();
  s.signal.store(sig);
  if (const int fd = s.pipe_write.load(); fd >= 0) {
    const ssize_t w = ::write(fd, &kSignalled, 1);
    (void)w;  // a full pipe already holds a wake-up
  }
  errno = saved_errno;
}

void watch(int pipe_read) {
  // The handler may run on any other thread; this one only turns the pipe's bytes into callbacks.
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  (void)pthread_sigmask(SIG_BLOCK, &block, nullptr);
  for (;;) {
    char byte = 0;
    const ssize_t n = ::read(pipe_read, &byte, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || byte == kQuit) return;
    state().run_callbacks();
  }
}

}  // namespace

int StopToken::signal_number() const noexcept { return state_ == nullptr ? 0 : state_->signal.load(); }

std::stop_token StopToken::stop_token() const noexcept {
  if (state_ == nullptr) return {};
  const std::lock_guard lock(state_->mutex);
  return state_->source.get_token();
}

StopSignal::StopSignal() {
  detail::StopState& s = state();
  if (s.installed.exchange(true)) throw std::logic_error("StopSignal: one is installed already");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    s.installed = false;
    throw std::runtime_error("StopSignal: pipe2 failed");
  }
  (void)::fcntl(fds[1], F_SETFL, O_NONBLOCK);  // the handler must never block
  s.pipe_read = fds[0];
  s.signal = 0;
  {
    const std::lock_guard lock(s.mutex);
    s.source = std::stop_source();  // a stop requested of an earlier StopSignal does not carry over
  }
  s.pipe_write = fds[1];
  watcher_ = std::thread(watch, fds[0]);

  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  if (::sigaction(SIGINT, &sa, &s.old_int) != 0 || ::sigaction(SIGTERM, &sa, &s.old_term) != 0) {
    teardown();
    throw std::runtime_error("StopSignal: sigaction failed");
  }
}

StopSignal::~StopSignal() { teardown(); }

void StopSignal::teardown() noexcept {
  detail::StopState& s = state();
  (void)::sigaction(SIGINT, &s.old_int, nullptr);
  (void)::sigaction(SIGTERM, &s.old_term, nullptr);
  const int write_fd = s.pipe_write.exchange(-1);
  const ssize_t w = ::write(write_fd, &kQuit, 1);
  (void)w;
  if (watcher_.joinable()) watcher_.join();
  ::close(s.pipe_read);
  ::close(write_fd);
  s.pipe_read = -1;
  s.installed = false;
}

StopToken StopSignal::token() const noexcept { return StopToken(&state()); }

StopCallback::StopCallback(const StopToken& token, std::function<void()> on_stop)
    : state_(token.state_), on_stop_(std::move(on_stop)) {
  if (state_ == nullptr) return;  // a token that never stops
  const std::lock_guard lock(state_->mutex);
  state_->callbacks.push_back(this);
  if (state_->signal.load() != 0) detail::StopState::run(*this);
}

StopCallback::~StopCallback() {
  if (state_ == nullptr) return;
  const std::lock_guard lock(state_->mutex);
  std::erase(state_->callbacks, this);
}

}  // namespace tdswitch::runtime
