// Fuzz target plant_checks (docs/fuzzing.md): the plant's checks of the AgentCommand,
// EpisodeReport and SwitchDecision samples it takes (deploy/plant_checks), without DDS: any run id
// (or none), episode, step and values.
//
// Input: the expected run, episode, step and "taken"; then one sample per round of any kind, its
// run the expected one, a near miss, any string or null; its episode and step near the expected
// ones or any int; its values raw bits (NaN, infinities) or ordinary numbers.
// Invariants: a sample is taken only when it is of the run, the position and the first of it, with
// values that pass the documented checks; otherwise the first failing check in the order run,
// position (future if ahead, stale if behind), duplicate, values names it; count() adds exactly one
// to that reason's counter.
#include "fuzz/FuzzedDataProvider.h"  // a copy of LLVM 14's, so that g++ builds the replays

#include <cmath>
#include <cstdint>
#include <string>

#include "deploy/plant_checks.hpp"
#include "fuzz/fuzz_check.hpp"
#include "fuzz/fuzz_values.hpp"

namespace {

using namespace tdswitch::deploy;

double draw_double(FuzzedDataProvider& in) { return tdswitch::fuzz::draw_double(in, -1.5, 1.5); }

int near(FuzzedDataProvider& in, int expected) {
  if (in.ConsumeBool()) return in.ConsumeIntegral<int>();
  const long long v = static_cast<long long>(expected) + in.ConsumeIntegralInRange(-2, 2);
  return v < INT32_MIN || v > INT32_MAX ? expected : static_cast<int>(v);
}

// The counter of a drop's reason (0 for kTake).
std::uint64_t counter(const DropCounters& d, Verdict v) {
  switch (v) {
    case Verdict::kWrongRun: return d.wrong_run;
    case Verdict::kStale: return d.stale;
    case Verdict::kFuture: return d.future;
    case Verdict::kDuplicate: return d.duplicate;
    case Verdict::kInvalid: return d.invalid;
    case Verdict::kTake: break;
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const std::string run = in.ConsumeRandomLengthString(24);
  const int episode = in.ConsumeIntegral<int>(), step = in.ConsumeIntegral<int>();
  const bool taken = in.ConsumeBool();
  const Expected e{run, episode, step, taken};
  DropCounters drops;

  while (in.remaining_bytes() > 0) {
    std::string other;
    const char* sample_run = nullptr;
    switch (in.ConsumeIntegralInRange(0, 3)) {
      case 0: sample_run = run.c_str(); break;
      case 1: other = run + "x"; sample_run = other.c_str(); break;
      case 2: other = in.ConsumeRandomLengthString(24); sample_run = other.c_str(); break;
      default: break;  // none
    }
    const bool run_ok = sample_run != nullptr && run == sample_run;
    const int kind = in.ConsumeIntegralInRange(0, 2);
    const int sample_episode = near(in, episode);
    const int sample_step = kind == 0 ? near(in, step) : step;  // reports and decisions have no step
    const bool at = sample_episode == episode && sample_step == step;
    const bool ahead = sample_episode > episode || (sample_episode == episode && sample_step > step);

    Verdict v;
    bool values_ok;
    if (kind == 0) {
      const double action = draw_double(in), lo = draw_double(in), hi = draw_double(in);
      v = check_command(e, sample_run, sample_episode, sample_step, action, lo, hi);
      values_ok = std::isfinite(action) && action >= lo && action <= hi;
    } else if (kind == 1) {
      const double mean = draw_double(in), std_dev = draw_double(in);
      const auto count_td = in.ConsumeBool() ? in.ConsumeIntegral<std::int64_t>() : in.ConsumeIntegralInRange<std::int64_t>(-1, 300);
      const auto steps = in.ConsumeBool() ? in.ConsumeIntegral<std::int64_t>() : in.ConsumeIntegralInRange<std::int64_t>(0, 300);
      const int last_step = in.ConsumeIntegralInRange(0, 300);
      v = check_report(e, sample_run, sample_episode, mean, std_dev, count_td, steps, last_step);
      values_ok = std::isfinite(mean) && std::isfinite(std_dev) && std_dev >= 0.0 && count_td >= 0 &&
                  count_td <= last_step && steps == last_step;
    } else {
      const double output = draw_double(in), reward = draw_double(in);
      v = check_decision(e, sample_run, sample_episode, output, reward);
      values_ok = std::isfinite(output) && std::isfinite(reward);
    }

    const Verdict want = !run_ok   ? Verdict::kWrongRun
                         : !at     ? (ahead ? Verdict::kFuture : Verdict::kStale)
                         : taken   ? Verdict::kDuplicate
                         : !values_ok ? Verdict::kInvalid
                                      : Verdict::kTake;
    TDSWITCH_FUZZ_CHECK(v == want, "kind " + std::to_string(kind) + ": verdict " + std::to_string(static_cast<int>(v)) +
                                       ", expected " + std::to_string(static_cast<int>(want)));
    const DropCounters before = drops;
    const bool take = count(drops, v);
    TDSWITCH_FUZZ_CHECK(take == (v == Verdict::kTake), "count() says take only for kTake");
    TDSWITCH_FUZZ_CHECK(drops.total() == before.total() + (take ? 0 : 1), "one counter per drop");
    TDSWITCH_FUZZ_CHECK(take || counter(drops, v) == counter(before, v) + 1, "the drop counted under its reason");
  }
  return 0;
}
