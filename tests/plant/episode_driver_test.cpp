// EpisodeDriver (Algorithm 1) against a scripted game and recording ports: the order of the calls,
// the StepStatus of each exchange, what the switches are told, and the success window.
#include "plant/episode_driver.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tdswitch::plant {
namespace {

// Two agents, one input each. Episode e lasts `lengths[e-1]` steps and ends terminal when e is odd,
// by timeout when even; agent 0 succeeds in the episodes listed in `wins`. Observation = step
// number; reward = the agent's last action, so that the driver's loop can be read off the record.
class ScriptedGame final : public Game {
 public:
  ScriptedGame(std::vector<int> lengths, std::vector<int> wins) : lengths_(std::move(lengths)), wins_(std::move(wins)) {}
  const std::vector<std::string>& agent_names() const override { return names_; }
  int observation_size() const override { return 1; }
  int max_steps() const override { return 100; }
  std::vector<ParameterRange> environment_ranges() const override { return {{"mass", 0.5, 2.0}}; }
  void reset(const Environment& env, facl::Rng&, std::span<double> observations) override {
    ++episode_;
    step_ = 0;
    last_mass = env.get("mass");
    observations[0] = observations[1] = 0.0;
  }
  StepResult step(std::span<const double> actions, std::span<double> observations, std::span<double> rewards) override {
    ++step_;
    observations[0] = observations[1] = step_;
    rewards[0] = actions[0];
    rewards[1] = actions[1];
    if (step_ < lengths_[static_cast<size_t>(episode_ - 1)]) return {};
    const bool win = std::find(wins_.begin(), wins_.end(), episode_) != wins_.end();
    return {win ? Outcome::kSuccess : Outcome::kTimeout, episode_ % 2 == 1};
  }
  bool succeeded(int agent, Outcome outcome) const override { return agent == 0 && outcome == Outcome::kSuccess; }
  double last_mass = 0.0;

 private:
  std::vector<std::string> names_{"a", "b"};
  std::vector<int> lengths_, wins_;
  int episode_ = 0;
  int step_ = 0;
};

struct Exchange {
  int episode, step;
  StepStatus status;
};

class RecordingPorts final : public AgentPort, public SwitchPort {
 public:
  void start_episode(const EpisodeStart& s) override {
    calls.push_back("start " + std::to_string(s.episode));
    learning.push_back({s.learning.begin(), s.learning.end()});
    changed.push_back(s.environment_changed);
  }
  void exchange(const StepMessage& m, std::span<double> actions) override {
    exchanges.push_back({m.episode, m.step, m.status});
    if (m.status == StepStatus::kFirst) {
      EXPECT_EQ(m.rewards[0], 0.0);  // no transition yet
    } else {
      EXPECT_EQ(m.rewards[0], 0.5);  // the action sent last step
    }
    actions[0] = actions[1] = 0.5;
  }
  void finish_episode(int episode, std::span<facl::TdSummary> td) override {
    calls.push_back("finish " + std::to_string(episode));
    for (auto& t : td) t = {static_cast<double>(episode), 1.0, 3};
  }
  void first_decisions(std::span<SwitchDecision> next) override {
    calls.push_back("first");
    for (auto& d : next) d = {true, 0.25};
  }
  void decide(const SwitchInput& in, std::span<double> rewards, std::span<SwitchDecision> next) override {
    calls.push_back("decide " + std::to_string(in.episode));
    EXPECT_EQ(in.td[0].mean, in.episode);
    period_ends.push_back(in.period_ends);
    for (auto& r : rewards) r = -1.0;
    for (auto& d : next) d = {in.episode % 2 == 0, 0.75};  // on after even episodes
  }
  std::vector<std::string> calls;
  std::vector<Exchange> exchanges;
  std::vector<std::vector<std::uint8_t>> learning;
  std::vector<bool> changed, period_ends;
};

EnvironmentSchedule schedule() {
  return EnvironmentSchedule::fixed(Environment({{"mass", 1.0}}), {{3, {{"mass", 2.0}}}});
}

TEST(EpisodeDriver, CallsThePortsInAlgorithm1sOrder) {
  ScriptedGame game({2, 1, 1}, {});
  RecordingPorts ports;
  const auto s = schedule();
  EpisodeDriver driver(game, s, ports, ports, 7);
  driver.play_episode();
  driver.play_episode();
  EXPECT_EQ(ports.calls, (std::vector<std::string>{"first", "start 1", "finish 1", "decide 1", "start 2", "finish 2",
                                                   "decide 2"}));
  EXPECT_EQ(driver.episodes_played(), 2);
  EXPECT_EQ(driver.agent_steps(), (2 + 1) * 2);
}

TEST(EpisodeDriver, StepStatusGoesFirstRunningThenTerminalOrTimeout) {
  ScriptedGame game({3, 2}, {});
  RecordingPorts ports;
  const auto s = schedule();
  EpisodeDriver driver(game, s, ports, ports, 7);
  driver.play_episode();  // odd: terminal
  driver.play_episode();  // even: timeout
  const std::vector<std::tuple<int, int, StepStatus>> want{
      {1, 0, StepStatus::kFirst}, {1, 1, StepStatus::kRunning}, {1, 2, StepStatus::kRunning},
      {1, 3, StepStatus::kTerminal}, {2, 0, StepStatus::kFirst}, {2, 1, StepStatus::kRunning},
      {2, 2, StepStatus::kTimeout}};
  ASSERT_EQ(ports.exchanges.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(ports.exchanges[i].episode, std::get<0>(want[i])) << i;
    EXPECT_EQ(ports.exchanges[i].step, std::get<1>(want[i])) << i;
    EXPECT_EQ(ports.exchanges[i].status, std::get<2>(want[i])) << i;
  }
}

TEST(EpisodeDriver, DecisionsDecideTheNextEpisodeAndTheScheduleIsAnnounced) {
  ScriptedGame game({1, 1, 1, 1}, {});
  RecordingPorts ports;
  const auto s = schedule();
  EpisodeDriver driver(game, s, ports, ports, 7);
  std::vector<EpisodeRecord> records;
  for (int e = 0; e < 4; ++e) records.push_back(driver.play_episode()[0]);
  // first_decisions: on; after episode 1 (odd): off; after 2: on; after 3: off.
  EXPECT_EQ(ports.learning, (std::vector<std::vector<std::uint8_t>>{{1, 1}, {0, 0}, {1, 1}, {0, 0}}));
  EXPECT_EQ(ports.changed, (std::vector<bool>{false, false, true, false}));  // the change at episode 3
  EXPECT_EQ(ports.period_ends, (std::vector<bool>{false, true, false, false}));  // the next one changes
  EXPECT_EQ(game.last_mass, 2.0);
  EXPECT_EQ(records[0].hlp_output, 0.25);  // the decision behind episode 1
  EXPECT_EQ(records[1].hlp_output, 0.75);
  EXPECT_EQ(records[0].hlp_reward, -1.0);
  EXPECT_EQ(records[2].td.mean, 3.0);
  EXPECT_DOUBLE_EQ(records[0].episode_return, 0.5);
}

TEST(EpisodeDriver, SuccessRatioIsOverTheLastHundredEpisodes) {
  std::vector<int> lengths(kSuccessWindow + 50, 1), wins;
  for (int e = 1; e <= kSuccessWindow; ++e) wins.push_back(e);  // the first 100 won, the next 50 not
  ScriptedGame game(lengths, wins);
  RecordingPorts ports;
  const auto s = EnvironmentSchedule::fixed(Environment({{"mass", 1.0}}), {});
  EpisodeDriver driver(game, s, ports, ports, 7);
  EpisodeRecord last0, last1;
  for (int e = 1; e <= kSuccessWindow + 50; ++e) {
    const auto r = driver.play_episode();
    last0 = r[0];
    last1 = r[1];
    if (e == 10) {
      EXPECT_DOUBLE_EQ(last0.success_ratio, 1.0);  // fewer than 100 so far: all of them
    }
  }
  EXPECT_FALSE(last0.success);
  EXPECT_DOUBLE_EQ(last0.success_ratio, 0.5);  // episodes 51-150: 50 wins
  EXPECT_DOUBLE_EQ(last1.success_ratio, 0.0);  // agent 1 never counts a success
}

}  // namespace
}  // namespace tdswitch::plant
