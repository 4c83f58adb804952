#pragma once
// Shared by the node tests (controller_node_test, switch_node_test, plant_node_test): a node's
// configure() or run() on a thread of its own, waited for with a timeout, and the take of a reader
// until something arrived. The fake peers themselves are in each test, written with the runtime's
// DDS classes.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <optional>
#include <string>

#include "runtime/dds.hpp"
#include "runtime/stop_signal.hpp"

namespace tdswitch::deploy::testing {

// The stop token the tests' node options carry: one that never stops, unless a test installs the
// process's stop signal as a main does (InstalledStop), for the nodes it makes while it lives.
inline runtime::StopToken g_test_stop;
struct InstalledStop {
  runtime::StopSignal signal;
  InstalledStop() { g_test_stop = signal.token(); }
  ~InstalledStop() { g_test_stop = {}; }
};

// What a node call returned, or the message of what it threw.
template <class Result>
struct Outcome {
  std::optional<Result> result;
  std::string error;  // "" unless it threw
};

// Runs `call` on its own thread. get() waits at most `timeout` for it; a call still running then
// fails the test (and is waited for by the future's destructor: the node's own timeouts end it).
template <class Result>
class Background {
 public:
  explicit Background(std::function<Result()> call)
      : future_(std::async(std::launch::async, [call = std::move(call)] {
          Outcome<Result> o;
          try {
            o.result = call();
          } catch (const std::exception& e) {
            o.error = e.what();
          }
          return o;
        })) {}
  Outcome<Result> get(std::chrono::nanoseconds timeout) {
    if (future_.wait_for(timeout) != std::future_status::ready) {
      ADD_FAILURE() << "the node call did not return within the timeout";
      return {std::nullopt, "(still running)"};
    }
    return future_.get();
  }

 private:
  std::future<Outcome<Result>> future_;
};

// Takes what `reader` holds, waiting on `waitset` (the reader attached) until at least one sample
// was taken or `timeout` passed; returns the number taken.
template <class T, class OnSample>
std::size_t take_within(runtime::Reader<T>& reader, runtime::WaitSet& waitset, std::chrono::nanoseconds timeout,
                        OnSample&& on_sample) {
  std::size_t taken = 0;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (taken == 0 && std::chrono::steady_clock::now() < end) {
    waitset.wait(std::chrono::milliseconds(50));
    taken += reader.take_each([&](const T& s, const dds_sample_info_t&) { on_sample(s); });
  }
  return taken;
}

}  // namespace tdswitch::deploy::testing
