#pragma once
// The episode driver's ports in one process: they call the LLP agents and learning switches
// directly. This is the fast path that trains for tens of thousands of episodes.
#include <optional>
#include <span>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "plant/ports.hpp"
#include "switch/learning_switch.hpp"

namespace tdswitch::app {

class InProcessAgents final : public plant::AgentPort {
 public:
  InProcessAgents(std::vector<controllers::LlpAgent>& agents, int observation_size)
      : agents_(agents), observation_size_(static_cast<size_t>(observation_size)) {}

  // At every scheduled environment change, restore each agent's actor and critic to these weights.
  void reset_at_changes(std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> weights) {
    reset_weights_ = std::move(weights);
  }

  void start_episode(const plant::EpisodeStart& start) override {
    for (size_t a = 0; a < agents_.size(); ++a) {
      if (start.environment_changed && !reset_weights_.empty()) {
        agents_[a].policy().actor() = reset_weights_[a].first;
        agents_[a].policy().critic() = reset_weights_[a].second;
      }
      agents_[a].start_episode(start.learning[a] != 0);
    }
  }

  void exchange(const plant::StepMessage& m, std::span<double> actions) override {
    for (size_t a = 0; a < agents_.size(); ++a)
      actions[a] = agents_[a].observe(m.observations.subspan(a * observation_size_, observation_size_),
                                      m.rewards[a], m.status);
  }

  void finish_episode(int, std::span<facl::TdSummary> td) override {
    for (size_t a = 0; a < agents_.size(); ++a) td[a] = agents_[a].td_summary();
  }

 private:
  std::vector<controllers::LlpAgent>& agents_;
  size_t observation_size_;
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> reset_weights_;
};

// switch.mode: learned (one HLP per agent decides), off (never learn), on (always learn).
class InProcessSwitches final : public plant::SwitchPort {
 public:
  // Fixed mode: every agent's learning is `learning_on` in every episode; the rewards (18) an HLP
  // would have received are still reported, for comparison.
  InProcessSwitches(int agents, bool learning_on, const learning_switch::SwitchParams& reward)
      : fixed_(learning_on), reward_(reward), agents_(agents) {}
  // Learned mode: switches[a] decides for agent a.
  explicit InProcessSwitches(std::vector<learning_switch::LearningSwitch>& switches)
      : switches_(&switches), agents_(static_cast<int>(switches.size())) {}

  void first_decisions(std::span<plant::SwitchDecision> next) override {
    for (int a = 0; a < agents_; ++a) {
      if (switches_) {
        const auto d = (*switches_)[a].first_decision();
        next[a] = {d.learning_on, d.output};
      } else {
        next[a] = {*fixed_, 0.0};
      }
    }
  }

  void decide(const plant::SwitchInput& in, std::span<double> rewards, std::span<plant::SwitchDecision> next) override {
    for (int a = 0; a < agents_; ++a) {
      if (switches_) {
        const auto step = (*switches_)[a].after_episode(in.td[a], in.period_ends);
        rewards[a] = step.reward;
        next[a] = {step.next.learning_on, step.next.output};
      } else {
        rewards[a] = learning_switch::switch_reward(in.td[a], in.learning[a] != 0, reward_);
        next[a] = {*fixed_, 0.0};
      }
    }
  }

 private:
  std::vector<learning_switch::LearningSwitch>* switches_ = nullptr;
  std::optional<bool> fixed_;
  learning_switch::SwitchParams reward_;
  int agents_;
};

}  // namespace tdswitch::app
