#include "launch/plant_app.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "assembly/parameters.hpp"
#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "deploy/plant_summary.hpp"
#include "experiments/run_output.hpp"
#include "launch/node_setup.hpp"

namespace tdswitch::launch {

using assembly::kExitOk;
using experiments::RunRequest;
using experiments::run_experiment;
using experiments::write_file_atomically;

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

std::chrono::nanoseconds seconds(double s) { return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9)); }

}  // namespace

PlantApp::PlantApp(const NodeOptions& node, const PlantFlags& flags, const assembly::Config& config)
    : node_(node), flags_(flags), config_(config) {}

int PlantApp::run(const PlantPeersFactory& make_peers) {
  RunRequest request;
  request.experiment = node_.experiment;
  request.out = flags_.out;
  request.quiet = flags_.quiet;
  request.config = config_;
  request.checkpoint_role = msg::Role::plant().to_string();
  request.checkpoint_cadence.every_episodes = node_.checkpoint_every;
  if (node_.resume_from >= 0) {
    request.resume = true;
    request.resume_episode = node_.resume_from;
  }
  const assembly::GameSetup setup = assembly::make_game_setup(config_.game(), config_);
  const double period_s = config_.real(setup.name + ".dt");
  const assembly::Parameters parameters = assembly::read_parameters(config_);
  if (node_.resume_from >= 0 && node_.resume_from >= parameters.episodes.deploy)
    return finish_without_peers(request, period_s);
  const auto& names = setup.game->agent_names();
  const auto peers = make_peers({.link = {.run = node_.run,
                                          .pacing = node_.pacing(),
                                          .period = game_period(setup, config_),
                                          .step_timeout = seconds(flags_.step_timeout_s),
                                          .episode_timeout = seconds(flags_.episode_timeout_s),
                                          .agents = names,
                                          .units = assembly::switch_units(config_, names),
                                          .observation_size = setup.game->observation_size(),
                                          .action_min = setup.llp.action_min,
                                          .action_max = setup.llp.action_max,
                                          .deadline_qos = parameters.deploy.deadline_qos,
                                          .listener_delivery = parameters.deploy.plant_delivery == "listener"}});
  return play(request, *peers, period_s);
}

int PlantApp::finish_without_peers(RunRequest& request, double period_s) {
  NoPeers none;
  request.remote_agents = &none;
  request.remote_switches = &none;
  run_experiment(request);
  const std::filesystem::path summary_path = std::filesystem::path(flags_.out) / "summary.json";
  std::ifstream in(summary_path);
  nlohmann::json summary = nlohmann::json::parse(in);
  summary = deploy::merge_plant_summary(std::move(summary), {.run = node_.run,
                                                             .domain = node_.domain,
                                                             .pace = node_.pace,
                                                             .counters = {},
                                                             .period_s = period_s,
                                                             .ticks = {},
                                                             .cpus = node_.cpus,
                                                             .error = {},
                                                             .misses = {}});
  write_file_atomically(summary_path, summary.dump(2) + "\n");
  return kExitOk;
}

int PlantApp::play(RunRequest& request, PlantPeers& peers, double period_s) {
  if (peers.configure() == deploy::NodeResult::kInterrupted) throw facl::Interrupted("interrupted");
  request.remote_agents = &peers.agents();
  request.remote_switches = &peers.switches();
  request.on_episode = [&](std::span<const plant::EpisodeRecord>) { peers.after_episode(); };
  std::string failure;
  try {
    peers.drive([&] { run_experiment(request); });
  } catch (const std::exception& e) {
    failure = e.what();
  }
  peers.shutdown();
  const std::filesystem::path summary_path = std::filesystem::path(flags_.out) / "summary.json";
  nlohmann::json summary;
  if (std::ifstream in(summary_path); in && failure.empty()) summary = nlohmann::json::parse(in);
  summary = deploy::merge_plant_summary(std::move(summary), {.run = node_.run,
                                                             .domain = node_.domain,
                                                             .pace = node_.pace,
                                                             .counters = peers.counters(),
                                                             .period_s = period_s,
                                                             .ticks = peers.ticks().snapshot(),
                                                             .cpus = node_.cpus,
                                                             .error = failure,
                                                             .misses = peers.ticks().misses()});
  write_file_atomically(failure.empty() ? summary_path : std::filesystem::path(flags_.out) / "summary.failed.json",
                        summary.dump(2) + "\n");
  if (!failure.empty() && peers.interrupted()) throw facl::Interrupted(failure);
  if (!failure.empty()) throw std::runtime_error(failure);
  return kExitOk;
}

}  // namespace tdswitch::launch
