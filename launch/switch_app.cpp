#include "launch/switch_app.hpp"

#include <algorithm>
#include <filesystem>

#include "assembly/parameters.hpp"
#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "experiments/run_output.hpp"
#include "facl/policy_file.hpp"
#include "experiments/experiment_switches.hpp"
#include "launch/node_setup.hpp"

namespace tdswitch::launch {

using assembly::Config;
using assembly::GameSetup;
using assembly::read_parameters;

namespace {

// The switch policy, counting its episodes: after each decision its state goes to the learner's
// checkpoints (the node calls after_episode once per episode, in order).
class CheckpointedSwitch final : public learning_switch::SwitchPolicy {
 public:
  CheckpointedSwitch(learning_switch::SwitchPolicy& inner, LearnerNode& learner, int episode)
      : inner_(inner), learner_(learner), episode_(episode) {}
  learning_switch::Decision first_decision() override { return inner_.first_decision(); }
  learning_switch::SwitchStep after_episode(const learning_switch::EpisodeSummary& episode, bool period_ends) override {
    const auto step = inner_.after_episode(episode, period_ends);
    learner_.episode_done(++episode_);
    return step;
  }

 private:
  learning_switch::SwitchPolicy& inner_;
  LearnerNode& learner_;
  int episode_;
};

struct SwitchPolicyFor {
  std::unique_ptr<learning_switch::SwitchPolicy> policy;
  learning_switch::LearningSwitch* learned = nullptr;  // the policy, when switch.mode=learned
  learning_switch::SwitchParams params;  // as the switch reports its reward (and saves its HLP)
};

// switch.mode's policy for `unit`, built as the in-process deployment builds it
// (experiments/experiment_switches, the mode table's factory): `hlp` for the learned switch (rng
// stream "hlp/<unit>"), `llp` (the run's LLP file) for the modes calibrated on the LLP; the oracle
// is told the schedule's changes by the node. Throws std::invalid_argument naming what is missing.
SwitchPolicyFor make_switch_policy(const Config& config, const GameSetup& setup, const std::string& unit,
                                   const std::string& hlp, const std::string& llp) {
  experiments::require_switch_policy_files(config, hlp, llp);
  const std::uint64_t seed = read_parameters(config).experiment.seed;
  const auto names = setup.game->agent_names();
  // The switch node itself calibrates on the LLP file, with calibrate_llp as the in-process run
  // does: the calibration is a function of the LLP and the configuration alone (its own seed), so
  // the numbers are the same bits without a file format to carry them.
  std::vector<controllers::LlpAgent> agents;
  if (experiments::switch_calibrates_on_llp(config)) {
    agents = assembly::make_agents(setup, names, seed);
    assembly::load_llp(agents, names, llp, setup.llp_kind());
  }
  const auto hlp_path = hlp.empty() ? std::nullopt : std::optional<std::filesystem::path>(hlp);
  experiments::RunSwitches made = experiments::deployed_switches(setup, config, {unit}, agents, hlp_path, seed);
  SwitchPolicyFor out;
  out.policy = std::move(made.policies[0]);
  out.learned = made.learned.empty() ? nullptr : made.learned[0];
  out.params = made.params;
  return out;
}

}  // namespace

SwitchApp::SwitchApp(const NodeFlags& flags, const AgentNodeOptions& served, std::string hlp, std::string llp,
                     const Config& config)
    : flags_(flags), served_(served), hlp_(std::move(hlp)), llp_(std::move(llp)), config_(config) {}

int SwitchApp::run(const SwitchNodeFactory& make_node) {
  const GameSetup setup = assembly::make_game_setup(config_.game(), config_);
  const auto& names = setup.game->agent_names();
  require_switch_unit(config_, names, served_.agent);
  const assembly::Parameters parameters = read_parameters(config_);
  const int episodes = parameters.episodes.deploy;
  SwitchPolicyFor policy = make_switch_policy(config_, setup, served_.agent, hlp_, llp_);
  const auto schedule = assembly::make_schedule(setup, config_, setup.deploy_schedule, episodes,
                                                parameters.experiment.env_change_every);
  const auto save_policy = [&] {
    if (policy.learned == nullptr || served_.out.empty()) return;  // only a learned switch has a policy file
    const std::filesystem::path dir = std::filesystem::path(served_.out) / "policies";
    std::filesystem::create_directories(dir);
    facl::write_policy_file(dir / ("hlp_" + served_.agent + ".tdp"),
                            assembly::hlp_file({policy.learned}, {served_.agent}, policy.params, setup.hlp_kind()));
  };
  LearnerNode learner({.role = msg::Role::switch_unit(served_.agent),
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
                             policy.policy->save_state(w);
                             return w.bytes();
                           },
                       .load_state = [&](facl::StateReader& in) { policy.policy->load_state(in); },
                       .save_policy = save_policy});
  learner.start();
  if (learner.nothing_to_play()) return learner.finish_without_node();

  const int resume_after = std::max(0, flags_.resume_from);
  CheckpointedSwitch checkpointed(*policy.policy, learner, resume_after);
  const auto node = make_node({.policy = checkpointed,
                               .schedule = schedule,
                               .served = served_.agent == "team" ? names : std::vector<std::string>{served_.agent},
                               .agents = names,
                               .episodes = episodes,
                               .combine = assembly::team_combine_from(config_),
                               .resume_after = resume_after});
  return learner.run(*node);
}

}  // namespace tdswitch::launch
