// tdswitch-controller --agent NAME: one agent's LLP (controllers/llp_agent) behind DDS
// (deploy/controller_node). Built with app::make_agents / load_llp (rng stream "llp/<name>"), so it
// acts exactly as the in-process agent. After the last episode it saves its policy
// (OUT/policies/llp_<agent>.tdp or --policy-out), atomically.
#include <filesystem>

#include "app/cli.hpp"
#include "app/components.hpp"
#include "app/game_setup.hpp"
#include "app/node_options.hpp"
#include "app/node_setup.hpp"
#include "deploy/controller_node.hpp"

using namespace tdswitch;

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
    app::require_agent(setup, agent_name);
    if (out.empty() && policy_out.empty()) throw std::invalid_argument("give --out or --policy-out");
    const std::filesystem::path policy_path =
        !policy_out.empty() ? std::filesystem::path(policy_out)
                            : std::filesystem::path(out) / "policies" / ("llp_" + agent_name + ".tdp");
    auto agents = app::make_agents(setup, {agent_name}, static_cast<std::uint64_t>(config.integer("seed")));
    app::load_llp(agents, {agent_name}, llp, setup.llp_kind());

    deploy::ControllerNode controller(
        {node.run, node.domain, agent_name, tool, node.pacing(), app::game_period(setup, config),
         node.startup_timeout(), idle_timeout, static_cast<int>(config.integer("deploy.episodes")),
         setup.game->observation_size()},
        agents[0]);
    if (controller.configure() == deploy::NodeResult::kInterrupted) return app::kExitSignal;
    if (controller.run() == deploy::NodeResult::kInterrupted) return app::kExitSignal;
    controller.shutdown();
    std::filesystem::create_directories(policy_path.parent_path().empty() ? "." : policy_path.parent_path());
    facl::write_policy_file(policy_path, app::llp_file(agents, {agent_name}, setup.llp_kind()));
    if (const auto dropped = controller.protocol().dropped(); dropped > 0)
      std::fprintf(stderr, "%s: dropped %llu stale observations\n", tool, static_cast<unsigned long long>(dropped));
    return app::kExitOk;
  });
}
