// tdswitch-switch --agent NAME|team: the switch of one agent (or, with switch.scope=team, of the
// team) behind DDS (deploy/switch_node). The policy is switch.mode's SwitchPolicy, built as
// in-process (app::make_switch_policy): "learned" loads --hlp (rng stream "hlp/<unit>"),
// "threshold" a ThresholdSwitch, "on"/"off" a FixedSwitch. Whether the next episode starts a
// scheduled change it computes from the same schedule as the plant (a function of the config).
#include <filesystem>

#include "app/cli.hpp"
#include "app/components.hpp"
#include "app/game_setup.hpp"
#include "app/node_options.hpp"
#include "app/node_setup.hpp"
#include "deploy/switch_node.hpp"

using namespace tdswitch;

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
    app::require_switch_unit(config, names, unit);
    const int episodes = static_cast<int>(config.integer("deploy.episodes"));
    app::SwitchPolicyFor policy = app::make_switch_policy(config, setup, unit, hlp);
    const auto schedule = app::make_schedule(setup, config, setup.deploy_schedule, episodes,
                                             static_cast<int>(config.integer("env.change_every")));

    deploy::SwitchNode node_switch({node.run, node.domain, unit,
                                    unit == "team" ? names : std::vector<std::string>{unit}, tool,
                                    node.startup_timeout(), idle_timeout, episodes, app::team_combine_from(config)},
                                   *policy.policy, schedule);
    if (node_switch.configure() == deploy::NodeResult::kInterrupted) return app::kExitSignal;
    if (node_switch.run() == deploy::NodeResult::kInterrupted) return app::kExitSignal;
    node_switch.shutdown();
    if (policy.learned != nullptr && !out.empty()) {
      std::filesystem::create_directories(std::filesystem::path(out) / "policies");
      facl::write_policy_file(std::filesystem::path(out) / "policies" / ("hlp_" + unit + ".tdp"),
                              app::hlp_file({policy.learned}, {unit}, policy.params, setup.hlp_kind()));
    }
    return app::kExitOk;
  });
}
