// tdswitch-plant: the game, the environment schedule and the episode driver of a *-deploy
// experiment, with DDS ports (runtime/dds_ports). Writes what `tdswitch run` writes (OUT/episodes.csv,
// OUT/summary.json, OUT/config.yaml), plus "dds" counters and, in real time, "realtime" statistics
// in summary.json. Waits for controller/<agent> and switch/<unit> of its run at start-up.
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/components.hpp"
#include "app/experiments.hpp"
#include "app/game_setup.hpp"
#include "app/run_output.hpp"
#include "deploy/dds_ports.hpp"
#include "app/cli.hpp"
#include "app/node_options.hpp"
#include "runtime/loop_stats.hpp"

using namespace tdswitch;
using namespace tdswitch::runtime;
using namespace tdswitch::deploy;

int main(int argc, char** argv) {
  const char* tool = "tdswitch-plant";
  CLI::App cli{"tdswitch-plant: the plant of a deployed run (game, schedule, episode driver over DDS)"};
  app::NodeOptions node;
  node.add_to(cli);
  std::string out;
  double step_timeout = 2.0, episode_timeout = 5.0;
  bool quiet = false;
  cli.add_option("--out", out, "output folder")->required();
  cli.add_option("--step-timeout", step_timeout, "lockstep: seconds to wait for a step's commands")
      ->check(CLI::Range(0.01, 3600.0));
  cli.add_option("--episode-timeout", episode_timeout, "seconds to wait for reports and decisions")
      ->check(CLI::Range(0.01, 3600.0));
  cli.add_flag("--quiet", quiet, "no progress lines");
  return app::run_tool(tool, cli, argc, argv, [&] {
    app::RunRequest request;
    request.experiment = node.experiment;
    request.out = out;
    request.quiet = quiet;
    request.config = node.make_config();
    const app::GameSetup setup = app::make_game_setup(request.config.game(), request.config);
    const auto& names = setup.game->agent_names();

    PlantLinkOptions link_options;
    link_options.run = node.run;
    link_options.pacing = node.pacing();
    link_options.period = std::chrono::nanoseconds(
        static_cast<std::int64_t>(request.config.real(setup.name + ".dt") * 1e9));
    link_options.step_timeout = std::chrono::nanoseconds(static_cast<std::int64_t>(step_timeout * 1e9));
    link_options.episode_timeout = std::chrono::nanoseconds(static_cast<std::int64_t>(episode_timeout * 1e9));
    link_options.agents = names;
    link_options.units = app::switch_units(request.config, names);
    link_options.observation_size = setup.game->observation_size();
    link_options.action_min = setup.llp.action_min;
    link_options.action_max = setup.llp.action_max;

    ShutdownOnSignal signals;
    Participant participant(participant_options(node.run, "plant", node.domain));
    DiscoveryBarrier barrier(participant, node.run);
    signals.notify(barrier.waitset());
    std::vector<std::string> roles;
    for (const auto& a : names) roles.push_back("controller/" + a);
    for (const auto& u : link_options.units) roles.push_back("switch/" + u);
    if (!barrier.wait_for(roles, node.startup_timeout())) throw app::Interrupted("interrupted");
    PlantLink link(participant, barrier, link_options);
    signals.notify(link.commands_waitset());
    signals.notify(link.reports_waitset());
    signals.notify(link.decisions_waitset());
    if (!link.wait_matched(node.startup_timeout()))
      throw std::runtime_error("the peers of run " + node.run + " were discovered but their endpoints did not match within " +
                               std::to_string(node.startup_timeout_s) + " s");
    LoopStatsPublisher stats(participant, node.run, "plant", tool, link_options.pacing, link_options.period);
    DdsAgentPort agents(link);
    DdsSwitchPort switches(link);
    request.remote_agents = &agents;
    request.remote_switches = &switches;
    stats.track(&link.counters(), &link.ticks());
    // EpisodeResult: the outcome and success ratio, which only the plant knows, for tdswitch-monitor.
    Publisher result_publisher(participant, partition_qos(node.run));
    auto result_topic = make_topic<tdswitch_msg_EpisodeResult>(participant);
    auto result_writer = make_writer(result_publisher, result_topic);
    request.on_episode = [&](std::span<const plant::EpisodeRecord> records) {
      for (const auto& r : records) {
        const std::string outcome(plant::outcome_name(r.outcome));
        tdswitch_msg_EpisodeResult m{};
        m.agent = const_cast<char*>(names[static_cast<std::size_t>(r.agent)].c_str());
        m.run = const_cast<char*>(node.run.c_str());
        m.episode = r.episode;
        m.outcome = const_cast<char*>(outcome.c_str());
        m.success = r.success;
        m.success_ratio = r.success_ratio;
        m.episode_return = r.episode_return;
        m.steps = r.steps;
        m.learning_on = r.learning_on;
        m.td_mean = r.td.mean;
        m.td_std = r.td.std;
        (void)result_writer.try_write(m);  // for watchers only: a failed write must not end the run
      }
    };

    std::string failure;
    try {
      app::run_experiment(request);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    stats.stop();

    // summary.json: add what only the transport knows. After a failure there is no summary yet:
    // write one with the counters, so that a failed run says how far it came.
    auto& c = link.counters();
    const std::filesystem::path summary_path = std::filesystem::path(out) / "summary.json";
    nlohmann::json summary = nlohmann::json::object();
    if (std::ifstream in(summary_path); in && failure.empty()) summary = nlohmann::json::parse(in);
    summary["dds"] = {{"run", node.run},
                      {"domain", node.domain},
                      {"pace", node.pace},
                      {"steps", c.steps},
                      {"dropped_stale", c.stale_dropped},
                      {"dropped_invalid", c.invalid_dropped},
                      {"resent_observations", c.resent}};
    if (link_options.pacing == Pacing::kRealtime) {
      const TickStatistics t = link.ticks().snapshot();
      const auto us = [](const LoopPercentiles& p) {
        return nlohmann::json{{"min", p.min_ns / 1e3}, {"median", p.median_ns / 1e3}, {"p99", p.p99_ns / 1e3},
                              {"max", p.max_ns / 1e3}, {"mean", p.mean_ns / 1e3}};
      };
      summary["realtime"] = {{"period_s", request.config.real(setup.name + ".dt")},
                             {"ticks", t.ticks},
                             {"deadline_misses", c.deadline_misses},
                             {"missed_periods", c.missed_periods},
                             {"lateness_median_us", t.lateness.median_ns / 1e3},
                             {"lateness_p99_us", t.lateness.p99_ns / 1e3},
                             {"lateness_max_us", t.lateness.max_ns / 1e3},
                             {"round_trip_median_us", t.round_trip.median_ns / 1e3},
                             {"round_trip_p99_us", t.round_trip.p99_ns / 1e3},
                             {"round_trip_max_us", t.round_trip.max_ns / 1e3},
                             {"period_us", us(t.period)},
                             {"lateness_us", us(t.lateness)},
                             {"exec_us", us(t.exec)},
                             {"round_trip_us", us(t.round_trip)},
                             {"percentiles_over_last_ticks", LoopRecorder::kDefaultWindow},
                             {"cpus", node.cpus.empty() ? "not pinned" : node.cpus}};
    }
    if (!failure.empty()) summary["error"] = failure;
    app::write_file_atomically(failure.empty() ? summary_path : std::filesystem::path(out) / "summary.failed.json",
                               summary.dump(2) + "\n");
    if (!failure.empty() && signals.signal_number() != 0) throw app::Interrupted(failure);
    if (!failure.empty()) throw std::runtime_error(failure);
    return app::kExitOk;
  });
}
