// Fuzz target report_aggregator (docs/fuzzing.md): what a deployed switch does with the
// EpisodeReport samples it takes (deploy/report_aggregator), without DDS: any agent name, episode
// and TD statistics, in any order.
//
// Input: the served agents (one, two or three of a fixed set of names), then a sequence of
// operations decoded by FuzzedDataProvider: add(agent, episode, td) or take_complete(). Agents are
// a served name or any string; episodes near next() or any int; statistics raw bits (NaN and
// infinities included) or ordinary values.
// Invariants, against a model of the documented rules: add() accepts exactly a served agent's
// first finite report (std and count not negative, the count within the steps) of an episode in
// [next(), next() + kWindow), counting each served agent's refusal of bad statistics in invalid()
// and of a far future in future(); take_complete() gives, once every served agent has reported
// next(), the first report of each in their order, and moves next() on by one.
#include "fuzz/FuzzedDataProvider.h"  // a copy of LLVM 14's, so that g++ builds the replays

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "deploy/report_aggregator.hpp"
#include "fuzz/fuzz_check.hpp"
#include "fuzz/fuzz_values.hpp"

namespace {

using tdswitch::deploy::ReportAggregator;
using tdswitch::facl::TdSummary;

double draw_double(FuzzedDataProvider& in) { return tdswitch::fuzz::draw_double(in, -1.0, 1.0); }

bool same(const TdSummary& a, const TdSummary& b) {
  return std::memcmp(&a.mean, &b.mean, sizeof a.mean) == 0 && std::memcmp(&a.std, &b.std, sizeof a.std) == 0 &&
         a.count == b.count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> kNames = {"diana", "ella", "team"};
  FuzzedDataProvider in(data, size);
  std::vector<std::string> served;
  const int first = in.ConsumeIntegralInRange(0, 2), count = in.ConsumeIntegralInRange(1, 3 - first);
  for (int i = first; i < first + count; ++i) served.push_back(kNames[i]);
  ReportAggregator aggregator(served);
  std::map<int, std::map<std::string, TdSummary>> model;  // episode -> agent -> its accepted (first) report
  int next = 1;
  std::uint64_t invalid = 0, future = 0;

  while (in.remaining_bytes() > 0) {
    if (in.ConsumeIntegralInRange(0, 3) != 0) {
      std::string agent = in.ConsumeBool() ? served[in.ConsumeIntegralInRange<std::size_t>(0, served.size() - 1)]
                                           : in.ConsumeRandomLengthString(16);
      const int episode = in.ConsumeBool() ? in.ConsumeIntegral<int>() : next + in.ConsumeIntegralInRange(-2, 66);
      TdSummary td;
      td.mean = draw_double(in);
      td.std = in.ConsumeBool() ? std::fabs(draw_double(in)) : draw_double(in);
      td.count = in.ConsumeBool() ? in.ConsumeIntegral<std::int64_t>() : in.ConsumeIntegralInRange<std::int64_t>(0, 3000);
      const std::int64_t steps =
          in.ConsumeBool() ? in.ConsumeIntegral<std::int64_t>() : in.ConsumeIntegralInRange<std::int64_t>(0, 3000);
      const bool good = std::isfinite(td.mean) && std::isfinite(td.std) && td.std >= 0.0 && td.count >= 0 &&
                        steps >= 0 && td.count <= steps;
      const bool is_served = std::find(served.begin(), served.end(), agent) != served.end();
      const bool far = episode >= next && episode - next >= ReportAggregator::kWindow;
      const bool in_window = episode >= next && !far;
      const bool already = in_window && model.count(episode) != 0 && model[episode].count(agent) != 0;
      const bool expected = is_served && good && in_window && !already;
      if (is_served && !good) ++invalid;
      else if (is_served && far) ++future;
      const bool accepted = aggregator.add(agent, episode, td, steps);
      TDSWITCH_FUZZ_CHECK(accepted == expected, "add(" + agent.substr(0, 20) + ", " + std::to_string(episode) + ")");
      TDSWITCH_FUZZ_CHECK(aggregator.invalid() == invalid && aggregator.future() == future, "refusals counted");
      if (accepted) model[episode][agent] = td;
    } else {
      const auto complete = aggregator.take_complete();
      const auto it = model.find(next);
      const bool expected = it != model.end() && it->second.size() == served.size();
      TDSWITCH_FUZZ_CHECK(complete.has_value() == expected, "take_complete() at " + std::to_string(next));
      if (complete) {
        TDSWITCH_FUZZ_CHECK(complete->size() == served.size(), "one summary per served agent");
        for (std::size_t a = 0; a < served.size(); ++a)
          TDSWITCH_FUZZ_CHECK(same((*complete)[a], it->second.at(served[a])), "the first report of " + served[a]);
        model.erase(it);
        ++next;
      }
    }
    TDSWITCH_FUZZ_CHECK(aggregator.next() == next, "next()");
    TDSWITCH_FUZZ_CHECK(model.size() <= static_cast<std::size_t>(ReportAggregator::kWindow), "reports kept");
  }
  return 0;
}
