// Fuzz target controller_protocol (docs/fuzzing.md): what a deployed controller does with the
// EpisodeStart and AgentObservation samples it takes (deploy/controller_protocol), without DDS: any
// episode, step, status byte, observation and reward, in any order.
//
// Input: a sequence of operations decoded by FuzzedDataProvider: start(episode, learning),
// observe(episode, step, status, values, reward) or replay_deferred(). Numbers are drawn near the
// protocol's state (so that the fuzzer reaches the answered paths) or from the whole range of their
// type (raw bits for doubles: NaN and infinities included).
// Invariants: nothing throws; start() accepts only the next episode, once the current one is
// reported; each refusal is counted once
// (dropped() or invalid()), a non-finite value, a reward beyond kMaxReward or an unknown status
// always in invalid(); an answered observation is of the started episode and gets a finite action
// within the action range and a finite TD; a report is of that episode, once, with finite statistics.
#include "fuzz/FuzzedDataProvider.h"  // a copy of LLVM 14's, so that g++ builds the replays

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "deploy/controller_protocol.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

using namespace tdswitch;

// The tiny LLP of tests/deploy/controller_protocol_test.cpp, with two inputs.
controllers::LlpAgent tiny_agent() {
  controllers::LlpParams p;
  p.learning.alpha = 0.5;
  p.learning.beta = 0.25;
  p.learning.gamma = 0.9;
  p.sigma = 0.9;
  controllers::LlpAgent agent(facl::RuleBase({facl::FuzzyPartition(0.0, 2.0, 3), facl::FuzzyPartition(-1.0, 1.0, 2)}),
                              p, facl::Rng(1));
  agent.policy().actor() << 0.9, -0.2, -1.0, 0.3, 0.0, 0.5;
  agent.policy().critic() << 1.0, 2.0, 4.0, -1.0, 0.0, 3.0;
  return agent;
}

constexpr int kObservationSize = 2;

int after(int x) { return x == std::numeric_limits<int>::max() ? x : x + 1; }

int draw_int(FuzzedDataProvider& in, int near) {
  if (in.ConsumeBool()) return in.ConsumeIntegral<int>();
  const int d = in.ConsumeIntegralInRange(-2, 3);
  return (d > 0 && near > std::numeric_limits<int>::max() - d) || (d < 0 && near < std::numeric_limits<int>::min() - d)
             ? near
             : near + d;
}

double draw_double(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: {
      const auto bits = in.ConsumeIntegral<std::uint64_t>();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;  // anything, NaN and infinities included
    }
    case 1: return in.ConsumeFloatingPoint<double>();
    default: return in.ConsumeFloatingPointInRange(-10.0, 10.0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  controllers::LlpAgent agent = tiny_agent();
  deploy::ControllerProtocol protocol(agent, kObservationSize);
  std::vector<double> values;
  int reported = protocol.reported();

  auto check_answer = [&](deploy::Reply reply, int episode) {
    using deploy::Reply;
    if (reply != Reply::kCommand && reply != Reply::kCommandAndReport && reply != Reply::kResend) return;
    const auto& c = protocol.command();
    TDSWITCH_FUZZ_CHECK(c.episode == episode && c.episode == protocol.started(),
                        "a command of episode " + std::to_string(c.episode));
    TDSWITCH_FUZZ_CHECK(std::isfinite(c.action) && c.action >= agent.action_min() && c.action <= agent.action_max(),
                        "action " + std::to_string(c.action));
    TDSWITCH_FUZZ_CHECK(std::isfinite(c.td), "td " + std::to_string(c.td));
    if (reply == Reply::kCommandAndReport) {
      const auto& r = protocol.report();
      TDSWITCH_FUZZ_CHECK(r.episode == episode && r.episode > reported, "report of episode " + std::to_string(r.episode));
      TDSWITCH_FUZZ_CHECK(std::isfinite(r.td.mean) && std::isfinite(r.td.std) && r.td.std >= 0.0 && r.td.count >= 0,
                          "report td mean " + std::to_string(r.td.mean) + " std " + std::to_string(r.td.std));
      TDSWITCH_FUZZ_CHECK(protocol.reported() == r.episode, "reported()");
    } else {
      TDSWITCH_FUZZ_CHECK(protocol.reported() == reported, "reported() moved without a report");
    }
    reported = protocol.reported();
  };

  while (in.remaining_bytes() > 0) {
    const auto dropped = protocol.dropped(), invalid = protocol.invalid();
    switch (in.ConsumeIntegralInRange(0, 3)) {
      case 0: {
        const int before = protocol.started();
        const int episode = draw_int(in, after(before));
        const bool accepted = protocol.start(episode, in.ConsumeBool());
        // Only the next episode, once the current one is reported.
        const bool expected = episode == before + 1 && protocol.reported() >= before;
        TDSWITCH_FUZZ_CHECK(accepted == expected, "start(" + std::to_string(episode) + ")");
        TDSWITCH_FUZZ_CHECK(protocol.dropped() - dropped == (accepted ? 0u : 1u), "a refused start is counted");
        TDSWITCH_FUZZ_CHECK(protocol.started() == (accepted ? episode : before), "started()");
        break;
      }
      case 1:
      case 2: {
        deploy::Observation o;
        o.episode = draw_int(in, protocol.started());
        o.step = draw_int(in, protocol.command().episode == o.episode ? after(protocol.command().step) : 0);
        const auto status = in.ConsumeBool() ? in.ConsumeIntegral<std::uint8_t>() : in.ConsumeIntegralInRange(0, 3);
        o.status = static_cast<msg::StepStatus>(status);
        values.resize(in.ConsumeBool() ? kObservationSize : in.ConsumeIntegralInRange(0, 4));
        bool finite = true;
        for (auto& v : values) finite = std::isfinite(v = draw_double(in)) && finite;
        o.values = values;
        o.reward = draw_double(in);
        finite = finite && std::fabs(o.reward) <= deploy::ControllerProtocol::kMaxReward;
        const auto reply = protocol.observe(o);
        const auto refused = (protocol.dropped() - dropped) + (protocol.invalid() - invalid);
        TDSWITCH_FUZZ_CHECK(refused == (reply == deploy::Reply::kDrop ? 1u : 0u), "refusals counted");
        if (!finite || status > 3)
          TDSWITCH_FUZZ_CHECK(reply == deploy::Reply::kDrop && protocol.invalid() == invalid + 1,
                              "a non-finite value, an absurd reward or an unknown status is invalid");
        check_answer(reply, o.episode);
        break;
      }
      default: {
        const auto reply = protocol.replay_deferred();
        if (reply) {
          const auto refused = (protocol.dropped() - dropped) + (protocol.invalid() - invalid);
          TDSWITCH_FUZZ_CHECK(refused == (*reply == deploy::Reply::kDrop ? 1u : 0u), "refusals counted");
          TDSWITCH_FUZZ_CHECK(*reply != deploy::Reply::kDeferred, "deferred again");
          check_answer(*reply, protocol.started());
        }
        break;
      }
    }
  }
  return 0;
}
