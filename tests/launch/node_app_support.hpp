#pragma once
// What the role applications' tests share: a short hallway-deploy run's flags and config, and a
// pretrained-LLP file (fresh agents: the tests check the sequence, not what is learned).
#include <filesystem>
#include <string>

#include "experiments/test_support.hpp"

#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "experiments/run_output.hpp"
#include "facl/policy_file.hpp"
#include "launch/node_flags.hpp"

namespace tdswitch::launch::testing {

inline constexpr int kEpisodes = 4;

// hallway-deploy of kEpisodes episodes, run "unit", a checkpoint after every episode.
inline NodeFlags deploy_flags() {
  NodeFlags flags;
  flags.experiment = "hallway-deploy";
  flags.run = "unit";
  flags.checkpoint_every = 1;
  flags.config.sets = {"deploy.episodes=" + std::to_string(kEpisodes)};
  return flags;
}

inline std::string first_agent(const assembly::Config& config) {
  return assembly::make_game_setup(config.game(), config).game->agent_names().at(0);
}

// An LLP file for every agent of the game, from freshly made agents.
inline std::filesystem::path write_llp(const assembly::Config& config, const std::filesystem::path& dir) {
  const assembly::GameSetup setup = assembly::make_game_setup(config.game(), config, assembly::LearningPhase::kDeployment);
  const auto& names = setup.game->agent_names();
  const auto agents = assembly::make_agents(setup, names, static_cast<std::uint64_t>(config.integer("seed")));
  std::filesystem::create_directories(dir);
  const auto path = dir / "llp.tdp";
  facl::write_policy_file(path, assembly::llp_file(agents, names, setup.llp_kind()));
  return path;
}

// OUT/nodes/<role>.json.
inline nlohmann::json node_summary(const std::filesystem::path& out, const std::string& file_name) {
  return nlohmann::json::parse(experiments::testing::bytes(out / "nodes" / (file_name + ".json")));
}

}  // namespace tdswitch::launch::testing
