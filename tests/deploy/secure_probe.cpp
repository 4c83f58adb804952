// A probe for the DDS Security tests (not a test itself):
//   secure_probe RUN SECONDS [--domain N] [--secure DIR --identity NAME] [--write TOPIC,...]
//                [--agent-partition AGENT] [--read-all]
// joins RUN as "tdswitch:RUN:probe", without credentials or as identity NAME of DIR
// (tdswitch-certs), and for every topic of a run tries to create the topic, a reader and a writer
// (--write: only those topics get a writer; default all). Its readers and writers are in the run's
// partition, or with --agent-partition in AGENT's (where the plant and the switch read AGENT's
// commands and reports); --read-all: its readers in the run's and every agent's, as the monitor's.
// (Two probes without credentials would match each other: give them different partitions.) For SECONDS it takes what its readers
// receive and writes one harmless sample per writer every 20 ms (NaN values, or another run's key:
// a node that received one drops and counts it). Then one line per topic:
//   probe TOPIC topic=ok|refused reader=ok|refused|- writer=ok|refused|- read=N written=N
//         matched_writers=N matched_readers=N
// A refusal prints Cyclone's reason on stderr. Exit 0 unless the arguments or the participant fail (2).
#include <chrono>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/security.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch::runtime;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Line {
  std::string topic = "ok", reader = "-", writer = "-";
  unsigned long long read = 0, written = 0;
  std::uint32_t matched_writers = 0, matched_readers = 0;
};

struct Probe {
  virtual ~Probe() = default;
  virtual void tick() = 0;
  virtual Line line() = 0;
};

// Its own endpoints must not match each other: only the run's count.
template <typename T>
Qos foreign_only() {
  Qos q = topic_qos(TopicTraits<T>::kind);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

template <typename T>
class ProbeOf final : public Probe {
 public:
  ProbeOf(const Participant& p, const Publisher& pub, const Subscriber& sub, bool write, T sample, const char* name)
      : sample_(sample) {
    try {
      topic_.emplace(make_topic<T>(p));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "secure_probe: %s: topic refused: %s\n", name, e.what());
      line_.topic = "refused";
      return;
    }
    try {
      reader_.emplace(sub, *topic_, foreign_only<T>());
      line_.reader = "ok";
    } catch (const std::exception& e) {
      std::fprintf(stderr, "secure_probe: %s: reader refused: %s\n", name, e.what());
      line_.reader = "refused";
    }
    if (!write) return;
    try {
      writer_.emplace(pub, *topic_, foreign_only<T>());
      line_.writer = "ok";
    } catch (const std::exception& e) {
      std::fprintf(stderr, "secure_probe: %s: writer refused: %s\n", name, e.what());
      line_.writer = "refused";
    }
  }
  void tick() override {
    if (reader_) line_.read += reader_->take_each([](const T&, const dds_sample_info_t&) {});
    if (writer_ && writer_->try_write(sample_) == DDS_RETCODE_OK) ++line_.written;
  }
  Line line() override {
    if (reader_) line_.matched_writers = reader_->matched_writers();
    if (writer_) line_.matched_readers = writer_->matched_readers();
    return line_;
  }

 private:
  T sample_;
  std::optional<Topic<T>> topic_;
  std::optional<Reader<T>> reader_;
  std::optional<Writer<T>> writer_;
  Line line_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: secure_probe RUN SECONDS [--domain N] [--secure DIR --identity NAME] [--write T,...]\n");
    return 2;
  }
  try {
    std::string run = argv[1];
    const double seconds = std::stod(argv[2]);
    dds_domainid_t domain = 0;
    std::string secure, identity, agent_partition;
    bool read_all = false;
    std::optional<std::set<std::string>> only;
    std::vector<std::string> args(argv + 3, argv + argc);
    for (auto it = args.begin(); it != args.end();)
      if (*it == "--read-all") {
        read_all = true;
        it = args.erase(it);
      } else {
        ++it;
      }
    for (size_t i = 0; i + 1 < args.size(); i += 2) {
      const std::string flag = args[i], value = args[i + 1];
      if (flag == "--domain") domain = static_cast<dds_domainid_t>(std::stoul(value));
      else if (flag == "--secure") secure = value;
      else if (flag == "--identity") identity = value;
      else if (flag == "--agent-partition") agent_partition = value;
      else if (flag == "--write") {
        only.emplace();
        std::stringstream ss(value);
        for (std::string t; std::getline(ss, t, ',');) only->insert(t);
      } else throw std::invalid_argument("unknown flag " + flag);
    }
    if (args.size() % 2 != 0) throw std::invalid_argument("a flag without its value");
    ParticipantOptions po = participant_options(run, "probe", domain);
    if (!secure.empty()) po.config = with_security(po.config ? *po.config : default_domain_config(), secure, identity);
    Participant participant(po);
    Publisher publisher(participant,
                        agent_partition.empty() ? partition_qos(run) : agent_partition_qos(run, agent_partition));
    Subscriber subscriber(participant, read_all                  ? watch_all_partitions_qos(run)
                                       : agent_partition.empty() ? partition_qos(run)
                                                                 : agent_partition_qos(run, agent_partition));
    const auto writes = [&](const char* t) { return !only || only->count(t) > 0; };

    std::string other = run + "-probe";  // another run's key: harmless where a node checks the run
    std::string agent = agent_partition.empty() ? "diana" : agent_partition;
    std::vector<std::pair<std::string, std::unique_ptr<Probe>>> probes;
    {
      tdswitch_msg_EpisodeStart s{};
      s.run = other.data();
      s.episode = 1;
      probes.emplace_back("EpisodeStart", std::make_unique<ProbeOf<tdswitch_msg_EpisodeStart>>(
                                              participant, publisher, subscriber, writes("EpisodeStart"), s, "EpisodeStart"));
    }
    {
      tdswitch_msg_AgentObservation o{};
      o.agent = agent.data();
      o.run = other.data();
      o.reward = kNaN;
      probes.emplace_back("AgentObservation", std::make_unique<ProbeOf<tdswitch_msg_AgentObservation>>(
                                                  participant, publisher, subscriber, writes("AgentObservation"), o,
                                                  "AgentObservation"));
    }
    {
      tdswitch_msg_AgentCommand c{};
      c.agent = agent.data();
      c.run = run.data();
      c.action = kNaN;
      c.td = kNaN;
      probes.emplace_back("AgentCommand", std::make_unique<ProbeOf<tdswitch_msg_AgentCommand>>(
                                              participant, publisher, subscriber, writes("AgentCommand"), c, "AgentCommand"));
    }
    {
      tdswitch_msg_EpisodeReport r{};
      r.agent = agent.data();
      r.run = run.data();
      r.td_mean = kNaN;
      r.td_std = -1.0;
      r.outcome = const_cast<char*>("success");
      probes.emplace_back("EpisodeReport", std::make_unique<ProbeOf<tdswitch_msg_EpisodeReport>>(
                                               participant, publisher, subscriber, writes("EpisodeReport"), r, "EpisodeReport"));
    }
    {
      tdswitch_msg_SwitchDecision d{};
      d.agent = agent.data();
      d.run = run.data();
      d.episode = 0;  // never an episode a plant waits for: counted as stale if it arrives
      d.learning_on = true;
      d.hlp_output = kNaN;
      probes.emplace_back("SwitchDecision", std::make_unique<ProbeOf<tdswitch_msg_SwitchDecision>>(
                                                participant, publisher, subscriber, writes("SwitchDecision"), d,
                                                "SwitchDecision"));
    }
    {
      tdswitch_msg_LoopStats l{};
      l.participant = const_cast<char*>("probe");
      l.run = other.data();
      l.process = const_cast<char*>("secure_probe");
      probes.emplace_back("LoopStats", std::make_unique<ProbeOf<tdswitch_msg_LoopStats>>(
                                           participant, publisher, subscriber, writes("LoopStats"), l, "LoopStats"));
    }
    {
      tdswitch_msg_EpisodeResult r{};
      r.agent = const_cast<char*>("probe");
      r.run = other.data();
      r.outcome = const_cast<char*>("probe");
      probes.emplace_back("EpisodeResult", std::make_unique<ProbeOf<tdswitch_msg_EpisodeResult>>(
                                               participant, publisher, subscriber, writes("EpisodeResult"), r, "EpisodeResult"));
    }
    StopSignal stop;
    ShutdownOnSignal signals(stop.token());
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end && signals.signal_number() == 0) {
      for (auto& [name, p] : probes) p->tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& [name, p] : probes) {
      const Line l = p->line();
      std::printf("probe %s topic=%s reader=%s writer=%s read=%llu written=%llu matched_writers=%u matched_readers=%u\n",
                  name.c_str(), l.topic.c_str(), l.reader.c_str(), l.writer.c_str(), l.read, l.written,
                  l.matched_writers, l.matched_readers);
    }
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "secure_probe: %s\n", e.what());
    return 2;
  }
}
