#pragma once
// What a learning node's application does around its node, once for tdswitch-controller,
// -controller-fastdds and -switch (launch/controller_app, launch/switch_app):
//   - resumes the learner from the checkpoint of the episode the launcher chose (--resume-from),
//     or writes episode 0's;
//   - checkpoints it after every episode (OUT/checkpoints/<role>/), and, when the node stops early
//     (a signal, a lost peer), the last complete episode;
//   - writes OUT/nodes/<role>.json however run() ends: complete, interrupted, or failed with the error;
//   - saves the policy after the last episode.
// No DDS: the node comes in as a DeployedNode, so that tests drive the sequence with fakes.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "deploy/node_result.hpp"
#include "experiments/checkpoints.hpp"
#include "facl/checkpoint.hpp"
#include "messages/role.hpp"

namespace tdswitch::launch {

// A deployed node as its application drives it: deploy's ControllerNode, SwitchNode and
// FastDdsControllerNode through NodeAdapter; fakes in tests.
class DeployedNode {
 public:
  virtual ~DeployedNode() = default;
  virtual deploy::NodeResult configure() = 0;
  virtual deploy::NodeResult run() = 0;
  virtual void shutdown() = 0;
  virtual nlohmann::json drops() const = 0;  // the samples dropped, per reason
};

template <class Node>
class NodeAdapter final : public DeployedNode {
 public:
  template <class... Args>
  explicit NodeAdapter(Args&&... args) : node_(std::forward<Args>(args)...) {}
  deploy::NodeResult configure() override { return node_.configure(); }
  deploy::NodeResult run() override { return node_.run(); }
  void shutdown() override { node_.shutdown(); }
  nlohmann::json drops() const override {
    if constexpr (requires { node_.drops(); }) return node_.drops().to_json();
    else return node_.protocol().drops().to_json();  // the controllers count them in their protocol
  }
  Node& node() { return node_; }

 private:
  Node node_;
};

// What the node learns with.
struct Learner {
  std::function<std::string()> save_state;  // for a checkpoint
  std::function<void(facl::StateReader&)> load_state;
  std::function<void()> save_policy;  // after the last episode
};

struct LearnerNodeOptions {
  msg::Role role = msg::Role::plant();
  std::string run;
  std::string experiment;
  std::filesystem::path out;  // empty: no checkpoints, no OUT/nodes/<role>.json
  std::string config_hash;
  int checkpoint_every = 20;
  int resume_from = -1;  // >= 0: the episode whose checkpoint to start from
  int episodes = 0;
};

class LearnerNode final {
 public:
  // std::invalid_argument when resume_from is given without out.
  LearnerNode(LearnerNodeOptions options, Learner learner);

  // Loads the checkpoint of resume_from, or writes episode 0's. Throws CheckpointError.
  void start();
  // Resumed after the last episode: nothing to play. The policy as of the end and the summary
  // "complete", without a node (its peers do the same; none waits for another).
  bool nothing_to_play() const { return options_.resume_from >= options_.episodes; }
  int finish_without_node();
  // The node's hook: the learner's state after `episode`, for the checkpoints.
  void episode_done(int episode);
  bool checkpointed() const { return checkpoints_.has_value(); }

  // configure(), run(), shutdown() with the summary and the checkpoint on a stop, then the policy.
  // kExitOk when the run completed, kExitSignal when a signal stopped it; rethrows run()'s error.
  int run(DeployedNode& node);

 private:
  void summarise(const std::string& status, const nlohmann::json& dropped, const std::string& error = "");
  LearnerNodeOptions options_;
  Learner learner_;
  std::optional<experiments::NodeCheckpoints> checkpoints_;
};

}  // namespace tdswitch::launch
