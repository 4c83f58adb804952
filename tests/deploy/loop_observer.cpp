// A watcher for the loop-timing tests (not a test itself):
//   loop_observer RUN AGENT SECONDS
// joins RUN's partition as "tdswitch:RUN:observer", takes every AgentObservation of AGENT and every
// LoopStats of the plant for SECONDS (or until SIGTERM), and prints one JSON object:
//   observed: the periods between successive observations as this process received them (count,
//             median, p99, mean in ns) and how many arrived between the first and last LoopStats;
//   loop_stats: the first and last LoopStats of the plant (iterations, period/lateness/exec).
// The test compares the two: what the plant says of its loop against what a subscriber saw.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/discovery.hpp"
#include "runtime/fixed_rate_loop.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch::runtime;
using nlohmann::json;

namespace {

json percentiles(const tdswitch_msg_Percentiles& p) {
  return {{"min_ns", p.min_ns}, {"median_ns", p.median_ns}, {"p99_ns", p.p99_ns}, {"max_ns", p.max_ns}};
}

json loop_stats(const tdswitch_msg_LoopStats& s) {
  return {{"iterations", s.iterations},         {"nominal_period_ns", s.nominal_period_ns},
          {"period", percentiles(s.period)},    {"lateness", percentiles(s.lateness)},
          {"exec", percentiles(s.exec)},        {"missed_periods", s.missed_periods},
          {"deadline_misses", s.deadline_misses}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: loop_observer RUN AGENT SECONDS\n");
    return 2;
  }
  try {
    const std::string run = argv[1];
    const std::string agent = argv[2];
    StopSignal stop;
    ShutdownOnSignal signals(stop.token());
    Participant participant(participant_options(run, "observer", 0));
    Subscriber subscriber(participant, watch_all_partitions_qos(run));  // LoopStats, and AGENT's observations
    auto obs_topic = make_topic<tdswitch_msg_AgentObservation>(participant);
    auto stats_topic = make_topic<tdswitch_msg_LoopStats>(participant);
    // Best effort, as tdswitch-monitor reads it: a reliable watcher would add acknowledgements to
    // the plant's work on its CPU.
    QosProfile watch = topic_profile(TopicKind::kAgentObservation, Pacing::kLockstep, {});
    watch.reliable = false;
    watch.depth = 32;
    Reader<tdswitch_msg_AgentObservation> obs_reader(subscriber, obs_topic, make_qos(watch));
    auto stats_reader = make_reader(subscriber, stats_topic);
    WaitSet waitset(participant);
    signals.notify(waitset);
    waitset.attach(obs_reader, 1);
    waitset.attach(stats_reader, 2);

    std::vector<std::int64_t> arrivals;
    arrivals.reserve(1 << 16);
    json first, last;
    std::size_t arrivals_at_first = 0, arrivals_at_last = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::stoi(argv[3]));
    while (std::chrono::steady_clock::now() < end) {
      if (waitset.wait(std::chrono::milliseconds(100)).shutdown) break;
      obs_reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) {
        if (agent == o.agent) arrivals.push_back(monotonic_now_ns());
      });
      stats_reader.take_each([&](const tdswitch_msg_LoopStats& s, const dds_sample_info_t&) {
        if (std::string(s.participant) != "plant" || s.nominal_period_ns == 0) return;
        last = loop_stats(s);
        arrivals_at_last = arrivals.size();
        if (first.is_null()) {
          first = last;
          arrivals_at_first = arrivals.size();
        }
      });
    }
    std::vector<std::int64_t> periods;
    for (std::size_t i = 1; i < arrivals.size(); ++i) periods.push_back(arrivals[i] - arrivals[i - 1]);
    json observed{{"count", arrivals.size()}, {"between_loop_stats", arrivals_at_last - arrivals_at_first}};
    if (!periods.empty()) {
      std::sort(periods.begin(), periods.end());
      const auto rank = [&](double q) {
        return periods[std::min(periods.size() - 1, static_cast<std::size_t>(q * static_cast<double>(periods.size())))];
      };
      double sum = 0;
      for (auto p : periods) sum += static_cast<double>(p);
      observed["period"] = {{"median_ns", rank(0.5)}, {"p99_ns", rank(0.99)}, {"mean_ns", sum / static_cast<double>(periods.size())}};
    }
    std::printf("%s\n", json{{"observed", observed}, {"loop_stats_first", first}, {"loop_stats_last", last}}.dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loop_observer: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
