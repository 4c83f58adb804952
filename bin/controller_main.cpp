// tdswitch-controller --agent NAME: one agent's LLP (controllers/llp_agent) behind DDS. Built with
// app::make_agents / load_llp (rng stream "llp/<name>"), so it acts exactly as the in-process agent.
// Each EpisodeStart sets its learning flag; each AgentObservation of its agent is answered with an
// AgentCommand (action and TD); after the last step of an episode it publishes the EpisodeReport.
// After the last episode it saves its policy (OUT/policies/llp_<agent>.tdp or --policy-out),
// atomically. A repeated observation is answered with the last command again (the plant re-sends
// when an answer is late); an older one is dropped.
#include <filesystem>
#include <mutex>

#include "app/components.hpp"
#include "app/game_setup.hpp"
#include "runtime/discovery.hpp"
#include "runtime/loop_stats.hpp"
#include "app/cli.hpp"
#include "app/node_options.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch;
using namespace tdswitch::runtime;

int main(int argc, char** argv) {
  const char* tool = "tdswitch-controller";
  CLI::App cli{"tdswitch-controller: one agent's LLP in a deployed run"};
  app::NodeOptions node;
  node.add_to(cli);
  std::string agent_name, llp, out, policy_out;
  double idle_timeout = 30.0;
  cli.add_option("--agent", agent_name, "the agent (as the game names it)")->required();
  cli.add_option("--llp", llp, "pretrained LLP policy file")->required();
  cli.add_option("--out", out, "output folder: the policy goes to OUT/policies/llp_<agent>.tdp");
  cli.add_option("--policy-out", policy_out, "where to save the policy (instead of OUT/policies/...)");
  cli.add_option("--idle-timeout", idle_timeout, "seconds without an observation before giving up")
      ->check(CLI::Range(0.1, 86400.0));
  return app::run_tool(tool, cli, argc, argv, [&] {
    const app::Config config = node.make_config();
    const app::GameSetup setup = app::make_game_setup(config.game(), config);
    const auto& names = setup.game->agent_names();
    if (std::find(names.begin(), names.end(), agent_name) == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      throw std::invalid_argument("--agent " + agent_name + ": not an agent of the " + setup.name + " (" + all + ")");
    }
    if (out.empty() && policy_out.empty()) throw std::invalid_argument("give --out or --policy-out");
    const std::filesystem::path policy_path =
        !policy_out.empty() ? std::filesystem::path(policy_out)
                            : std::filesystem::path(out) / "policies" / ("llp_" + agent_name + ".tdp");
    const std::uint64_t seed = static_cast<std::uint64_t>(config.integer("seed"));
    auto agents = app::make_agents(setup, {agent_name}, seed);
    app::load_llp(agents, {agent_name}, llp, setup.llp_kind());
    controllers::LlpAgent& agent = agents[0];
    const int episodes = static_cast<int>(config.integer("deploy.episodes"));
    const Pacing pacing = node.pacing();
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(config.real(setup.name + ".dt") * 1e9));
    const size_t k = static_cast<size_t>(setup.game->observation_size());

    ShutdownOnSignal signals;
    const std::string role = "controller/" + agent_name;
    Participant participant(participant_options(node.run, role, node.domain));
    DiscoveryBarrier barrier(participant, node.run);
    signals.notify(barrier.waitset());
    const std::vector<std::string> peers{"plant"};
    if (!barrier.wait_for(peers, node.startup_timeout())) return app::kExitSignal;

    Publisher publisher(participant, partition_qos(node.run));
    Subscriber subscriber(participant, partition_qos(node.run));
    auto start_topic = make_topic<tdswitch_msg_EpisodeStart>(participant);
    auto observation_topic = make_topic<tdswitch_msg_AgentObservation>(participant, pacing, period);
    auto command_topic = make_topic<tdswitch_msg_AgentCommand>(participant, pacing, period);
    auto report_topic = make_topic<tdswitch_msg_EpisodeReport>(participant);
    auto start_reader = make_reader(subscriber, start_topic);
    auto observation_reader = make_reader(subscriber, observation_topic, pacing, period);
    auto command_writer = make_writer(publisher, command_topic, pacing, period);
    auto report_writer = make_writer(publisher, report_topic);
    WaitSet waitset(participant);
    signals.notify(waitset);
    if (!command_writer.wait_for_readers(1, node.startup_timeout()))
      throw std::runtime_error("the plant of run " + node.run + " did not subscribe to commands");
    LoopStatsPublisher stats(participant, node.run, role, tool, pacing, period);

    int started = 0;       // the last episode started
    bool learning = false;
    int last_step = -1;    // of episode `started`
    bool have_pending = false;
    tdswitch_msg_AgentObservation pending{};  // an observation of an episode not started yet (copied)
    std::vector<double> pending_obs(k);
    std::string pending_run;
    tdswitch_msg_AgentCommand command{};
    command.agent = const_cast<char*>(agent_name.c_str());
    command.run = const_cast<char*>(node.run.c_str());
    command.episode = 0;
    command.step = -1;
    int reported = 0;
    std::uint64_t dropped = 0;

    auto handle = [&](int episode, int step, tdswitch_msg_StepStatus status, const double* obs, std::uint32_t len,
                      double reward) {
      if (episode != started || len != k) {
        ++dropped;
        return;
      }
      if (step == last_step && step == command.step && episode == command.episode) {
        command_writer.write(command);  // the plant re-sent: our answer was late or lost
        return;
      }
      if (step <= last_step) {
        ++dropped;
        return;
      }
      last_step = step;
      const auto st = static_cast<msg::StepStatus>(status);
      command.episode = episode;
      command.step = step;
      command.action = agent.observe(std::span<const double>(obs, k), reward, st);
      command.td = agent.last_td();
      command_writer.write(command);
      stats.count_iteration();
      if (msg::episode_over(st) && reported < episode) {
        const facl::TdSummary td = agent.td_summary();
        tdswitch_msg_EpisodeReport r{};
        r.agent = command.agent;
        r.run = command.run;
        r.episode = episode;
        r.td_mean = td.mean;
        r.td_std = td.std;
        r.td_count = td.count;
        r.steps = step;
        r.outcome = const_cast<char*>("");
        r.learning_on = learning;
        report_writer.write(r);
        reported = episode;
      }
    };

    const auto idle = std::chrono::nanoseconds(static_cast<std::int64_t>(idle_timeout * 1e9));
    // The answer is computed inside a data-available listener (Cyclone's receive thread): one
    // thread hand-off less per step than a waitset (CYCLONE.md: 19k vs 12k steps/s). `process`
    // runs under `mutex` from either reader's listener; the main thread only supervises.
    std::mutex mutex;
    auto last_seen = std::chrono::steady_clock::now();
    GuardCondition done(participant);
    waitset.attach(done, 3);
    auto process = [&] {
      std::lock_guard lock(mutex);
      start_reader.take_each([&](const tdswitch_msg_EpisodeStart& s, const dds_sample_info_t&) {
        if (s.run == nullptr || node.run != s.run || s.episode <= started) return;
        started = s.episode;
        last_step = -1;
        learning = false;
        for (std::uint32_t i = 0; i < s.learning._length; ++i)
          if (agent_name == s.learning._buffer[i].agent) learning = s.learning._buffer[i].learning_on;
        agent.start_episode(learning);
        last_seen = std::chrono::steady_clock::now();
      });
      if (have_pending && pending.episode <= started) {
        have_pending = false;
        handle(pending.episode, pending.step, pending.status, pending_obs.data(), static_cast<std::uint32_t>(k),
               pending.reward);
      }
      observation_reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) {
        if (o.agent == nullptr || agent_name != o.agent || o.run == nullptr || node.run != o.run) return;
        last_seen = std::chrono::steady_clock::now();
        if (o.episode > started && o.observation._length == k) {  // its EpisodeStart is on the way
          pending = o;
          std::copy(o.observation._buffer, o.observation._buffer + k, pending_obs.begin());
          have_pending = true;
          return;
        }
        handle(o.episode, o.step, o.status, o.observation._buffer, o.observation._length, o.reward);
      });
      if (have_pending && pending.episode <= started) {
        have_pending = false;
        handle(pending.episode, pending.step, pending.status, pending_obs.data(), static_cast<std::uint32_t>(k),
               pending.reward);
      }
      if (reported >= episodes) done.set(true);
    };
    struct ListenerArg {
      decltype(process)* fn;
      std::string* error;
      std::mutex* mutex;
    };
    std::string listener_error;
    ListenerArg arg{&process, &listener_error, &mutex};
    dds_listener_t* listener = dds_create_listener(&arg);
    dds_lset_data_available(listener, [](dds_entity_t, void* a) {
      auto* la = static_cast<ListenerArg*>(a);
      try {
        (*la->fn)();
      } catch (const std::exception& e) {  // reported by the main thread
        std::lock_guard lock(*la->mutex);
        if (la->error->empty()) *la->error = e.what();
      }
    });
    check(dds_set_listener(start_reader.handle(), listener), "setting the EpisodeStart listener");
    check(dds_set_listener(observation_reader.handle(), listener), "setting the AgentObservation listener");
    dds_delete_listener(listener);
    process();  // what arrived before the listeners were set
    auto unset = [&] {
      dds_set_listener(start_reader.handle(), nullptr);
      dds_set_listener(observation_reader.handle(), nullptr);
    };

    while (true) {
      const auto w = waitset.wait(std::chrono::milliseconds(500));
      std::unique_lock lock(mutex);
      if (!listener_error.empty()) {
        lock.unlock();
        unset();
        throw std::runtime_error(listener_error);
      }
      if (reported >= episodes) break;
      if (w.shutdown) {
        lock.unlock();
        unset();
        std::fprintf(stderr, "%s: stopped by signal after episode %d\n", tool, reported);
        return app::kExitSignal;
      }
      if (w.timed_out()) {
        const auto seen = last_seen;
        const int at = started;
        lock.unlock();
        barrier.update();
        if (!barrier.present("plant")) {
          unset();
          throw std::runtime_error("lost participant plant (run " + node.run + ", episode " + std::to_string(at) + ")");
        }
        if (std::chrono::steady_clock::now() - seen > idle) {
          unset();
          throw std::runtime_error("no observation for " + std::to_string(idle_timeout) + " s (run " + node.run + ")");
        }
      }
    }
    unset();
    command_writer.wait_for_acks(std::chrono::seconds(2));
    report_writer.wait_for_acks(std::chrono::seconds(2));
    stats.stop();
    std::filesystem::create_directories(policy_path.parent_path().empty() ? "." : policy_path.parent_path());
    facl::write_policy_file(policy_path, app::llp_file(agents, {agent_name}, setup.llp_kind()));
    if (dropped > 0) std::fprintf(stderr, "%s: dropped %llu stale observations\n", tool, static_cast<unsigned long long>(dropped));
    return app::kExitOk;
  });
}
