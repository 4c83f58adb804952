#pragma once
// The episode driver's ports in one process: they call the LLP agents and learning switches
// directly. This is the fast path that trains for tens of thousands of episodes.
#include <functional>
#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "controllers/llp_agent.hpp"
#include "plant/ports.hpp"
#include "switch/baseline_switches.hpp"
#include "switch/learning_switch.hpp"
#include "switch/team.hpp"

namespace tdswitch::experiments {

class InProcessAgents final : public plant::AgentPort {
 public:
  InProcessAgents(std::vector<controllers::LlpAgent>& agents, int observation_size)
      : agents_(agents), observation_size_(static_cast<size_t>(observation_size)) {}

  using Weights = std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>>;  // per agent: actor, critic
  // At every scheduled environment change, restore each agent's actor and critic to a pretrained
  // set: with several sets (switch training over several LLPs), set c mod n at the c-th change, the
  // agents starting with set 0; `on_reset(set)` is told which.
  void reset_at_changes(std::vector<Weights> sets, std::function<void(size_t)> on_reset = {}) {
    reset_sets_ = std::move(sets);
    on_reset_ = std::move(on_reset);
  }

  void start_episode(const plant::EpisodeStart& start) override {
    if (start.environment_changed && !reset_sets_.empty()) {
      const size_t set = ++changes_ % reset_sets_.size();
      for (size_t a = 0; a < agents_.size(); ++a)
        agents_[a].reset_weights(reset_sets_[set][a].first, reset_sets_[set][a].second);
      if (on_reset_) on_reset_(set);
    }
    for (size_t a = 0; a < agents_.size(); ++a) agents_[a].start_episode(start.learning[a] != 0);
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
  std::vector<Weights> reset_sets_;
  std::function<void(size_t)> on_reset_;
  size_t changes_ = 0;
};

// One learning agent against a scripted opponent (evaluation in the territory): agent `learner`
// plays its LLP (greedy unless told otherwise), the other agent the scripted policy.
class AgentAgainstScript final : public plant::AgentPort {
 public:
  using Script = double (*)(std::span<const double> observation, double gain, double steer_max);
  AgentAgainstScript(controllers::LlpAgent& agent, int learner, Script script, double steer_max, int observation_size)
      : agent_(agent), learner_(learner), script_(script), steer_max_(steer_max),
        observation_size_(static_cast<size_t>(observation_size)) {}

  void start_episode(const plant::EpisodeStart& start) override { agent_.start_episode(start.learning[learner_] != 0); }
  void exchange(const plant::StepMessage& m, std::span<double> actions) override {
    for (size_t a = 0; a < actions.size(); ++a) {
      const auto obs = m.observations.subspan(a * observation_size_, observation_size_);
      actions[a] = static_cast<int>(a) == learner_ ? agent_.observe(obs, m.rewards[a], m.status)
                                                   : script_(obs, 1.0, steer_max_);
    }
  }
  void finish_episode(int, std::span<facl::TdSummary> td) override {
    for (size_t a = 0; a < td.size(); ++a) td[a] = static_cast<int>(a) == learner_ ? agent_.td_summary() : facl::TdSummary{};
  }

 private:
  controllers::LlpAgent& agent_;
  int learner_;
  Script script_;
  double steer_max_;
  size_t observation_size_;
};

// The switches: one per agent (scope agent) or one for all (scope team, fed the agents' combined
// TD statistics). Each is a SwitchPolicy: the learned HLP or a baseline.
class InProcessSwitches final : public plant::SwitchPort {
 public:
  // Scope agent: switches.size() == agents, switch a decides for agent a. Scope team: one switch.
  InProcessSwitches(std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> switches, int agents,
                    learning_switch::TeamCombine combine = learning_switch::TeamCombine::kMean)
      : switches_(std::move(switches)), agents_(agents), combine_(combine) {}

  void first_decisions(std::span<plant::SwitchDecision> next) override {
    for (size_t s = 0; s < switches_.size(); ++s) broadcast(s, switches_[s]->first_decision(), next);
  }

  // Every switch's state, in order (a checkpoint's "switches" section).
  void save_state(facl::StateWriter& out) const {
    for (const auto& s : switches_) s->save_state(out);
  }
  void load_state(facl::StateReader& in) {
    for (auto& s : switches_) s->load_state(in);
  }

  void decide(const plant::SwitchInput& in, std::span<double> rewards, std::span<plant::SwitchDecision> next) override {
    for (size_t s = 0; s < switches_.size(); ++s) {
      const facl::TdSummary td = team() ? learning_switch::combine_td(in.td, combine_) : in.td[s];
      // A team's episode succeeds when it succeeded for every agent.
      const bool success = team() ? std::all_of(in.results.begin(), in.results.end(), [](const auto& r) { return r.success; })
                                  : in.results[s].success;
      const auto step = switches_[s]->after_episode({td, success}, in.period_ends);
      for (int a = 0; a < agents_; ++a)
        if (team() || static_cast<size_t>(a) == s) rewards[a] = step.reward;
      broadcast(s, step.next, next);
    }
  }

 private:
  bool team() const { return switches_.size() == 1 && agents_ > 1; }
  void broadcast(size_t s, const learning_switch::Decision& d, std::span<plant::SwitchDecision> next) const {
    for (int a = 0; a < agents_; ++a)
      if (team() || static_cast<size_t>(a) == s) next[a] = {d.learning_on, d.output};
  }

  std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> switches_;
  int agents_;
  learning_switch::TeamCombine combine_;
};

// Fixed switches (every agent learns or none does), reporting reward (18) for comparison.
inline InProcessSwitches fixed_switches(int agents, bool learning_on, const learning_switch::SwitchParams& reward) {
  std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> s;
  for (int a = 0; a < agents; ++a) s.push_back(std::make_unique<learning_switch::FixedSwitch>(learning_on, reward));
  return InProcessSwitches(std::move(s), agents);
}

}  // namespace tdswitch::experiments
