// The fixed-rate loop: the average period over 2 s, its wake-up lateness, an overrun skips (and
// counts) the periods it overran instead of catching up in a burst, statistics are ordered,
// stop/validation/timer slack. Both are judged against the machine in the same run (issue 23):
// cyclictest runs on the loop's CPU at its period meanwhile. Its worst wake-up widens the average's
// tolerance by what one such wake-up at the first or last tick can shift an average over the run.
// The average alone cannot see a loop that always wakes late (absolute deadlines keep the period),
// so the loop's lateness is bounded by cyclictest's wake-up latency, which measures the same thing
// (an absolute clock_nanosleep on the same CPU): see kLatenessMedianOverMachineUs.
#include "runtime/fixed_rate_loop.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
             "-h", "100000", json.c_str(), static_cast<char*>(nullptr));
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
  // Its wake-up latencies (ns): max_ns -1 when cyclictest is missing or failed.
  struct Latency {
    std::int64_t median_ns = -1, p99_ns = -1, max_ns = -1;
  };
  Latency stop() {
    Latency l;
    if (pid_ <= 0) return l;
    // cyclictest takes SIGINT (and writes its JSON) only once set up: give it 3 s.
    std::this_thread::sleep_until(started_ + std::chrono::milliseconds(3500));
    kill(pid_, SIGINT);
    int status = 0;
    for (int i = 0; i < 100 && waitpid(pid_, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (kill(pid_, 0) == 0) return l;  // the destructor kills it
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return l;
    std::ifstream in(dir_ + "/c.json");
    const nlohmann::json thread = nlohmann::json::parse(in, nullptr, false)["thread"]["0"];
    if (!thread.is_object() || !thread.contains("histogram")) return l;
    // The histogram (1 us buckets up to -h) by latency; wake-ups beyond it count as the max.
    std::vector<std::pair<std::int64_t, std::int64_t>> buckets;
    std::int64_t listed = 0;
    for (const auto& [us, n] : thread["histogram"].items()) {
      buckets.emplace_back(std::stoll(us), n.get<std::int64_t>());
      listed += n.get<std::int64_t>();
    }
    std::sort(buckets.begin(), buckets.end());
    const std::int64_t cycles = std::max(thread["cycles"].get<std::int64_t>(), listed);
    if (cycles == 0) return l;
    l.max_ns = thread["max"].get<std::int64_t>() * 1000;
    const auto percentile = [&](double q) {  // nearest rank, as the loop's statistics
      const auto rank = static_cast<std::int64_t>(std::ceil(q * static_cast<double>(cycles)));
      std::int64_t seen = 0;
      for (const auto& [us, n] : buckets)
        if ((seen += n) >= rank) return us * 1000;
      return l.max_ns;
    };
    l.median_ns = percentile(0.5);
    l.p99_ns = percentile(0.99);
    return l;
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

// The loop's wake-up lateness against cyclictest's wake-up latency in the same 2 s (same CPU, same
// period, both an absolute clock_nanosleep, both SCHED_OTHER). Measured on the shared 2-vCPU VM
// (24 Dec, six other helpers compiling; 6 runs): the loop's lateness median 42-67 us against
// cyclictest's 87-94 us (the loop's 1 ns timer slack wakes it earlier); its p99 0.9-110 ms against
// cyclictest's p99 1.8-78 ms and max 3.3-155 ms (the machine stalled for up to 155 ms). So the
// median may exceed cyclictest's by 250 us: far above that noise, and a loop that wakes a steady
// 0.5 ms late fails (measured: median 540-560 us). The p99 of 200 (or 20) wake-ups is the 2nd
// worst (or the worst) and follows the machine's stalls, which cyclictest sees once and the loop
// maybe twice: it may reach 2 x cyclictest's p99 or cyclictest's worst wake-up, whichever is
// larger, plus 2 ms; beyond that the loop's own tail is wrong.
constexpr double kLatenessMedianOverMachineUs = 250;
constexpr double kLatenessP99OverMachineUs = 2000;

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
  const MachineBaseline::Latency machine_latency = machine.stop();
  const std::int64_t machine_max_ns = machine_latency.max_ns;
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
  const double median_bound_us = machine_latency.median_ns / 1e3 + kLatenessMedianOverMachineUs;
  const double p99_bound_us =
      std::max(2 * machine_latency.p99_ns, machine_latency.max_ns) / 1e3 + kLatenessP99OverMachineUs;
  std::printf("  lateness median %.0f us (cyclictest %.0f us, bound %.0f), p99 %.0f us (cyclictest %.0f us, bound %.0f)\n",
              s.lateness.median_ns / 1e3, machine_latency.median_ns / 1e3, median_bound_us, s.lateness.p99_ns / 1e3,
              machine_latency.p99_ns / 1e3, p99_bound_us);
  EXPECT_LE(s.lateness.median_ns / 1e3, median_bound_us) << "the loop wakes later than the machine explains";
  EXPECT_LE(s.lateness.p99_ns / 1e3, p99_bound_us) << "the loop's late tail is beyond the machine's";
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
