// A rogue publisher for the deploy tests (not a test itself):
//   rogue_publisher RUN AGENT SECONDS [DOMAIN]
// joins RUN's partition as "tdswitch:RUN:rogue" and answers every AgentObservation of AGENT with
// bad AgentCommands: NaN, +inf, out of range (1e6), and valid actions with a wrong run, episode or
// step. The plant must drop and count every one and never apply it. It also sends AGENT's
// controller a few copies of its observation with NaN inputs, and the switch and the plant an
// EpisodeReport of AGENT with a NaN TD mean and a negative std for each episode it sees: no node may
// apply them or end because of them. Ends after SECONDS or on
// SIGTERM/SIGINT (exit 0); prints how many it sent. Errors: exit 2.
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch::runtime;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: rogue_publisher RUN AGENT SECONDS [DOMAIN]\n");
    return 2;
  }
  try {
    const std::string run = argv[1];
    const std::string agent = argv[2];
    std::string other_run = run + "-other";
    ShutdownOnSignal signals;
    const dds_domainid_t domain = argc == 5 ? static_cast<dds_domainid_t>(std::stoul(argv[4])) : 0;
    Participant participant(participant_options(run, "rogue", domain));
    Publisher publisher(participant, partition_qos(run));
    Publisher agent_publisher(participant, agent_partition_qos(run, agent));  // where the plant reads AGENT
    Subscriber subscriber(participant, partition_qos(run));
    auto obs_topic = make_topic<tdswitch_msg_AgentObservation>(participant);
    auto cmd_topic = make_topic<tdswitch_msg_AgentCommand>(participant);
    auto report_topic = make_topic<tdswitch_msg_EpisodeReport>(participant);
    auto reader = make_reader(subscriber, obs_topic);
    auto writer = make_writer(agent_publisher, cmd_topic);
    auto obs_writer = make_writer(publisher, obs_topic);
    auto report_writer = make_writer(agent_publisher, report_topic);
    WaitSet waitset(participant);
    signals.notify(waitset);
    waitset.attach(reader, 1);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::stoi(argv[3]));
    unsigned long long sent = 0, seen = 0, nan_observations = 0, bad_reports = 0;
    int last_reported = 0;
    std::vector<double> nan_values;
    while (std::chrono::steady_clock::now() < end) {
      const auto w = waitset.wait(std::chrono::milliseconds(200));
      if (w.shutdown) break;
      reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) {
        if (agent != o.agent) return;
        ++seen;
        if (o.episode > last_reported) {  // one report per episode, for the episode just begun
          last_reported = o.episode;
          tdswitch_msg_EpisodeReport r{};
          r.agent = const_cast<char*>(agent.c_str());
          r.run = const_cast<char*>(run.c_str());
          r.episode = o.episode;
          r.td_mean = std::numeric_limits<double>::quiet_NaN();
          r.td_std = -1.0;
          r.td_count = 10;
          r.outcome = const_cast<char*>("success");
          report_writer.write(r);
          ++bad_reports;
        }
        if (nan_observations < 20 && seen % 7 == 3) {  // a few: each may cost the plant a 100 ms resend
          tdswitch_msg_AgentObservation bad = o;
          nan_values.assign(o.observation._length, std::numeric_limits<double>::quiet_NaN());
          bad.observation._buffer = nan_values.data();
          obs_writer.write(bad);
          ++nan_observations;
        }
        if (seen % 4 != 1) return;  // every 4th step: enough to count, not a flood
        tdswitch_msg_AgentCommand c{};
        c.agent = const_cast<char*>(agent.c_str());
        c.run = const_cast<char*>(run.c_str());
        c.episode = o.episode;
        c.step = o.step;
        const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e6};
        for (double a : bad) {
          c.action = a;
          writer.write(c);
          ++sent;
        }
        c.action = 0.123;
        c.run = other_run.data();
        writer.write(c);
        c.run = const_cast<char*>(run.c_str());
        c.episode = o.episode + 100000;  // far off: a lagging rogue must not hit a real step
        writer.write(c);
        c.episode = o.episode;
        c.step = o.step + 100000;
        writer.write(c);
        sent += 3;
      });
    }
    std::printf("rogue_publisher: saw %llu observations, sent %llu bad commands, %llu NaN observations, %llu bad "
                "reports\n", seen, sent, nan_observations, bad_reports);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue_publisher: %s\n", e.what());
    return 2;
  }
}
