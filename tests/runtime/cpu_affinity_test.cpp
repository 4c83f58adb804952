#include "runtime/cpu_affinity.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <stdexcept>
#include <atomic>
#include <chrono>
#include <thread>

namespace tdswitch::runtime {
namespace {

TEST(CpuList, ParsesSinglesRangesAndRepeats) {
  EXPECT_EQ(parse_cpu_list("1"), (std::vector<int>{1}));
  EXPECT_EQ(parse_cpu_list("3,0-1"), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(parse_cpu_list("2-4,3"), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(format_cpu_list({0, 2, 3}), "0,2,3");
}

TEST(CpuList, RefusesWhatIsNotAList) {
  for (const char* bad : {"", "a", "1,", ",1", "1-", "3-1", "-1", "1.5", "99999"}) {
    try {
      parse_cpu_list(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--cpus"), std::string::npos) << e.what();
    }
  }
}

TEST(CpuAffinity, PinningNarrowsWhatThisAndLaterThreadsMayUse) {
  const auto before = allowed_cpus();
  ASSERT_FALSE(before.empty());
  std::thread([&] {  // a thread of its own, so the test process keeps its affinity
    pin_process_to({before.back()});
    EXPECT_EQ(allowed_cpus(), (std::vector<int>{before.back()}));
    std::vector<int> inherited;
    std::thread([&] { inherited = allowed_cpus(); }).join();
    EXPECT_EQ(inherited, (std::vector<int>{before.back()}));
    EXPECT_THROW(pin_process_to({}), std::runtime_error);
  }).join();
  EXPECT_EQ(allowed_cpus(), before);
}

// What --cpus auto moves the running nodes with: every thread of the process, the calling one too.
TEST(CpuAffinity, PinThreadsOfMovesEveryThreadOfAProcess) {
  const auto before = allowed_cpus();
  std::vector<int> other;
  std::thread idle;
  std::atomic<bool> stop{false};
  idle = std::thread([&] {
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    other = allowed_cpus();
  });
  ASSERT_TRUE(pin_threads_of(getpid(), {before.back()}));
  EXPECT_EQ(allowed_cpus(), (std::vector<int>{before.back()}));
  stop = true;
  idle.join();
  EXPECT_EQ(other, (std::vector<int>{before.back()}));
  ASSERT_TRUE(pin_threads_of(getpid(), before));
  EXPECT_EQ(allowed_cpus(), before);
  EXPECT_FALSE(pin_threads_of(-1, before));
}

}  // namespace
}  // namespace tdswitch::runtime
