// Lockstep exchange time against the number of agents (issue 16, "Scaling"): a synthetic plant and
// N controller processes with the deployment's topics, QoS and per-agent partitions, and a trivial
// game (the command echoes the observation's first value). One exchange is what the plant's
// DdsAgentPort does per step: one AgentObservation per agent, then wait for every agent's
// AgentCommand of that step (a waitset in the plant, a data-available listener that answers at once
// in each controller).
//
//   lockstep_scaling [--agents 1,2,4,8] [--steps 20000] [--cpus auto|none|LIST] [--sched batch|normal]
//                    [--plant waitset|listener]
//
// --plant listener: the plant writes the next observations from its command listener (Cyclone's
// receive thread), as ddsperf's listener mode does, instead of waking its own thread: what running
// the episode driver on the receive thread would gain.
//
// Prints one line per agent count: exchanges/s, microseconds per exchange and per agent. The
// processes are forked before any DDS entity exists (Cyclone is not fork-safe once initialised).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/cpu_affinity.hpp"
#include "runtime/dds.hpp"
#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch::runtime;
using Clock = std::chrono::steady_clock;

namespace {

std::string agent_name(int i) { return "a" + std::to_string(i); }

// A controller: answers each observation of its agent with a command, on Cyclone's receive thread.
int controller(const std::string& run, int index, int steps) {
  const std::string agent = agent_name(index);
  Participant participant(participant_options(run, "controller/" + agent));
  Publisher publisher(participant, agent_partition_qos(run, agent));
  Subscriber subscriber(participant, agent_partition_qos(run, agent));
  auto observations = make_topic<tdswitch_msg_AgentObservation>(participant);
  auto commands = make_topic<tdswitch_msg_AgentCommand>(participant);
  auto reader = make_reader(subscriber, observations);
  auto writer = make_writer(publisher, commands);
  GuardCondition done(participant);
  WaitSet waitset(participant);
  waitset.attach(done, 1);
  std::mutex mutex;
  int answered = 0;
  Listener listener([&] {
    std::lock_guard lock(mutex);
    reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) {
      tdswitch_msg_AgentCommand c{};
      c.agent = const_cast<char*>(agent.c_str());
      c.run = const_cast<char*>(run.c_str());
      c.episode = o.episode;
      c.step = o.step;
      c.action = o.observation._length > 0 ? std::tanh(o.observation._buffer[0]) : 0.0;
      writer.write(c);
      if (o.step >= steps) done.set(true);
    });
    ++answered;
  });
  listener.attach(reader);
  if (waitset.wait(std::chrono::seconds(120)).timed_out()) return 1;
  listener.detach_all();
  writer.wait_for_acks(std::chrono::seconds(2));
  return 0;
}

struct Result {
  double exchanges_per_s = 0;
  double us_per_exchange = 0;
};

// The plant: `steps` exchanges with every controller, after one warm-up exchange.
Result plant(const std::string& run, int agents, int steps, bool listener_plant) {
  Participant participant(participant_options(run, "plant"));
  auto observations = make_topic<tdswitch_msg_AgentObservation>(participant);
  auto commands = make_topic<tdswitch_msg_AgentCommand>(participant);
  struct Agent {
    Agent(const Participant& p, const std::string& run, const std::string& name,
          const Topic<tdswitch_msg_AgentObservation>& o, const Topic<tdswitch_msg_AgentCommand>& c)
        : name(name),
          publisher(p, agent_partition_qos(run, name)),
          subscriber(p, agent_partition_qos(run, name)),
          writer(make_writer(publisher, o)),
          reader(make_reader(subscriber, c)) {}
    std::string name;
    Publisher publisher;
    Subscriber subscriber;
    Writer<tdswitch_msg_AgentObservation> writer;
    Reader<tdswitch_msg_AgentCommand> reader;
  };
  std::vector<std::unique_ptr<Agent>> all;
  WaitSet waitset(participant);
  for (int i = 0; i < agents; ++i) {
    all.push_back(std::make_unique<Agent>(participant, run, agent_name(i), observations, commands));
    waitset.attach(all.back()->reader, i);
  }
  for (auto& a : all)
    if (!a->writer.wait_for_readers(1, std::chrono::seconds(20)) || !a->reader.wait_for_writers(1, std::chrono::seconds(20)))
      throw std::runtime_error("the controllers did not match within 20 s");
  double value[4] = {0.1, 0.2, 0.3, 0.4};
  std::vector<std::uint8_t> pending(agents);
  // One observation per agent for `step` (only to those still pending when `only_pending`).
  auto publish = [&](int step, bool only_pending) {
    tdswitch_msg_AgentObservation o{};
    o.run = const_cast<char*>(run.c_str());
    o.episode = 1;
    o.step = step;
    o.observation = {4, 4, value, false};
    for (int i = 0; i < agents; ++i) {
      if (only_pending && !pending[i]) continue;
      o.agent = const_cast<char*>(all[i]->name.c_str());
      all[i]->writer.write(o);
    }
  };
  auto exchange = [&](int step) {
    publish(step, false);
    std::fill(pending.begin(), pending.end(), 1);
    int left = agents;
    const auto start = Clock::now();
    while (left > 0) {
      for (int i = 0; i < agents; ++i)
        all[i]->reader.take_each([&](const tdswitch_msg_AgentCommand& c, const dds_sample_info_t&) {
          if (c.step == step && pending[i]) {
            pending[i] = 0;
            --left;
          }
        });
      if (left == 0) break;
      // The first exchange may wait for the reliable handshake; re-send as the port does.
      if (waitset.wait(std::chrono::milliseconds(100)).timed_out()) {
        if (Clock::now() - start > std::chrono::seconds(10)) throw std::runtime_error("no command within 10 s");
        publish(step, true);
      }
    }
  };
  exchange(0);
  const auto start = Clock::now();
  if (!listener_plant) {
    for (int s = 1; s <= steps; ++s) exchange(s);
  } else {
    // What a plant answering in Cyclone's receive thread would cost (as ddsperf's ping does): the
    // command listener writes the next step's observations once every command of this step is in,
    // and this thread only waits for the end. No re-send: the first exchange made the handshake.
    std::mutex mutex;
    int step = 1;
    int left = agents;
    GuardCondition done(participant);
    WaitSet end(participant);
    end.attach(done, 1);
    std::fill(pending.begin(), pending.end(), 1);
    Listener listener([&] {
      std::lock_guard lock(mutex);
      for (int i = 0; i < agents; ++i)
        all[i]->reader.take_each([&](const tdswitch_msg_AgentCommand& c, const dds_sample_info_t&) {
          if (c.step == step && pending[i]) {
            pending[i] = 0;
            --left;
          }
        });
      if (left > 0 || step > steps) return;
      if (step == steps) {
        ++step;
        done.set(true);
        return;
      }
      ++step;
      left = agents;
      std::fill(pending.begin(), pending.end(), 1);
      publish(step, false);
    });
    for (auto& a : all) listener.attach(a->reader);
    {
      std::lock_guard lock(mutex);
      publish(1, false);
    }
    if (end.wait(std::chrono::seconds(60)).timed_out()) throw std::runtime_error("the listener plant stalled");
    listener.detach_all();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  return {steps / wall, wall / steps * 1e6};
}

std::vector<int> parse_counts(const std::string& text) {
  std::vector<int> out;
  for (const int c : parse_cpu_list(text)) {  // the same "1,2,4-8" syntax
    if (c < 1 || c > 32) throw std::invalid_argument("--agents: each count must be 1-32");
    out.push_back(c);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string counts = "1,2,4,8";
  int steps = 20000;
  std::string cpus = "auto";
  std::string sched = "batch";
  std::string plant_mode = "waitset";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--agents") counts = argv[i + 1];
    else if (flag == "--steps") steps = std::atoi(argv[i + 1]);
    else if (flag == "--cpus") cpus = argv[i + 1];
    else if (flag == "--sched") sched = argv[i + 1];
    else if (flag == "--plant") plant_mode = argv[i + 1];
    else {
      std::fprintf(stderr, "lockstep_scaling: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (plant_mode != "waitset" && plant_mode != "listener") {
    std::fprintf(stderr, "lockstep_scaling: --plant must be waitset or listener\n");
    return 2;
  }
  if (steps < 1) {
    std::fprintf(stderr, "lockstep_scaling: --steps must be at least 1\n");
    return 2;
  }
  try {
    if (cpus == "auto") cpus = std::to_string(allowed_cpus().back());
    if (cpus != "none") pin_process_to(parse_cpu_list(cpus));
    if (sched == "batch") use_batch_scheduling();
    std::printf("%-7s %12s %14s %18s\n", "agents", "exchanges/s", "us/exchange", "us/agent round trip");
    std::fflush(stdout);
    for (const int n : parse_counts(counts)) {
      const std::string run = "scale" + std::to_string(::getpid()) + "n" + std::to_string(n);
      std::vector<pid_t> kids;
      for (int i = 0; i < n; ++i) {
        const pid_t pid = ::fork();
        if (pid < 0) throw std::runtime_error("fork failed");
        if (pid == 0) {
          ::prctl(PR_SET_PDEATHSIG, SIGTERM);
          int rc = 1;
          try {
            rc = controller(run, i, steps);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "controller %d: %s\n", i, e.what());
          }
          std::fflush(nullptr);
          ::_exit(rc);
        }
        kids.push_back(pid);
      }
      // The plant is forked too: this process never initialises Cyclone, so every fork is clean.
      const pid_t plant_pid = ::fork();
      if (plant_pid < 0) throw std::runtime_error("fork failed");
      if (plant_pid == 0) {
        int rc = 1;
        try {
          const Result r = plant(run, n, steps, plant_mode == "listener");
          std::printf("%-7d %12.0f %14.2f %18.2f\n", n, r.exchanges_per_s, r.us_per_exchange, r.us_per_exchange / n);
          rc = 0;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "plant: %s\n", e.what());
        }
        std::fflush(nullptr);
        ::_exit(rc);
      }
      int status = 0;
      ::waitpid(plant_pid, &status, 0);
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
        for (const pid_t k : kids) ::kill(k, SIGTERM);
      int failed = !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
      for (const pid_t k : kids) {
        ::waitpid(k, &status, 0);
        failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
      }
      if (failed > 0) throw std::runtime_error(std::to_string(failed) + " process(es) failed");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lockstep_scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}
