#include "launch/node_app.hpp"

#include <stdexcept>

#include "assembly/cli.hpp"
#include "deploy/drop_counters.hpp"
#include "experiments/run_output.hpp"

namespace tdswitch::launch {

using assembly::kExitOk;
using assembly::kExitSignal;
using experiments::CheckpointIdentity;

LearnerNode::LearnerNode(LearnerNodeOptions options, Learner learner)
    : options_(std::move(options)), learner_(std::move(learner)) {
  if (options_.out.empty() && options_.resume_from >= 0) throw std::invalid_argument("--resume-from needs --out");
  if (!options_.out.empty())
    checkpoints_.emplace(options_.out,
                         CheckpointIdentity{options_.experiment, options_.config_hash, options_.role.to_string()},
                         options_.checkpoint_every, options_.episodes);
}

void LearnerNode::start() {
  if (options_.resume_from < 0) {
    if (checkpoints_) checkpoints_->episode_done(0, learner_.save_state());
    return;
  }
  const std::string state = checkpoints_->load(options_.resume_from);
  facl::StateReader in(state,
                       options_.role.to_string() + " checkpoint of episode " + std::to_string(options_.resume_from));
  learner_.load_state(in);
  in.expect_end();
}

int LearnerNode::finish_without_node() {
  learner_.save_policy();
  summarise("complete", deploy::DropCounters{}.to_json());
  return kExitOk;
}

void LearnerNode::episode_done(int episode) {
  if (checkpoints_) checkpoints_->episode_done(episode, learner_.save_state());
}

int LearnerNode::run(DeployedNode& node) {
  if (node.configure() == deploy::NodeResult::kInterrupted) return kExitSignal;
  deploy::NodeResult result;
  try {
    result = node.run();
    // The last samples acknowledged (an error otherwise, which fails the node like one in run()).
    if (result == deploy::NodeResult::kDone) node.shutdown();
  } catch (const std::exception& e) {
    summarise("failed", node.drops(), e.what());
    throw;
  } catch (...) {
    summarise("failed", node.drops(), "unknown error");
    throw;
  }
  if (result == deploy::NodeResult::kInterrupted) {
    summarise("interrupted", node.drops());
    return kExitSignal;
  }
  summarise("complete", node.drops());
  learner_.save_policy();
  return kExitOk;
}

void LearnerNode::summarise(const std::string& status, const nlohmann::json& dropped, const std::string& error) {
  // Stopped early (a signal, a lost peer): the state as of the last complete episode.
  if (checkpoints_ && status != "complete") checkpoints_->save_last();
  if (!options_.out.empty())
    experiments::write_node_summary(options_.out, options_.role.to_string(), options_.run, status, dropped, error);
}

}  // namespace tdswitch::launch
