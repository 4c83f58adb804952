// runtime/stop_signal: installed once, a raised signal sets every token and runs the callbacks,
// and the handlers found at install come back when it goes.
#include "runtime/stop_signal.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>

namespace tdswitch::runtime {
namespace {

using namespace std::chrono_literals;

extern "C" void previous_handler(int) {}

// Whether `flag` becomes true within 10 s (the callbacks run on the watcher thread).
bool becomes_true(const std::atomic<bool>& flag) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!flag.load() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
  return flag.load();
}

TEST(StopSignal, InstallingASecondOneIsRefused) {
  StopSignal stop;
  EXPECT_THROW(StopSignal(), std::logic_error);
}

TEST(StopSignal, ARaisedSigtermSetsTheTokenAndItsCopies) {
  StopSignal stop;
  const StopToken token = stop.token();
  const StopToken copy = token;
  EXPECT_FALSE(token.stop_requested());
  ASSERT_EQ(::raise(SIGTERM), 0);
  EXPECT_TRUE(token.stop_requested());
  EXPECT_EQ(copy.signal_number(), SIGTERM);
}

// The floors that cannot include runtime/ take the request as a std::stop_token, which the watcher
// thread requests (so it is waited for, with a timeout).
TEST(StopSignal, ARaisedSigintRequestsTheStandardStopToken) {
  StopSignal stop;
  const std::stop_token token = stop.token().stop_token();
  EXPECT_TRUE(token.stop_possible());
  EXPECT_FALSE(token.stop_requested());
  ASSERT_EQ(::raise(SIGINT), 0);
  for (int i = 0; i < 5000 && !token.stop_requested(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(token.stop_requested());
}

TEST(StopSignal, ASigintRunsTheCallbackOnce) {
  StopSignal stop;
  std::atomic<int> calls{0};
  std::atomic<bool> called{false};
  StopCallback callback(stop.token(), [&] {
    ++calls;
    called = true;
  });
  ASSERT_EQ(::raise(SIGINT), 0);
  ASSERT_TRUE(becomes_true(called));
  EXPECT_EQ(calls.load(), 1);
}

TEST(StopSignal, ACallbackMadeAfterTheStopRunsAtOnce) {
  StopSignal stop;
  ASSERT_EQ(::raise(SIGTERM), 0);
  bool called = false;
  StopCallback callback(stop.token(), [&] { called = true; });
  EXPECT_TRUE(called);
}

TEST(StopSignal, ANewOneStartsWithoutAStop) {
  {
    StopSignal first;
    ASSERT_EQ(::raise(SIGTERM), 0);
  }
  StopSignal second;
  EXPECT_FALSE(second.token().stop_requested());
  EXPECT_FALSE(second.token().stop_token().stop_requested());
}

TEST(StopSignal, ThePreviousHandlersComeBackWhenItGoes) {
  struct sigaction mine {};
  mine.sa_handler = previous_handler;
  sigemptyset(&mine.sa_mask);
  struct sigaction old_int {}, old_term {};
  ASSERT_EQ(::sigaction(SIGINT, &mine, &old_int), 0);
  ASSERT_EQ(::sigaction(SIGTERM, &mine, &old_term), 0);
  {
    StopSignal stop;
    struct sigaction during {};
    ASSERT_EQ(::sigaction(SIGTERM, nullptr, &during), 0);
    EXPECT_NE(during.sa_handler, previous_handler);
  }
  struct sigaction after_int {}, after_term {};
  ASSERT_EQ(::sigaction(SIGINT, nullptr, &after_int), 0);
  ASSERT_EQ(::sigaction(SIGTERM, nullptr, &after_term), 0);
  EXPECT_EQ(after_int.sa_handler, previous_handler);
  EXPECT_EQ(after_term.sa_handler, previous_handler);
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
}

TEST(StopToken, ADefaultOneNeverStopsAndRunsNoCallback) {
  StopSignal stop;
  const StopToken never;
  bool called = false;
  StopCallback callback(never, [&] { called = true; });
  ASSERT_EQ(::raise(SIGTERM), 0);
  EXPECT_FALSE(never.stop_requested());
  EXPECT_FALSE(never.stop_token().stop_possible());
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace tdswitch::runtime
