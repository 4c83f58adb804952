// tdswitch-controller --agent NAME: one agent's LLP (controllers/llp_agent) behind DDS
// (deploy/controller_node). Built with app::make_agents / load_llp (rng stream "llp/<name>"), so it
// acts exactly as the in-process agent. After the last episode it saves its policy
// (OUT/policies/llp_<agent>.tdp or --policy-out), atomically.
#include <filesystem>
#include <optional>

#include "experiments/checkpoints.hpp"
#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "launch/node_options.hpp"
#include "launch/node_setup.hpp"
#include "experiments/run_output.hpp"
#include "run_node.hpp"
#include "deploy/controller_node.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  app::NodeCommand command("tdswitch-controller", "tdswitch-controller: one agent's LLP in a deployed run");
  const app::NodeOptions& node = command.node;
  app::AgentNodeOptions served;
  served.add_to(command.cli, "the agent (as the game names it)",
                "output folder: the policy goes to OUT/policies/llp_<agent>.tdp", "an observation");
  std::string llp, policy_out;
  command.cli.add_option("--llp", llp, "pretrained LLP policy file")->required();
  command.cli.add_option("--policy-out", policy_out, "where to save the policy (instead of OUT/policies/...)");

  return command.run(argc, argv, [&] {
    const app::Config config = node.make_config("controller/" + served.agent);
    const app::GameSetup setup = app::make_game_setup(config.game(), config, app::LearningPhase::kDeployment);
    app::require_agent(setup, served.agent);
    if (served.out.empty() && policy_out.empty()) throw std::invalid_argument("give --out or --policy-out");
    const std::filesystem::path policy_path =
        !policy_out.empty() ? std::filesystem::path(policy_out)
                            : std::filesystem::path(served.out) / "policies" / ("llp_" + served.agent + ".tdp");
    auto agents = app::make_agents(setup, {served.agent}, static_cast<std::uint64_t>(config.integer("seed")));
    app::load_llp(agents, {served.agent}, llp, setup.llp_kind());
    const std::string role = "controller/" + served.agent;
    const int episodes = static_cast<int>(config.integer("deploy.episodes"));
    if (served.out.empty() && node.resume_from >= 0) throw std::invalid_argument("--resume-from needs --out");
    // The LLP's state after every episode: checkpoints in OUT/checkpoints/controller-<agent>/.
    std::optional<app::NodeCheckpoints> checkpoints;
    if (!served.out.empty())
      checkpoints.emplace(served.out, app::CheckpointIdentity{node.experiment, app::config_hash(config.to_yaml()), role},
                          node.checkpoint_every, episodes);
    const auto state_of = [&] {
      facl::StateWriter w;
      agents[0].save_state(w);
      return w.bytes();
    };
    if (node.resume_from >= 0) {
      const std::string state = checkpoints->load(node.resume_from);
      facl::StateReader in(state, role + " checkpoint of episode " + std::to_string(node.resume_from));
      agents[0].load_state(in);
      in.expect_end();
      if (node.resume_from >= episodes) {  // nothing to play: the policy as of the end, without DDS (see tdswitch-plant)
        std::filesystem::create_directories(policy_path.parent_path().empty() ? "." : policy_path.parent_path());
        facl::write_policy_file(policy_path, app::llp_file(agents, {served.agent}, setup.llp_kind()));
        app::write_node_summary(served.out, role, node.run, "complete", deploy::DropCounters{}.to_json());
        return app::kExitOk;
      }
    } else if (checkpoints) {
      checkpoints->episode_done(0, state_of());
    }

    deploy::ControllerNode controller(
        {node.run, node.domain, served.agent, command.tool, node.pacing(), app::game_period(setup, config),
         node.startup_timeout(), served.idle_timeout_s, episodes,
         setup.game->observation_size(), config.flag("deploy.deadline_qos")},
        agents[0]);
    if (node.resume_from >= 0) controller.protocol().resume_after(node.resume_from);
    if (checkpoints) controller.protocol().on_reported([&](int e) { checkpoints->episode_done(e, state_of()); });
    const auto summary = [&](const char* status) {
      // Stopped early (a signal, a lost peer): the state as of the last complete episode.
      if (checkpoints && std::string(status) != "complete") checkpoints->save_last();
      if (!served.out.empty())
        app::write_node_summary(served.out, "controller/" + served.agent, node.run, status,
                                controller.protocol().drops().to_json());
    };
    if (const auto exit_code = bin::run_node(controller, summary)) return *exit_code;
    std::filesystem::create_directories(policy_path.parent_path().empty() ? "." : policy_path.parent_path());
    facl::write_policy_file(policy_path, app::llp_file(agents, {served.agent}, setup.llp_kind()));
    bin::print_span_review(command.tool, agents[0]);
    if (const auto dropped = controller.protocol().drops().total(); dropped > 0)
      std::fprintf(stderr, "%s: dropped %llu samples (%s)\n", command.tool, static_cast<unsigned long long>(dropped),
                   controller.protocol().drops().to_json().dump().c_str());
    return app::kExitOk;
  });
}
