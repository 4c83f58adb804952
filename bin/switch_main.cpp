// tdswitch-switch --agent NAME|team: the switch of one agent (or, with switch.scope=team, of the
// team) behind DDS (deploy/switch_node). The policy is switch.mode's SwitchPolicy, built as
// in-process (app::make_switch_policy): "learned" loads --hlp (rng stream "hlp/<unit>"),
// "threshold" a ThresholdSwitch, "on"/"off" a FixedSwitch. Whether the next episode starts a
// scheduled change it computes from the same schedule as the plant (a function of the config).
#include <algorithm>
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
#include "deploy/switch_node.hpp"

using namespace tdswitch;

namespace {

// The switch policy, counting its episodes: after each decision its state goes to the node's
// checkpoints (the node calls after_episode once per episode, in order).
class CheckpointedSwitch final : public learning_switch::SwitchPolicy {
 public:
  CheckpointedSwitch(learning_switch::SwitchPolicy& inner, app::NodeCheckpoints* checkpoints, int episode)
      : inner_(inner), checkpoints_(checkpoints), episode_(episode) {}
  learning_switch::Decision first_decision() override { return inner_.first_decision(); }
  learning_switch::SwitchStep after_episode(const learning_switch::EpisodeSummary& episode, bool period_ends) override {
    const auto step = inner_.after_episode(episode, period_ends);
    ++episode_;
    if (checkpoints_) checkpoints_->episode_done(episode_, state());
    return step;
  }
  std::string state() const {
    facl::StateWriter w;
    inner_.save_state(w);
    return w.bytes();
  }

 private:
  learning_switch::SwitchPolicy& inner_;
  app::NodeCheckpoints* checkpoints_;
  int episode_;
};

}  // namespace

int main(int argc, char** argv) {
  app::NodeCommand command("tdswitch-switch",
                           "tdswitch-switch: the learning switch (HLP) of one agent, or of the team, in a deployed run");
  const app::NodeOptions& node = command.node;
  app::AgentNodeOptions served{.agent = {}, .out = {}, .idle_timeout_s = 60.0};
  served.add_to(command.cli, "the agent, or 'team' with switch.scope=team",
                "output folder: a learned switch saves OUT/policies/hlp_<unit>.tdp", "a report");
  std::string hlp;
  command.cli.add_option("--hlp", hlp, "trained HLP policy file (switch.mode=learned)");

  return command.run(argc, argv, [&] {
    const app::Config config = node.make_config("switch/" + served.agent);
    const app::GameSetup setup = app::make_game_setup(config.game(), config);
    const auto& names = setup.game->agent_names();
    app::require_switch_unit(config, names, served.agent);
    const int episodes = static_cast<int>(config.integer("deploy.episodes"));
    app::SwitchPolicyFor policy = app::make_switch_policy(config, setup, served.agent, hlp);
    const auto schedule = app::make_schedule(setup, config, setup.deploy_schedule, episodes,
                                             static_cast<int>(config.integer("env.change_every")));

    const std::string role = "switch/" + served.agent;
    if (served.out.empty() && node.resume_from >= 0) throw std::invalid_argument("--resume-from needs --out");
    std::optional<app::NodeCheckpoints> checkpoints;
    if (!served.out.empty())
      checkpoints.emplace(served.out, app::CheckpointIdentity{node.experiment, app::config_hash(config.to_yaml()), role},
                          node.checkpoint_every, episodes);
    CheckpointedSwitch checkpointed(*policy.policy, checkpoints ? &*checkpoints : nullptr, std::max(0, node.resume_from));
    if (node.resume_from >= 0) {
      const std::string state = checkpoints->load(node.resume_from);
      facl::StateReader in(state, role + " checkpoint of episode " + std::to_string(node.resume_from));
      policy.policy->load_state(in);
      in.expect_end();
      if (node.resume_from >= episodes) {  // nothing to play: the policy as of the end, without DDS (see tdswitch-plant)
        if (policy.learned != nullptr) {
          std::filesystem::create_directories(std::filesystem::path(served.out) / "policies");
          facl::write_policy_file(std::filesystem::path(served.out) / "policies" / ("hlp_" + served.agent + ".tdp"),
                                  app::hlp_file({policy.learned}, {served.agent}, policy.params, setup.hlp_kind()));
        }
        app::write_node_summary(served.out, role, node.run, "complete", deploy::DropCounters{}.to_json());
        return app::kExitOk;
      }
    } else if (checkpoints) {
      checkpoints->episode_done(0, checkpointed.state());
    }
    deploy::SwitchNode node_switch({node.run, node.domain, served.agent,
                                    served.agent == "team" ? names : std::vector<std::string>{served.agent}, names,
                                    command.tool,
                                    node.startup_timeout(), served.idle_timeout_s, episodes, app::team_combine_from(config),
                                    std::max(0, node.resume_from)},
                                   checkpointed, schedule);
    const auto summary = [&](const char* status) {
      if (checkpoints && std::string(status) != "complete") checkpoints->save_last();
      if (!served.out.empty())
        app::write_node_summary(served.out, "switch/" + served.agent, node.run, status, node_switch.drops().to_json());
    };
    if (const auto exit_code = bin::run_node(node_switch, summary)) return *exit_code;
    if (policy.learned != nullptr && !served.out.empty()) {
      std::filesystem::create_directories(std::filesystem::path(served.out) / "policies");
      facl::write_policy_file(std::filesystem::path(served.out) / "policies" / ("hlp_" + served.agent + ".tdp"),
                              app::hlp_file({policy.learned}, {served.agent}, policy.params, setup.hlp_kind()));
    }
    return app::kExitOk;
  });
}
