#pragma once
// SIGINT and SIGTERM as the process's one stop request. A main installs a StopSignal once (as
// rclcpp::init does) and hands its StopToken down to whatever must stop. DDS-free: `tdswitch`,
// which links no DDS, uses it too; runtime::ShutdownOnSignal turns it into the DDS waitsets'
// shutdown guards.
//
// The handler is async-signal-safe: it stores the signal's number in a lock-free atomic and writes
// a byte to a pipe. A watcher thread reads the pipe and runs the StopCallbacks, which may take
// locks (dds_* calls do; a signal handler must not). The handlers are one-shot (SA_RESETHAND): a
// second Ctrl-C ends a process that does not stop.
#include <functional>
#include <stop_token>
#include <thread>

namespace tdswitch::runtime {

namespace detail {
struct StopState;
}

// A cheap, copyable view of the stop request. A default-constructed token never stops (a node
// built by a test, or by a tool that handles no signals). The floors below runtime/ (assembly/,
// experiments/, studies/) may not include this header: they take the same request as a
// std::stop_token (stop_token()), which the watcher thread requests before the callbacks run.
class StopToken {
 public:
  StopToken() = default;
  bool stop_requested() const noexcept { return signal_number() != 0; }
  int signal_number() const noexcept;  // the signal received, 0 while none
  // The request as the standard type; never stops for a default token.
  std::stop_token stop_token() const noexcept;

 private:
  friend class StopSignal;
  friend class StopCallback;
  explicit StopToken(detail::StopState* state) : state_(state) {}
  detail::StopState* state_ = nullptr;
};

// Installs the SIGINT and SIGTERM handlers and starts the watcher; at most one at a time in a
// process (std::logic_error otherwise). The destructor restores the handlers found at install.
class StopSignal final {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  StopToken token() const noexcept;

 private:
  void teardown() noexcept;
  std::thread watcher_;
};

// Runs `on_stop` once when the stop is requested: on the watcher thread, or in this constructor
// when it was requested already. After the destructor it never runs. `on_stop` must not make or
// destroy a StopCallback.
class StopCallback final {
 public:
  StopCallback(const StopToken& token, std::function<void()> on_stop);
  ~StopCallback();
  StopCallback(const StopCallback&) = delete;
  StopCallback& operator=(const StopCallback&) = delete;

 private:
  friend struct detail::StopState;
  detail::StopState* state_;
  std::function<void()> on_stop_;
  bool done_ = false;  // under the state's mutex
};

}  // namespace tdswitch::runtime
