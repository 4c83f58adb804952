#include "plant/episode_driver.hpp"

namespace tdswitch::plant {

EpisodeDriver::EpisodeDriver(Game& game, const EnvironmentSchedule& schedule, AgentPort& agents,
                             SwitchPort& switches, std::uint64_t plant_seed)
    : game_(game), schedule_(schedule), agents_(agents), switches_(switches), rng_(plant_seed) {
  const size_t n = static_cast<size_t>(game.agent_count());
  observations_.resize(n * static_cast<size_t>(game.observation_size()));
  rewards_.resize(n);
  zero_rewards_.assign(n, 0.0);
  actions_.resize(n);
  returns_.resize(n);
  learning_.resize(n);
  results_.resize(n);
  decisions_.resize(n);
  switch_rewards_.resize(n);
  td_.resize(n);
  recent_success_.resize(n);
  success_count_.assign(n, 0);
  records_.resize(n);
}

void EpisodeDriver::save_state(facl::StateWriter& out) const {
  out.put(static_cast<std::int32_t>(decisions_.size()));
  out.put(static_cast<std::int32_t>(episode_));
  out.put(agent_steps_);
  out.put_rng(rng_);
  for (size_t a = 0; a < decisions_.size(); ++a) {
    out.put(decisions_[a].learning_on);
    out.put(decisions_[a].output);
    out.put_bytes(std::vector<std::uint8_t>(recent_success_[a].begin(), recent_success_[a].end()));
    out.put(static_cast<std::int32_t>(success_count_[a]));
  }
}

void EpisodeDriver::load_state(facl::StateReader& in) {
  const auto agents = in.get<std::int32_t>();
  if (agents != static_cast<std::int32_t>(decisions_.size()))
    in.fail("the driver's state is for " + std::to_string(agents) + " agents, this game has " +
            std::to_string(decisions_.size()));
  episode_ = in.get<std::int32_t>();
  agent_steps_ = in.get<std::int64_t>();
  in.get_rng(rng_);
  for (size_t a = 0; a < decisions_.size(); ++a) {
    decisions_[a].learning_on = in.get<bool>();
    decisions_[a].output = in.get<double>();
    const auto window = in.get_bytes();
    recent_success_[a].assign(window.begin(), window.end());
    success_count_[a] = in.get<std::int32_t>();
  }
}

std::span<const EpisodeRecord> EpisodeDriver::play_episode() {
  const int n = game_.agent_count();
  if (episode_ == 0) switches_.first_decisions(decisions_);
  ++episode_;
  const Environment& env = schedule_.at(episode_);
  for (int a = 0; a < n; ++a) learning_[a] = decisions_[a].learning_on ? 1 : 0;
  agents_.start_episode({episode_, &env, schedule_.changes_at(episode_), learning_});

  game_.reset(env, rng_, observations_);
  std::fill(returns_.begin(), returns_.end(), 0.0);
  StepMessage message{episode_, 0, StepStatus::kFirst, observations_, zero_rewards_};
  agents_.exchange(message, actions_);
  StepResult result;
  int step = 0;
  message.rewards = rewards_;
  while (!result.over()) {  // the control loop: allocation-free
    result = game_.step(actions_, observations_, rewards_);
    ++step;
    for (int a = 0; a < n; ++a) returns_[a] += rewards_[a];
    message.step = step;
    message.status = !result.over() ? StepStatus::kRunning
                     : result.terminal ? StepStatus::kTerminal
                                       : StepStatus::kTimeout;
    agents_.exchange(message, actions_);
  }
  agent_steps_ += static_cast<std::int64_t>(step) * n;
  agents_.finish_episode(episode_, td_);

  // The records first: the switches see the episode's outcome.
  for (int a = 0; a < n; ++a) {
    const bool success = game_.succeeded(a, result.outcome);

    auto& window = recent_success_[a];
    window.push_back(success ? 1 : 0);
    success_count_[a] += success ? 1 : 0;
    if (static_cast<int>(window.size()) > kSuccessWindow) {
      success_count_[a] -= window.front();
      window.pop_front();
    }
    EpisodeRecord& r = records_[a];
    r.episode = episode_;
    r.agent = a;
    r.learning_on = learning_[a] != 0;
    r.td = td_[a];
    r.episode_return = returns_[a];
    r.steps = step;
    r.outcome = result.outcome;
    r.success = success;
    r.success_ratio = static_cast<double>(success_count_[a]) / static_cast<double>(window.size());
    r.environment = &env;
    r.hlp_output = decisions_[a].output;  // the decision behind this episode
    results_[a] = {success, r.success_ratio, r.episode_return};
  }
  const std::string_view outcome = outcome_name(result.outcome);  // names are literals: NUL-terminated
  switches_.decide({episode_, td_, learning_, results_, outcome.data(), step, schedule_.changes_at(episode_ + 1)},
                   switch_rewards_, decisions_);
  for (int a = 0; a < n; ++a) records_[a].hlp_reward = switch_rewards_[a];
  return records_;
}

}  // namespace tdswitch::plant
