#include "launch/controller_app.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "assembly/parameters.hpp"
#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "experiments/run_output.hpp"
#include "facl/policy_file.hpp"
#include "launch/node_setup.hpp"

namespace tdswitch::launch {

using assembly::GameSetup;
using assembly::LearningPhase;
using assembly::make_game_setup;

namespace {

std::filesystem::path policy_path(const AgentNodeOptions& served, const ControllerFiles& files) {
  if (!files.policy_out.empty()) return files.policy_out;
  return std::filesystem::path(served.out) / "policies" / ("llp_" + served.agent + ".tdp");
}

// DropCounters::total() from its JSON: every count (the writers' roles are no count).
std::uint64_t dropped_total(const nlohmann::json& drops) {
  std::uint64_t total = 0;
  for (const auto& [reason, count] : drops.items())
    if (count.is_number_unsigned()) total += count.get<std::uint64_t>();
  return total;
}

}  // namespace

ControllerApp::ControllerApp(const char* tool, const NodeFlags& flags, const AgentNodeOptions& served,
                             ControllerFiles files, const assembly::Config& config)
    : tool_(tool), flags_(flags), served_(served), files_(std::move(files)), config_(config) {}

int ControllerApp::run(const ControllerNodeFactory& make_node) {
  const GameSetup setup = make_game_setup(config_.game(), config_, LearningPhase::kDeployment);
  require_agent(setup, served_.agent);
  if (served_.out.empty() && files_.policy_out.empty()) throw std::invalid_argument("give --out or --policy-out");
  const assembly::Parameters parameters = assembly::read_parameters(config_);
  std::vector<controllers::LlpAgent> agents = assembly::make_agents(setup, {served_.agent}, parameters.experiment.seed);
  assembly::load_llp(agents, {served_.agent}, files_.llp, setup.llp_kind());
  controllers::LlpAgent& agent = agents[0];
  const int episodes = parameters.episodes.deploy;
  const auto save = [&] {
    const std::filesystem::path path = policy_path(served_, files_);
    std::filesystem::create_directories(path.parent_path().empty() ? "." : path.parent_path());
    facl::write_policy_file(path, assembly::llp_file(agents, {served_.agent}, setup.llp_kind()));
  };
  LearnerNode learner({.role = msg::Role::controller(served_.agent),
                       .run = flags_.run,
                       .experiment = flags_.experiment,
                       .out = served_.out,
                       .config_hash = experiments::config_hash(config_.to_yaml()),
                       .checkpoint_every = flags_.checkpoint_every,
                       .resume_from = flags_.resume_from,
                       .episodes = episodes},
                      {.save_state =
                           [&] {
                             facl::StateWriter w;
                             agent.save_state(w);
                             return w.bytes();
                           },
                       .load_state = [&](facl::StateReader& in) { agent.load_state(in); },
                       .save_policy = save});
  learner.start();
  if (learner.nothing_to_play()) return learner.finish_without_node();

  std::function<void(int)> on_reported;
  if (learner.checkpointed()) on_reported = [&](int e) { learner.episode_done(e); };
  const auto node = make_node({.agent = agent,
                               .period = game_period(setup, config_),
                               .episodes = episodes,
                               .observation_size = setup.game->observation_size(),
                               .deadline_qos = parameters.deploy.deadline_qos,
                               .resume_after = flags_.resume_from,
                               .on_reported = on_reported});
  const int code = learner.run(*node);
  if (code == assembly::kExitOk) print_last_words(*node, agent);
  return code;
}

// A controller's last words: its LLP's learning spans, when the span review is on, and its drops.
void ControllerApp::print_last_words(const DeployedNode& node, const controllers::LlpAgent& agent) const {
  if (const auto& r = agent.review(); r.enabled())
    std::fprintf(stderr, "%s: learning spans reviewed: %lld kept, %lld undone\n", tool_, static_cast<long long>(r.kept()),
                 static_cast<long long>(r.undone()));
  const nlohmann::json drops = node.drops();
  if (const auto dropped = dropped_total(drops); dropped > 0)
    std::fprintf(stderr, "%s: dropped %llu samples (%s)\n", tool_, static_cast<unsigned long long>(dropped),
                 drops.dump().c_str());
}

}  // namespace tdswitch::launch
