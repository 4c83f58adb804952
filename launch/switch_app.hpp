#pragma once
// tdswitch-switch's application: the switch of one agent (or, with switch.scope=team, of the
// team), switch.mode's SwitchPolicy built as in-process (learning_switch::make_switch_policy: the learned one
// loads --hlp, rng stream "hlp/<unit>"; the calibrated modes calibrate on --llp), behind the node its factory makes (deploy's SwitchNode; a fake in
// tests). Whether the next episode starts a scheduled change it computes from the same schedule as
// the plant. Resumes, checkpoints and summarises as launch/node_app says; a learned switch saves
// OUT/policies/hlp_<unit>.tdp after the last episode.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "launch/node_app.hpp"
#include "launch/node_flags.hpp"
#include "plant/environment.hpp"
#include "switch/switch_policy.hpp"
#include "switch/team.hpp"

namespace tdswitch::launch {

// What the switch's node is made from.
struct SwitchNodeSpec {
  learning_switch::SwitchPolicy& policy;  // checkpoints its state after every episode
  const plant::EnvironmentSchedule& schedule;
  std::vector<std::string> served;  // the agents it decides for
  std::vector<std::string> agents;  // every agent of the game
  int episodes = 0;
  learning_switch::TeamCombine combine{};
  int resume_after = 0;  // > 0: resumed from this episode's checkpoint
};
using SwitchNodeFactory = std::function<std::unique_ptr<DeployedNode>(const SwitchNodeSpec&)>;

class SwitchApp final {
 public:
  // `config`: the run's, from NodeOptions::make_config. `hlp`: the trained HLP (switch.mode=learned);
  // `llp`: the run's LLP, for the modes calibrated on it (empty: not given).
  SwitchApp(const NodeFlags& flags, const AgentNodeOptions& served, std::string hlp, std::string llp,
            const assembly::Config& config);
  // The process's exit code: kExitOk, or kExitSignal when stopped; rethrows the node's error.
  int run(const SwitchNodeFactory& make_node);

 private:
  const NodeFlags& flags_;
  const AgentNodeOptions& served_;
  std::string hlp_, llp_;
  const assembly::Config& config_;
};

}  // namespace tdswitch::launch
