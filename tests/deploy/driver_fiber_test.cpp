// DriverFiber without DDS: the body runs in order between the resumes, on whichever thread resumed
// it, hands control back with the reason it suspended, and what it throws is kept for the caller.
#include "deploy/driver_fiber.hpp"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace tdswitch::deploy {
namespace {

using Request = DriverFiber::Request;

long thread_id() { return ::syscall(SYS_gettid); }  // a system call: nothing thread-local kept

TEST(DriverFiber, RunsTheBodyInOrderAndHandsBackEachSuspensionsReason) {
  std::vector<std::string> log;
  DriverFiber* self = nullptr;
  DriverFiber fiber([&] {
    log.push_back("step 0");
    self->suspend(Request::kCommands);
    log.push_back("step 1");
    self->suspend(Request::kMain);
    log.push_back("end");
  });
  self = &fiber;
  EXPECT_TRUE(log.empty()) << "the body ran before the first resume";

  EXPECT_EQ(fiber.resume(), Request::kCommands);
  log.push_back("caller");
  EXPECT_EQ(fiber.resume(), Request::kMain);
  log.push_back("caller");
  EXPECT_EQ(fiber.resume(), Request::kDone);
  EXPECT_EQ(log, (std::vector<std::string>{"step 0", "caller", "step 1", "caller", "end"}));
  EXPECT_EQ(fiber.error(), nullptr);
}

// As on the plant: the plant's thread starts the driver, the receive thread resumes it for the
// next step, and the plant's thread takes it back.
TEST(DriverFiber, EachPartRunsOnTheThreadThatResumedIt) {
  std::vector<long> ran_on;
  DriverFiber* self = nullptr;
  DriverFiber fiber([&] {
    for (int part = 0; part < 3; ++part) {
      ran_on.push_back(thread_id());
      self->suspend(Request::kCommands);
    }
  });
  self = &fiber;
  const long plant_thread = thread_id();
  long receive_thread = 0;

  ASSERT_EQ(fiber.resume(), Request::kCommands);
  std::thread other([&] {
    receive_thread = thread_id();
    EXPECT_EQ(fiber.resume(), Request::kCommands);
  });
  other.join();
  ASSERT_EQ(fiber.resume(), Request::kCommands);
  EXPECT_EQ(fiber.resume(), Request::kDone);

  ASSERT_EQ(ran_on.size(), 3u);
  EXPECT_EQ(ran_on[0], plant_thread);
  EXPECT_EQ(ran_on[1], receive_thread);
  EXPECT_NE(receive_thread, plant_thread);
  EXPECT_EQ(ran_on[2], plant_thread);
}

struct GameError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TEST(DriverFiber, WhatTheBodyThrowsEndsItAndIsKeptAsTheSameError) {
  DriverFiber* self = nullptr;
  bool after_throw = false;
  DriverFiber fiber([&] {
    self->suspend(Request::kCommands);
    throw GameError("the game failed at step 3");
  });
  self = &fiber;
  ASSERT_EQ(fiber.resume(), Request::kCommands);
  EXPECT_EQ(fiber.error(), nullptr) << "an error before the body threw";
  EXPECT_EQ(fiber.resume(), Request::kDone);
  EXPECT_FALSE(after_throw);
  ASSERT_NE(fiber.error(), nullptr);
  try {
    std::rethrow_exception(fiber.error());
  } catch (const GameError& e) {  // its own type, not a copy into a base
    EXPECT_STREQ(e.what(), "the game failed at step 3");
  } catch (...) {
    ADD_FAILURE() << "the error changed type";
  }
  EXPECT_THROW(fiber.resume(), std::logic_error);  // an ended fiber cannot be resumed
}

TEST(DriverFiber, AResumeAfterTheEndIsRefused) {
  DriverFiber fiber([] {});
  EXPECT_EQ(fiber.resume(), Request::kDone);
  EXPECT_THROW(fiber.resume(), std::logic_error);
}

// A run that stops mid-episode destroys the suspended fiber: its stack unwinds, so what the driver
// holds there (files, buffers) is released.
TEST(DriverFiber, DestroyingASuspendedFiberUnwindsItsStack) {
  struct Flag {
    bool* released;
    ~Flag() { *released = true; }
  };
  bool released = false;
  bool resumed_past = false;
  {
    DriverFiber* self = nullptr;
    DriverFiber fiber([&] {
      Flag held{&released};
      self->suspend(Request::kCommands);
      resumed_past = true;
    });
    self = &fiber;
    ASSERT_EQ(fiber.resume(), Request::kCommands);
    EXPECT_FALSE(released);
  }
  EXPECT_TRUE(released);
  EXPECT_FALSE(resumed_past);
}

// The driver writes files, checkpoints and JSON from the fiber: it needs a thread's stack, not a
// coroutine's few kilobytes.
TEST(DriverFiber, TheBodyHasMegabytesOfStack) {
  std::size_t touched = 0;
  DriverFiber fiber([&] {
    constexpr std::size_t kBytes = 4u << 20;
    volatile char buffer[kBytes];
    std::memset(const_cast<char*>(buffer), 1, kBytes);
    for (std::size_t i = 0; i < kBytes; i += 4096) touched += static_cast<std::size_t>(buffer[i]);
  });
  EXPECT_EQ(fiber.resume(), Request::kDone);
  EXPECT_EQ(touched, (4u << 20) / 4096);
}

}  // namespace
}  // namespace tdswitch::deploy
