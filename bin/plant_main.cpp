// tdswitch-plant: the game, the environment schedule and the episode driver of a *-deploy
// experiment, with DDS ports (deploy/plant_node). Writes what `tdswitch run` writes (OUT/episodes.csv,
// OUT/summary.json, OUT/config.yaml), plus "dds" counters and, in real time, "realtime" statistics
// in summary.json (deploy/plant_summary). Waits for controller/<agent> and switch/<unit> of its run.
#include <fstream>

#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "experiments/experiments.hpp"
#include "launch/node_options.hpp"
#include "launch/node_setup.hpp"
#include "experiments/run_output.hpp"
#include "deploy/plant_node.hpp"
#include "deploy/plant_summary.hpp"

using namespace tdswitch;

namespace {

// A plant resumed after the run's last episode plays nothing: it only writes the summary from its
// checkpoint. Its peers do the same without DDS, so neither waits for the other (some would be
// gone before the discovery barrier saw them). Any call is a bug.
class NoPeers final : public plant::AgentPort, public plant::SwitchPort {
 public:
  void start_episode(const plant::EpisodeStart&) override { fail(); }
  void exchange(const plant::StepMessage&, std::span<double>) override { fail(); }
  void finish_episode(int, std::span<facl::TdSummary>) override { fail(); }
  void first_decisions(std::span<plant::SwitchDecision>) override { fail(); }
  void decide(const plant::SwitchInput&, std::span<double>, std::span<plant::SwitchDecision>) override { fail(); }

 private:
  [[noreturn]] static void fail() { throw std::logic_error("a plant resumed after the last episode has no episode to play"); }
};

}  // namespace

int main(int argc, char** argv) {
  app::NodeCommand command("tdswitch-plant",
                           "tdswitch-plant: the plant of a deployed run (game, schedule, episode driver over DDS)");
  const app::NodeOptions& node = command.node;
  std::string out;
  double step_timeout = 2.0, episode_timeout = 5.0;
  bool quiet = false;
  command.cli.add_option("--out", out, "output folder")->required();
  command.cli.add_option("--step-timeout", step_timeout, "lockstep: seconds to wait for a step's commands")
      ->check(CLI::Range(0.01, 3600.0));
  command.cli.add_option("--episode-timeout", episode_timeout, "seconds to wait for reports and decisions")
      ->check(CLI::Range(0.01, 3600.0));
  command.cli.add_flag("--quiet", quiet, "no progress lines");

  return command.run(argc, argv, [&] {
    app::RunRequest request;
    request.experiment = node.experiment;
    request.out = out;
    request.quiet = quiet;
    request.config = node.make_config("plant");
    request.checkpoint_role = "plant";
    request.checkpoint_cadence.every_episodes = node.checkpoint_every;
    if (node.resume_from >= 0) {
      request.resume = true;
      request.resume_episode = node.resume_from;
    }
    const app::GameSetup setup = app::make_game_setup(request.config.game(), request.config);
    const auto& names = setup.game->agent_names();
    if (node.resume_from >= 0 && node.resume_from >= request.config.integer("deploy.episodes")) {
      NoPeers none;
      request.remote_agents = &none;
      request.remote_switches = &none;
      app::run_experiment(request);
      const std::filesystem::path summary_path = std::filesystem::path(out) / "summary.json";
      std::ifstream in(summary_path);
      nlohmann::json summary = nlohmann::json::parse(in);
      summary = deploy::merge_plant_summary(std::move(summary), {node.run, node.domain, node.pace, {},
                                                                 request.config.real(setup.name + ".dt"), {}, node.cpus, "", {}});
      app::write_file_atomically(summary_path, summary.dump(2) + "\n");
      return app::kExitOk;
    }
    const auto seconds = [](double s) { return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9)); };
    deploy::PlantNode plant({{node.run, node.pacing(), app::game_period(setup, request.config), seconds(step_timeout),
                              seconds(episode_timeout), names, app::switch_units(request.config, names),
                              setup.game->observation_size(), setup.llp.action_min, setup.llp.action_max,
                              request.config.flag("deploy.deadline_qos"),
                              request.config.choice("deploy.plant_delivery") == "listener"},
                             node.domain, command.tool, node.startup_timeout_s});
    if (plant.configure() == deploy::NodeResult::kInterrupted) throw app::Interrupted("interrupted");
    request.remote_agents = &plant.agents();
    request.remote_switches = &plant.switches();
    request.on_episode = [&](std::span<const plant::EpisodeRecord>) { plant.after_episode(); };

    std::string failure;
    try {
      plant.drive([&] { app::run_experiment(request); });
    } catch (const std::exception& e) {
      failure = e.what();
    }
    plant.shutdown();
    const std::filesystem::path summary_path = std::filesystem::path(out) / "summary.json";
    nlohmann::json summary;
    if (std::ifstream in(summary_path); in && failure.empty()) summary = nlohmann::json::parse(in);
    summary = deploy::merge_plant_summary(std::move(summary),
                                          {node.run, node.domain, node.pace, plant.counters(),
                                           request.config.real(setup.name + ".dt"), plant.ticks().snapshot(),
                                           node.cpus, failure, plant.ticks().misses()});
    app::write_file_atomically(failure.empty() ? summary_path : std::filesystem::path(out) / "summary.failed.json",
                               summary.dump(2) + "\n");
    if (!failure.empty() && plant.interrupted()) throw app::Interrupted(failure);
    if (!failure.empty()) throw std::runtime_error(failure);
    return app::kExitOk;
  });
}
