// A peer process for the runtime tests (not a test itself):
//   runtime_peer RUN ROLE SECONDS [DOMAIN]
// joins DOMAIN (default 0) with the embedded loopback config as "tdswitch:RUN:ROLE", publishes one
// EpisodeStart (transient-local, episode 7) in RUN's partition, then waits until SIGTERM/SIGINT
// (exit 0) or SECONDS pass (exit 3). Errors: exit 2.
#include <cstdio>
#include <exception>
#include <string>

#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch::runtime;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: runtime_peer RUN ROLE SECONDS [DOMAIN]\n");
    return 2;
  }
  try {
    const std::string run = argv[1];
    StopSignal stop;
    ShutdownOnSignal signals(stop.token());
    const dds_domainid_t domain = argc == 5 ? static_cast<dds_domainid_t>(std::stoul(argv[4])) : 0;
    Participant participant(participant_options(run, argv[2], domain));
    Publisher publisher(participant, partition_qos(run));
    auto topic = make_topic<tdswitch_msg_EpisodeStart>(participant);
    auto writer = make_writer(publisher, topic);
    tdswitch_msg_EpisodeStart start{};
    start.run = const_cast<char*>(run.c_str());
    start.episode = 7;
    writer.write(start);

    WaitSet waitset(participant);
    signals.notify(waitset);
    const auto result = waitset.wait(std::chrono::seconds(std::stoi(argv[3])));
    return result.shutdown ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "runtime_peer: %s\n", e.what());
    return 2;
  }
}
