#pragma once
// The plant's episode driver as a fiber (a stack of its own), so that in lockstep each step can be
// played on Cyclone's receive thread, inside the listener that took the step's last command, instead
// of waking the plant's own thread for it (one thread hand-off less per exchange: docs/architecture.md,
// "Plant delivery").
//
// The fiber belongs to one thread at a time. The thread that resumes it runs it until it suspends,
// then gets it back with the reason (Request). The driver itself does not know: its ports suspend it
// (DdsAgentPort::exchange waits for commands this way, and everything that blocks on a waitset first
// asks to be back on the plant's thread).
//
// The driver must not keep thread-local state across an exchange: a compiler may keep the address
// of a thread-local (errno, for one) in a register across the call, and the fiber may come back on
// another thread. The game step and the ports keep none.
#include <exception>
#include <functional>

#include <boost/context/fiber.hpp>

namespace tdswitch::deploy {

class DriverFiber final {
 public:
  enum class Request {
    kCommands,  // published a step's observations: resume when its commands are in
    kMain,      // about to block on a waitset: resume on the plant's thread
    kDone,      // the body returned or threw (error())
  };

  explicit DriverFiber(std::function<void()> body);
  DriverFiber(const DriverFiber&) = delete;
  DriverFiber& operator=(const DriverFiber&) = delete;

  // From the thread that owns it: runs the fiber until it suspends or ends; returns why.
  Request resume();
  // From inside the fiber: hands it back to the thread that resumed it.
  void suspend(Request why);

  std::exception_ptr error() const noexcept { return error_; }

 private:
  std::function<void()> body_;
  boost::context::fiber fiber_;   // the suspended fiber (empty while it runs, and once it ended)
  boost::context::fiber caller_;  // inside the fiber: the resumer's continuation
  Request request_ = Request::kDone;
  std::exception_ptr error_;
};

}  // namespace tdswitch::deploy
