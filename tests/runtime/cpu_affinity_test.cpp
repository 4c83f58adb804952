#include "runtime/cpu_affinity.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <stdexcept>
#include <system_error>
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

// What --cpus auto decides by: both placements measured, the caller's affinity as before, and the
// echo process reaped (a hang here was the pipe's write end left open in the child).
TEST(CpuAffinity, ProbePlacementMeasuresBothPlacementsAndRestoresTheAffinity) {
  const auto before = allowed_cpus();
  const PlacementProbe p = probe_placement(before.back(), before, std::chrono::milliseconds(5), 2);
  EXPECT_GT(p.pinned_per_s, 0.0);
  EXPECT_GT(p.spread_per_s, 0.0);
  EXPECT_EQ(allowed_cpus(), before);
  EXPECT_THROW(probe_placement(CPU_SETSIZE - 1, before, std::chrono::milliseconds(5), 1), std::system_error);
  EXPECT_EQ(allowed_cpus(), before);
}

}  // namespace
}  // namespace tdswitch::runtime
