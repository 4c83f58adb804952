// tdswitch-controller-fastdds --agent NAME: tdswitch-controller's LLP behind eProsima Fast DDS 2.9
// instead of Cyclone DDS (deploy/fastdds). The same flags as tdswitch-controller (launch/node_flags);
// those it cannot honour it refuses by name, exit 2: --secure (no DDS Security here) and
// --dds-config (a Cyclone XML file). Its transport is configured as docs/protocol.md says: UDPv4 on
// 127.0.0.1, the domain's standard RTPS ports. It links no Cyclone (ldd shows no libddsc).
//
// --wrong-qos POLICY (a test aid, hidden from --help): one setting wrong on purpose, so that the
// Cyclone side's report of what does not match can be shown (tests/deploy/mismatch_test.sh).
#include <filesystem>
#include <optional>

#include "experiments/checkpoints.hpp"
#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "launch/node_flags.hpp"
#include "launch/node_setup.hpp"
#include "experiments/run_output.hpp"
#include "deploy/fastdds/fastdds_controller_node.hpp"
#include "run_node.hpp"
#include "runtime/cpu_affinity.hpp"

using namespace tdswitch;

namespace {

// runtime::validate_run_id's rule (docs/protocol.md, "Partitions"), without linking Cyclone.
void validate_name(const std::string& what, const std::string& v) {
  bool ok = !v.empty() && v.size() <= 64;
  for (const char c : v)
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-');
  if (!ok) throw std::invalid_argument(what + " '" + v + "': must be 1-64 characters of A-Z a-z 0-9 . _ -");
}

}  // namespace

int main(int argc, char** argv) {
  app::BasicNodeCommand<app::NodeFlags> command("tdswitch-controller-fastdds",
                                               "tdswitch-controller-fastdds: one agent's LLP in a deployed run, over Fast DDS");
  const app::NodeFlags& node = command.node;
  app::AgentNodeOptions served;
  served.add_to(command.cli, "the agent (as the game names it)",
                "output folder: the policy goes to OUT/policies/llp_<agent>.tdp", "an observation");
  std::string llp, policy_out, wrong_qos;
  command.cli.add_option("--llp", llp, "pretrained LLP policy file")->required();
  command.cli.add_option("--policy-out", policy_out, "where to save the policy (instead of OUT/policies/...)");
  // Test aid: empty group name hides it from --help (docs/protocol.md, "What does not match").
  command.cli.add_option("--wrong-qos", wrong_qos, "test aid: one of reliability, durability, partition, type")
      ->group("");

  return command.run(argc, argv, [&] {
    if (!node.secure.empty())
      throw std::invalid_argument("--secure: tdswitch-controller-fastdds has no DDS Security; use tdswitch-controller");
    if (!node.dds_config.empty())
      throw std::invalid_argument("--dds-config " + node.dds_config +
                                  ": a Cyclone DDS XML file; tdswitch-controller-fastdds configures Fast DDS itself "
                                  "(UDPv4 on 127.0.0.1, docs/protocol.md)");
    const auto wrong = deploy::fastdds::parse_wrong_qos(wrong_qos);
    const app::Config config = node.assemble("a deployed node");
    validate_name("run id", node.run);
    validate_name("agent", served.agent);
    if (!node.cpus.empty()) runtime::pin_process_to(runtime::parse_cpu_list(node.cpus));
    if (node.sched == "batch" || (node.sched == "auto" && !node.realtime())) runtime::use_batch_scheduling();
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
      if (node.resume_from >= episodes) {
        std::filesystem::create_directories(policy_path.parent_path().empty() ? "." : policy_path.parent_path());
        facl::write_policy_file(policy_path, app::llp_file(agents, {served.agent}, setup.llp_kind()));
        app::write_node_summary(served.out, role, node.run, "complete", deploy::DropCounters{}.to_json());
        return app::kExitOk;
      }
    } else if (checkpoints) {
      checkpoints->episode_done(0, state_of());
    }

    deploy::fastdds::install_signal_handlers();
    deploy::fastdds::FastDdsControllerNode controller(
        {node.run, node.domain, served.agent, command.tool, node.realtime(), app::game_period(setup, config),
         node.startup_timeout(), served.idle_timeout_s, episodes, setup.game->observation_size(),
         config.flag("deploy.deadline_qos"), wrong},
        agents[0]);
    if (node.resume_from >= 0) controller.protocol().resume_after(node.resume_from);
    if (checkpoints) controller.protocol().on_reported([&](int e) { checkpoints->episode_done(e, state_of()); });
    const auto summary = [&](const char* status) {
      if (checkpoints && std::string(status) != "complete") checkpoints->save_last();
      if (!served.out.empty())
        app::write_node_summary(served.out, role, node.run, status, controller.protocol().drops().to_json());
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
