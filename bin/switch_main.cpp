// tdswitch-switch --agent NAME|team: the switch of one agent (or, with switch.scope=team, of the
// team) behind DDS. The policy is switch.mode's SwitchPolicy, built as in-process: "learned" loads
// --hlp with app::load_hlp (rng stream "hlp/<unit>"), "threshold" a ThresholdSwitch at
// switch.threshold, "on"/"off" a FixedSwitch. It publishes the decision for episode 1, then after
// each episode (every served agent's EpisodeReport in) the decision for the next one with reward
// (18). Whether the next episode starts a scheduled change it computes from the same schedule as
// the plant (the schedule is a function of the config).
#include <map>

#include "app/components.hpp"
#include "app/game_setup.hpp"
#include "runtime/discovery.hpp"
#include "runtime/loop_stats.hpp"
#include "app/cli.hpp"
#include "app/node_options.hpp"
#include "runtime/topics.hpp"
#include "switch/baseline_switches.hpp"

using namespace tdswitch;
using namespace tdswitch::runtime;

int main(int argc, char** argv) {
  const char* tool = "tdswitch-switch";
  CLI::App cli{"tdswitch-switch: the learning switch (HLP) of one agent, or of the team, in a deployed run"};
  app::NodeOptions node;
  node.add_to(cli);
  std::string unit, hlp, out;
  double idle_timeout = 60.0;
  cli.add_option("--agent", unit, "the agent, or 'team' with switch.scope=team")->required();
  cli.add_option("--hlp", hlp, "trained HLP policy file (switch.mode=learned)");
  cli.add_option("--out", out, "output folder: a learned switch saves OUT/policies/hlp_<unit>.tdp");
  cli.add_option("--idle-timeout", idle_timeout, "seconds without a report before giving up")
      ->check(CLI::Range(0.1, 86400.0));
  return app::run_tool(tool, cli, argc, argv, [&] {
    const app::Config config = node.make_config();
    const app::GameSetup setup = app::make_game_setup(config.game(), config);
    const auto& names = setup.game->agent_names();
    const auto units = app::switch_units(config, names);
    if (std::find(units.begin(), units.end(), unit) == units.end()) {
      std::string all;
      for (const auto& u : units) all += (all.empty() ? "" : ", ") + u;
      throw std::invalid_argument("--agent " + unit + ": not a switch unit of this run (" + all + ")");
    }
    const bool team = unit == "team";
    const std::vector<std::string> served = team ? names : std::vector<std::string>{unit};
    const std::uint64_t seed = static_cast<std::uint64_t>(config.integer("seed"));
    const std::string& mode = config.choice("switch.mode");
    learning_switch::SwitchParams params = app::switch_params_from(config);
    std::unique_ptr<learning_switch::SwitchPolicy> policy;
    learning_switch::LearningSwitch* learned = nullptr;
    if (mode == "learned") {
      if (hlp.empty()) throw std::invalid_argument("switch.mode=learned needs --hlp");
      auto hlps = app::load_hlp(hlp, {unit}, params, seed, false, setup.hlp_kind());
      learned = hlps[0].get();
      policy = std::move(hlps[0]);
    } else if (mode == "threshold") {
      policy = std::make_unique<learning_switch::ThresholdSwitch>(config.real("switch.threshold"), params);
    } else {
      policy = std::make_unique<learning_switch::FixedSwitch>(mode == "on", params);
    }
    const auto combine = app::team_combine_from(config);
    const int episodes = static_cast<int>(config.integer("deploy.episodes"));
    const auto schedule = app::make_schedule(setup, config, setup.deploy_schedule, episodes,
                                             static_cast<int>(config.integer("env.change_every")));

    ShutdownOnSignal signals;
    const std::string role = "switch/" + unit;
    Participant participant(participant_options(node.run, role, node.domain));
    DiscoveryBarrier barrier(participant, node.run);
    signals.notify(barrier.waitset());
    const std::vector<std::string> peers{"plant"};
    if (!barrier.wait_for(peers, node.startup_timeout())) return app::kExitSignal;
    Publisher publisher(participant, partition_qos(node.run));
    Subscriber subscriber(participant, partition_qos(node.run));
    auto report_topic = make_topic<tdswitch_msg_EpisodeReport>(participant);
    auto decision_topic = make_topic<tdswitch_msg_SwitchDecision>(participant);
    auto report_reader = make_reader(subscriber, report_topic);
    auto decision_writer = make_writer(publisher, decision_topic);
    WaitSet waitset(participant);
    signals.notify(waitset);
    waitset.attach(report_reader, 1);
    LoopStatsPublisher stats(participant, node.run, role, tool, Pacing::kLockstep, {});

    auto publish = [&](int episode, const learning_switch::Decision& d, double reward) {
      for (const auto& a : served) {
        tdswitch_msg_SwitchDecision s{};
        s.agent = const_cast<char*>(a.c_str());
        s.run = const_cast<char*>(node.run.c_str());
        s.episode = episode;
        s.learning_on = d.learning_on;
        s.hlp_output = d.output;
        s.hlp_reward = reward;
        decision_writer.write(s);
      }
    };
    publish(1, policy->first_decision(), 0.0);

    std::map<int, std::vector<std::optional<facl::TdSummary>>> reports;  // episode -> per served agent
    int next = 1;  // the episode whose reports we wait for
    auto last_seen = std::chrono::steady_clock::now();
    const auto idle = std::chrono::nanoseconds(static_cast<std::int64_t>(idle_timeout * 1e9));
    while (next <= episodes) {
      const auto w = waitset.wait(std::chrono::milliseconds(500));
      if (w.shutdown) return app::kExitSignal;
      report_reader.take_each([&](const tdswitch_msg_EpisodeReport& r, const dds_sample_info_t&) {
        if (r.run == nullptr || node.run != r.run || r.episode < next || r.agent == nullptr) return;
        const auto it = std::find(served.begin(), served.end(), std::string(r.agent));
        if (it == served.end()) return;
        auto& slot = reports[r.episode];
        slot.resize(served.size());
        slot[static_cast<size_t>(it - served.begin())] = facl::TdSummary{r.td_mean, r.td_std, r.td_count};
        last_seen = std::chrono::steady_clock::now();
      });
      while (next <= episodes && reports.count(next) &&
             std::all_of(reports[next].begin(), reports[next].end(), [](const auto& t) { return t.has_value(); })) {
        std::vector<facl::TdSummary> td;
        for (const auto& t : reports[next]) td.push_back(*t);
        const facl::TdSummary in = team ? learning_switch::combine_td(td, combine) : td[0];
        const auto step = policy->after_episode(in, schedule.changes_at(next + 1));
        publish(next + 1, step.next, step.reward);
        stats.count_iteration();
        reports.erase(next);
        ++next;
      }
      if (w.timed_out() && next <= episodes) {
        barrier.update();
        if (!barrier.present("plant"))
          throw std::runtime_error("lost participant plant (run " + node.run + ", episode " + std::to_string(next) + ")");
        if (std::chrono::steady_clock::now() - last_seen > idle)
          throw std::runtime_error("no episode report for " + std::to_string(idle_timeout) + " s (run " + node.run + ")");
      }
    }
    decision_writer.wait_for_acks(std::chrono::seconds(2));
    stats.stop();
    if (learned != nullptr && !out.empty()) {
      std::filesystem::create_directories(std::filesystem::path(out) / "policies");
      facl::write_policy_file(std::filesystem::path(out) / "policies" / ("hlp_" + unit + ".tdp"),
                              app::hlp_file({learned}, {unit}, params, setup.hlp_kind()));
    }
    return app::kExitOk;
  });
}
