// The fixed-rate loop: the average period over 2 s, an overrun skips (and counts) the periods it
// overran instead of catching up in a burst, statistics are ordered, stop/validation/timer slack.
// The average period is judged against the machine in the same run (issue 23): cyclictest runs on
// the loop's CPU at its period meanwhile, and its worst wake-up widens the tolerance by what one such
// wake-up at the first or last tick can shift an average over the run.
#include "runtime/fixed_rate_loop.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace tdswitch::runtime {
namespace {

using namespace std::chrono_literals;

// cyclictest on `cpu` at `period` from construction to stop(); this process pinned there too.
class MachineBaseline {
 public:
  MachineBaseline(int cpu, std::chrono::milliseconds period) : started_(std::chrono::steady_clock::now()) {
    sched_getaffinity(0, sizeof before_, &before_);
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    sched_setaffinity(0, sizeof one, &one);
    char dir[] = "/tmp/tdswitch-cyclictest.XXXXXX";
    if (mkdtemp(dir) == nullptr) return;
    dir_ = dir;
    const std::string json = "--json=" + dir_ + "/c.json", a = std::to_string(cpu),
                      i = std::to_string(period.count() * 1000);
    pid_ = fork();
    if (pid_ == 0) {
      setsid();
      const int out = open("/dev/null", O_WRONLY);
      dup2(out, 1);
      dup2(out, 2);
      execlp("cyclictest", "cyclictest", "-q", "--default-system", "-a", a.c_str(), "-i", i.c_str(), "-D", "60",
             json.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));  // its first wake-ups before the loop's
  }
  ~MachineBaseline() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
    sched_setaffinity(0, sizeof before_, &before_);
  }
  // Its worst wake-up latency in ns, or -1 when cyclictest is missing or failed.
  std::int64_t stop_max_ns() {
    if (pid_ <= 0) return -1;
    // cyclictest takes SIGINT (and writes its JSON) only once set up: give it 3 s.
    std::this_thread::sleep_until(started_ + std::chrono::milliseconds(3500));
    kill(pid_, SIGINT);
    int status = 0;
    for (int i = 0; i < 100 && waitpid(pid_, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (kill(pid_, 0) == 0) return -1;  // the destructor kills it
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
    std::ifstream in(dir_ + "/c.json");
    std::stringstream text;
    text << in.rdbuf();
    std::smatch m;
    const std::string t = text.str();
    if (!std::regex_search(t, m, std::regex("\"max\": *([0-9]+)"))) return -1;
    return std::stoll(m[1]) * 1000;
  }

 private:
  std::chrono::steady_clock::time_point started_;
  cpu_set_t before_;
  std::string dir_;
  pid_t pid_ = -1;
};

void print(const char* name, const LoopPercentiles& p) {
  std::printf("  %-9s min %8.3f  median %8.3f  p99 %8.3f  max %8.3f  mean %8.3f ms\n", name, p.min_ns / 1e6,
              p.median_ns / 1e6, p.p99_ns / 1e6, p.max_ns / 1e6, p.mean_ns / 1e6);
}

void print(const LoopStatistics& s) {
  std::printf("  iterations %llu, missed periods %llu, nominal %.3f ms\n",
              static_cast<unsigned long long>(s.iterations), static_cast<unsigned long long>(s.missed_periods),
              s.nominal_period.count() / 1e6);
  print("period", s.period);
  print("lateness", s.lateness);
  print("exec", s.exec);
}

void expect_ordered(const LoopPercentiles& p, const char* what) {
  EXPECT_LE(p.min_ns, p.median_ns) << what;
  EXPECT_LE(p.median_ns, p.p99_ns) << what;
  EXPECT_LE(p.p99_ns, p.max_ns) << what;
  EXPECT_LE(static_cast<double>(p.min_ns), p.mean_ns) << what;
  EXPECT_LE(p.mean_ns, static_cast<double>(p.max_ns)) << what;
}

// Runs a loop of `period` for 2 s; checks the average period (first to last wake-up) and the
// statistics' mean within `tolerance`, as ros2_control's loop tests do, plus the machine's share:
// cyclictest's worst wake-up in the same 2 s, on the same CPU at the same period, over the
// iterations (a wake-up that late at the first or last tick moves the average by that much).
void expect_average_period(std::chrono::milliseconds period, double tolerance_ms) {
  const int iterations = static_cast<int>(2000 / period.count()) + 1;
  cpu_set_t allowed;
  sched_getaffinity(0, sizeof allowed, &allowed);
  int cpu = 0;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed)) cpu = c;  // the last, as a real-time launch
  MachineBaseline machine(cpu, period);
  std::vector<std::int64_t> wakeups;
  wakeups.reserve(static_cast<std::size_t>(iterations));
  FixedRateLoop loop;
  const LoopStatistics s = loop.run(period, [&](const Tick& t) {
    wakeups.push_back(t.wakeup_ns);
    EXPECT_GE(t.wakeup_ns, t.deadline_ns);
    return wakeups.size() == static_cast<std::size_t>(iterations) ? LoopControl::kStop : LoopControl::kContinue;
  });
  const double nominal_ms = static_cast<double>(period.count());
  const std::int64_t machine_max_ns = machine.stop_max_ns();
  ASSERT_GE(machine_max_ns, 0) << "cyclictest did not run (apt-get install rt-tests)";
  tolerance_ms += machine_max_ns / 1e6 / (iterations - 1);
  std::printf("%.0f ms loop, 2 s; cyclictest alongside (same CPU, same period): worst wake-up %.3f ms, tolerance %.4f ms\n",
              nominal_ms, machine_max_ns / 1e6, tolerance_ms);
  print(s);
  ASSERT_EQ(s.iterations, static_cast<std::uint64_t>(iterations));
  const double average_ms = (wakeups.back() - wakeups.front()) / 1e6 / (iterations - 1);
  std::printf("  average period %.4f ms\n", average_ms);
  EXPECT_NEAR(average_ms, nominal_ms, tolerance_ms);
  EXPECT_NEAR(s.period.mean_ns / 1e6, nominal_ms, tolerance_ms);
  EXPECT_NEAR(s.period.median_ns / 1e6, nominal_ms, 10 * tolerance_ms);
  EXPECT_GE(s.lateness.min_ns, 0);
  expect_ordered(s.period, "period");
  expect_ordered(s.lateness, "lateness");
  expect_ordered(s.exec, "exec");
}

TEST(FixedRateLoop, AveragePeriodOfA10msLoopOver2sIsWithin100us) { expect_average_period(10ms, 0.1); }

TEST(FixedRateLoop, AveragePeriodOfA100msLoopOver2sIsWithin1ms) { expect_average_period(100ms, 1.0); }

TEST(FixedRateLoop, A25msOverrunOfA10msLoopSkipsTwoPeriodsWithoutABurst) {
  constexpr std::uint64_t kOverrunAt = 10;
  constexpr std::int64_t kPeriod = 10'000'000;
  std::vector<Tick> ticks;
  ticks.reserve(40);
  FixedRateLoop loop;
  const LoopStatistics s = loop.run(std::chrono::nanoseconds(kPeriod), [&](const Tick& t) {
    ticks.push_back(t);
    if (t.index == kOverrunAt) {
      // Return 25 ms after this tick's deadline: the deadlines at +10 and +20 ms pass.
      const std::int64_t until = t.deadline_ns + 25'000'000;
      const timespec ts{static_cast<time_t>(until / 1'000'000'000), static_cast<long>(until % 1'000'000'000)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
      }
    }
    return ticks.size() == 30 ? LoopControl::kStop : LoopControl::kContinue;
  });
  std::printf("10 ms loop with a 25 ms overrun at tick %llu:\n", static_cast<unsigned long long>(kOverrunAt));
  print(s);
  ASSERT_EQ(ticks.size(), 30u);
  const Tick& over = ticks[kOverrunAt];
  const Tick& next = ticks[kOverrunAt + 1];
  EXPECT_EQ(next.missed_before, 2u);
  EXPECT_EQ(next.deadline_ns - over.deadline_ns, 3 * kPeriod);  // the next deadline still ahead
  EXPECT_EQ(s.missed_periods, 2u);
  // No catching up: the wake-up after the overrun comes at its deadline (about 5 ms after the
  // callback returned), and the ones after it a period apart, never a burst of short periods.
  EXPECT_GE(next.wakeup_ns - over.wakeup_ns, 25'000'000);
  for (std::size_t i = kOverrunAt + 2; i < ticks.size(); ++i) {
    const std::int64_t period = ticks[i].wakeup_ns - ticks[i - 1].wakeup_ns;
    EXPECT_GE(period, kPeriod / 4) << "tick " << i;
    EXPECT_EQ(ticks[i].deadline_ns - ticks[i - 1].deadline_ns, kPeriod) << "tick " << i;
  }
  for (std::size_t i = 0; i < ticks.size(); ++i) EXPECT_EQ(ticks[i].index, i);
}

TEST(FixedRateLoop, StatisticsAreOrderedAlsoOverAWindowSmallerThanTheRun) {
  FixedRateLoop loop(16);
  int n = 0;
  const LoopStatistics s = loop.run(2ms, [&](const Tick&) {
    // Work of varying length: 0-400 us.
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds((n % 5) * 100);
    while (std::chrono::steady_clock::now() < until) {
    }
    return ++n == 100 ? LoopControl::kStop : LoopControl::kContinue;
  });
  EXPECT_EQ(s.iterations, 100u);
  expect_ordered(s.period, "period");
  expect_ordered(s.lateness, "lateness");
  expect_ordered(s.exec, "exec");
  EXPECT_GE(s.exec.max_ns, 400'000);
  EXPECT_GE(s.exec.p99_ns, 300'000);  // the last 16 include 400 us iterations
  const LoopStatistics again = loop.stats();  // the same after the run
  EXPECT_EQ(again.iterations, s.iterations);
  EXPECT_EQ(again.exec.median_ns, s.exec.median_ns);
}

TEST(FixedRateLoop, StatsFromInsideTheCallback) {
  FixedRateLoop loop;
  std::uint64_t seen = 0;
  loop.run(1ms, [&](const Tick& t) {
    const LoopStatistics s = loop.stats();
    EXPECT_EQ(s.iterations, t.index);
    seen = s.iterations;
    return t.index == 20 ? LoopControl::kStop : LoopControl::kContinue;
  });
  EXPECT_EQ(seen, 20u);
}

TEST(FixedRateLoop, StopFromAnotherThreadEndsAVoidCallbackLoop) {
  FixedRateLoop loop;
  int calls = 0;
  std::thread stopper([&] {
    std::this_thread::sleep_for(100ms);
    loop.stop();
  });
  const LoopStatistics s = loop.run(5ms, [&](const Tick&) { ++calls; });
  stopper.join();
  EXPECT_GE(calls, 5);
  EXPECT_EQ(s.iterations, static_cast<std::uint64_t>(calls));
}

TEST(FixedRateLoop, RefusesABadPeriodAndReentry) {
  FixedRateLoop loop;
  EXPECT_THROW(loop.run(0ns, [](const Tick&) { return LoopControl::kStop; }), std::invalid_argument);
  EXPECT_THROW(loop.run(-1ms, [](const Tick&) { return LoopControl::kStop; }), std::invalid_argument);
  bool threw = false;
  loop.run(1ms, [&](const Tick&) {
    try {
      loop.run(1ms, [](const Tick&) { return LoopControl::kStop; });
    } catch (const std::logic_error&) {
      threw = true;
    }
    return LoopControl::kStop;
  });
  EXPECT_TRUE(threw);
}

TEST(FixedRateLoop, TimerSlackIsOneNanosecondWhileRunningAndRestoredAfter) {
  const int before = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  int during = 0;
  FixedRateLoop loop;
  loop.run(1ms, [&](const Tick&) {
    during = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
    return LoopControl::kStop;
  });
  EXPECT_EQ(during, 1);
  EXPECT_EQ(prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0), before);
}

}  // namespace
}  // namespace tdswitch::runtime
