#pragma once
// tdswitch-controller's application (and tdswitch-controller-fastdds'): one agent's LLP, built as
// the in-process agent is (assembly::make_agents, rng stream "llp/<agent>", the pretrained --llp), behind
// the node its factory makes (a Cyclone or a Fast DDS ControllerNode; a fake in tests). Resumes,
// checkpoints and summarises as launch/node_app says; after the last episode it saves the policy
// (OUT/policies/llp_<agent>.tdp or --policy-out, atomically) and prints the span review and drops.
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "assembly/config.hpp"
#include "controllers/llp_agent.hpp"
#include "launch/node_app.hpp"
#include "launch/node_flags.hpp"

namespace tdswitch::launch {

// What the controller's node is made from.
struct ControllerNodeSpec {
  controllers::LlpAgent& agent;
  std::chrono::nanoseconds period;  // the game's dt
  int episodes = 0;
  int observation_size = 0;
  bool deadline_qos = false;
  int resume_after = -1;  // >= 0: the protocol resumes after this episode
  std::function<void(int)> on_reported;  // after each episode's report (the checkpoints); may be empty
};
using ControllerNodeFactory = std::function<std::unique_ptr<DeployedNode>(const ControllerNodeSpec&)>;

// A ControllerNode (Cyclone or Fast DDS: both carry a ControllerProtocol) with the spec's hooks set.
template <class Node, class Options>
std::unique_ptr<DeployedNode> make_controller_node(Options options, const ControllerNodeSpec& spec) {
  auto made = std::make_unique<NodeAdapter<Node>>(std::move(options), spec.agent);
  if (spec.resume_after >= 0) made->node().protocol().resume_after(spec.resume_after);
  if (spec.on_reported) made->node().protocol().on_reported(spec.on_reported);
  return made;
}

struct ControllerFiles {
  std::string llp;         // the pretrained LLP (required)
  std::string policy_out;  // empty: OUT/policies/llp_<agent>.tdp
};

class ControllerApp final {
 public:
  // `config`: the run's, from NodeOptions::make_config. Throws std::invalid_argument for an agent
  // the game does not have, or without --out and --policy-out.
  ControllerApp(const char* tool, const NodeFlags& flags, const AgentNodeOptions& served, ControllerFiles files,
                const assembly::Config& config);
  // The process's exit code: kExitOk, or kExitSignal when stopped; rethrows the node's error.
  int run(const ControllerNodeFactory& make_node);

 private:
  void print_last_words(const DeployedNode& node, const controllers::LlpAgent& agent) const;
  const char* tool_;
  const NodeFlags& flags_;
  const AgentNodeOptions& served_;
  ControllerFiles files_;
  const assembly::Config& config_;
};

}  // namespace tdswitch::launch
