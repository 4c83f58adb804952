// A rogue publisher for the deploy tests (not a test itself):
//   rogue_publisher RUN AGENT SECONDS [DOMAIN]
// joins RUN's partition as "tdswitch:RUN:rogue" and answers every AgentObservation of AGENT with
// bad AgentCommands: NaN, +inf, out of range (1e6), and valid actions with a wrong run, episode or
// step. The plant must drop and count every one and never apply it. Ends after SECONDS or on
// SIGTERM/SIGINT (exit 0); prints how many it sent. Errors: exit 2.
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>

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
    Subscriber subscriber(participant, partition_qos(run));
    auto obs_topic = make_topic<tdswitch_msg_AgentObservation>(participant);
    auto cmd_topic = make_topic<tdswitch_msg_AgentCommand>(participant);
    auto reader = make_reader(subscriber, obs_topic);
    auto writer = make_writer(publisher, cmd_topic);
    WaitSet waitset(participant);
    signals.notify(waitset);
    waitset.attach(reader, 1);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::stoi(argv[3]));
    unsigned long long sent = 0, seen = 0;
    while (std::chrono::steady_clock::now() < end) {
      const auto w = waitset.wait(std::chrono::milliseconds(200));
      if (w.shutdown) break;
      reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) {
        if (agent != o.agent) return;
        ++seen;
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
    std::printf("rogue_publisher: saw %llu observations, sent %llu bad commands\n", seen, sent);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue_publisher: %s\n", e.what());
    return 2;
  }
}
