#pragma once
// Algorithm 1: plays episodes of a game against the agent and switch ports. Each episode: take the
// environment in force, tell the agents whether they learn, exchange observations and actions until
// the episode ends, collect the TD statistics, let the switches decide about the next episode.
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "facl/checkpoint.hpp"
#include "facl/random.hpp"
#include "plant/environment.hpp"
#include "plant/game.hpp"
#include "plant/ports.hpp"

namespace tdswitch::plant {

inline constexpr int kSuccessWindow = 100;

// One row of episodes.csv: one episode of one agent.
struct EpisodeRecord {
  int episode = 0;
  int agent = 0;
  bool learning_on = false;
  facl::TdSummary td;
  double episode_return = 0.0;
  int steps = 0;
  Outcome outcome = Outcome::kRunning;
  bool success = false;
  double success_ratio = 0.0;  // over the last kSuccessWindow episodes (fewer at the start)
  const Environment* environment = nullptr;
  double hlp_output = 0.0;
  double hlp_reward = 0.0;
};

class EpisodeDriver final {
 public:
  EpisodeDriver(Game& game, const EnvironmentSchedule& schedule, AgentPort& agents, SwitchPort& switches,
                std::uint64_t plant_seed);

  // Plays the next episode (the first call plays episode 1); returns one record per agent, valid
  // until the next call.
  std::span<const EpisodeRecord> play_episode();

  // Between episodes, for a checkpoint: the episode count, the plant's random stream, the
  // decisions for the next episode and the success windows. A driver loaded with a state continues
  // exactly as the one that saved it (the schedule is a function of the config, not state).
  void save_state(facl::StateWriter& out) const;
  void load_state(facl::StateReader& in);

  int episodes_played() const { return episode_; }
  std::int64_t agent_steps() const { return agent_steps_; }

 private:
  Game& game_;
  const EnvironmentSchedule& schedule_;
  AgentPort& agents_;
  SwitchPort& switches_;
  facl::Rng rng_;
  int episode_ = 0;
  std::int64_t agent_steps_ = 0;

  std::vector<double> observations_;
  std::vector<double> rewards_;
  std::vector<double> zero_rewards_;
  std::vector<double> actions_;
  std::vector<double> returns_;
  std::vector<std::uint8_t> learning_;
  std::vector<msg::AgentResult> results_;
  std::vector<SwitchDecision> decisions_;
  std::vector<double> switch_rewards_;
  std::vector<facl::TdSummary> td_;
  std::vector<std::deque<std::uint8_t>> recent_success_;
  std::vector<int> success_count_;
  std::vector<EpisodeRecord> records_;
};

}  // namespace tdswitch::plant
