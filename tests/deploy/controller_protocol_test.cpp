// ControllerProtocol without DDS: the answers of a deployed controller to the plant's messages.
#include "deploy/controller_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tdswitch::deploy {
namespace {

using msg::StepStatus;

// The LLP of tests/controllers/llp_agent_test.cpp, learning off: greedy actions u(0.25) = clip(2.2)
// = 1, u(0.9) = 0.12.
controllers::LlpAgent tiny_agent() {
  controllers::LlpParams p;
  p.learning.alpha = 0.5;
  p.learning.beta = 0.25;
  p.learning.gamma = 0.9;
  p.sigma = 0.9;
  controllers::LlpAgent agent(facl::RuleBase({facl::FuzzyPartition(0.0, 2.0, 3)}), p, facl::Rng(1));
  agent.policy().actor() << 3.0, -0.2, -4.0;
  agent.policy().critic() << 1.0, 2.0, 4.0;
  return agent;
}

class ControllerProtocolTest : public ::testing::Test {
 protected:
  Reply observe(int episode, int step, StepStatus status, double x, double reward = 0.0) {
    values_[0] = x;
    return protocol_.observe({episode, step, status, values_, reward});
  }
  controllers::LlpAgent agent_ = tiny_agent();
  ControllerProtocol protocol_{agent_, 1};
  std::vector<double> values_ = {0.0};
};

TEST_F(ControllerProtocolTest, AnswersEachStepAndReportsOnceWhenTheEpisodeIsOver) {
  ASSERT_TRUE(protocol_.start(1, false));
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25), Reply::kCommand);
  EXPECT_EQ(protocol_.command().step, 0);
  EXPECT_EQ(protocol_.command().action, 1.0);
  EXPECT_EQ(observe(1, 1, StepStatus::kRunning, 0.9, 0.5), Reply::kCommand);
  EXPECT_NEAR(protocol_.command().action, 0.12, 1e-15);
  EXPECT_NEAR(protocol_.command().td, 0.96, 1e-12);  // 0.5 + 0.9 V(0.9) - V(0.25)
  EXPECT_EQ(observe(1, 2, StepStatus::kTerminal, 1.5, -0.2), Reply::kCommandAndReport);
  EXPECT_EQ(protocol_.report().episode, 1);
  EXPECT_EQ(protocol_.report().steps, 2);
  EXPECT_EQ(protocol_.report().td.count, 2);
  EXPECT_FALSE(protocol_.report().learning_on);
  EXPECT_EQ(protocol_.reported(), 1);
  EXPECT_EQ(protocol_.dropped(), 0u);
}

TEST_F(ControllerProtocolTest, ARepeatedObservationIsAnsweredAgainAnOlderOneDropped) {
  protocol_.start(1, true);
  observe(1, 0, StepStatus::kFirst, 0.25);
  observe(1, 1, StepStatus::kRunning, 0.9);
  const Command before = protocol_.command();
  EXPECT_EQ(observe(1, 1, StepStatus::kRunning, 0.9), Reply::kResend);  // the plant re-sent step 1
  EXPECT_EQ(protocol_.command().step, before.step);
  EXPECT_EQ(protocol_.command().action, before.action);
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25), Reply::kDrop);  // older than the last answered
  EXPECT_EQ(protocol_.dropped(), 1u);
}

TEST_F(ControllerProtocolTest, DropsOtherEpisodesAndWrongSizesAndIgnoresOldStarts) {
  ASSERT_TRUE(protocol_.start(1, false));
  observe(1, 0, StepStatus::kFirst, 0.25);
  observe(1, 1, StepStatus::kTerminal, 0.9);
  ASSERT_TRUE(protocol_.start(2, false));
  EXPECT_FALSE(protocol_.start(2, true));  // repeated, with another flag
  EXPECT_FALSE(protocol_.start(1, true));  // older
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25), Reply::kDrop);
  const std::vector<double> two = {0.1, 0.2};
  EXPECT_EQ(protocol_.observe({2, 0, StepStatus::kFirst, two, 0.0}), Reply::kDrop);
  EXPECT_EQ(protocol_.dropped(), 3u);
  EXPECT_EQ(protocol_.drops().stale, 3u);
  EXPECT_EQ(protocol_.invalid(), 1u);  // the wrong size
}

TEST_F(ControllerProtocolTest, AFarEpisodeStartIsCountedAndLaterEpisodesStillStart) {
  ASSERT_TRUE(protocol_.start(1, false));
  EXPECT_FALSE(protocol_.start(1000000, true));  // a rogue's far episode
  EXPECT_EQ(protocol_.drops().future, 1u);
  EXPECT_EQ(protocol_.started(), 1);
  observe(1, 0, StepStatus::kFirst, 0.25);
  EXPECT_EQ(observe(1, 1, StepStatus::kTerminal, 0.9), Reply::kCommandAndReport);
  EXPECT_TRUE(protocol_.start(2, false)) << "the far start made the controller ignore the next episode";
  EXPECT_EQ(protocol_.started(), 2);
}

TEST_F(ControllerProtocolTest, AStartMidEpisodeDoesNotChangeLearning) {
  ASSERT_TRUE(protocol_.start(1, false));
  observe(1, 0, StepStatus::kFirst, 0.25);
  EXPECT_FALSE(protocol_.start(1, true));  // re-sent with learning on
  EXPECT_FALSE(protocol_.start(2, true));  // the next one, while episode 1 is still played
  EXPECT_EQ(protocol_.drops().stale, 1u);
  EXPECT_EQ(protocol_.drops().future, 1u);
  EXPECT_EQ(observe(1, 1, StepStatus::kTerminal, 0.9), Reply::kCommandAndReport);
  EXPECT_FALSE(protocol_.report().learning_on) << "learning changed mid-episode";
}

TEST_F(ControllerProtocolTest, InRealTimeALostObservationLeavesAGapThatIsAnswered) {
  ControllerProtocol realtime(agent_, 1, /*steps_may_skip=*/true);
  ASSERT_TRUE(realtime.start(1, false));
  const std::vector<double> v{0.25};
  EXPECT_EQ(realtime.observe({1, 0, StepStatus::kFirst, v, 0.0}), Reply::kCommand);
  EXPECT_EQ(realtime.observe({1, 3, StepStatus::kRunning, v, 0.0}), Reply::kCommand) << "steps 1 and 2 were lost";
  EXPECT_EQ(realtime.observe({1, 2, StepStatus::kRunning, v, 0.0}), Reply::kDrop) << "an older step after a newer one";
  EXPECT_EQ(realtime.command().step, 3);
}

TEST_F(ControllerProtocolTest, AStepThatSkipsAheadOrAFarObservationIsNotApplied) {
  ASSERT_TRUE(protocol_.start(1, false));
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25), Reply::kCommand);
  EXPECT_EQ(observe(1, 100000, StepStatus::kRunning, 0.9), Reply::kDrop);  // skips steps
  EXPECT_EQ(observe(7, 0, StepStatus::kFirst, 0.9), Reply::kDrop);         // a far episode: not deferred
  EXPECT_EQ(observe(1, 1, StepStatus::kFirst, 0.9), Reply::kDrop);         // kFirst after step 0: invalid
  EXPECT_EQ(protocol_.drops().future, 2u);
  EXPECT_EQ(protocol_.invalid(), 1u);
  EXPECT_EQ(observe(1, 1, StepStatus::kRunning, 0.9), Reply::kCommand) << "the genuine next step";
  EXPECT_EQ(protocol_.command().step, 1);
}

TEST_F(ControllerProtocolTest, AnObservationAheadOfItsEpisodeStartIsAnsweredOnceItStarts) {
  protocol_.start(1, false);
  observe(1, 0, StepStatus::kFirst, 0.25);
  observe(1, 1, StepStatus::kTerminal, 0.9);
  EXPECT_EQ(observe(2, 0, StepStatus::kFirst, 0.25), Reply::kDeferred);
  EXPECT_FALSE(protocol_.replay_deferred());  // episode 2 has not started
  values_[0] = 1.9;  // the caller's buffer may change: the protocol kept a copy
  ASSERT_TRUE(protocol_.start(2, true));
  const auto reply = protocol_.replay_deferred();
  ASSERT_TRUE(reply);
  EXPECT_EQ(*reply, Reply::kCommand);
  EXPECT_EQ(protocol_.command().episode, 2);
  EXPECT_EQ(protocol_.command().step, 0);
  EXPECT_FALSE(protocol_.replay_deferred());  // once
}

TEST_F(ControllerProtocolTest, NonFiniteInputsRewardsAndUnknownStatusesAreDroppedAndCountedNeverApplied) {
  ASSERT_TRUE(protocol_.start(1, true));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, nan), Reply::kDrop);  // the LLP would throw on a NaN input
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, inf), Reply::kDrop);
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25, nan), Reply::kDrop);
  EXPECT_EQ(observe(1, 0, static_cast<StepStatus>(7), 0.25), Reply::kDrop);
  EXPECT_EQ(observe(2, 0, StepStatus::kFirst, nan), Reply::kDrop) << "not kept for later either";
  EXPECT_EQ(observe(1, 3, StepStatus::kFirst, 0.25), Reply::kDrop);  // kFirst is step 0's status
  EXPECT_EQ(protocol_.invalid(), 6u);
  EXPECT_EQ(protocol_.dropped(), 0u);
  EXPECT_EQ(protocol_.command().step, -1) << "nothing was answered";
  // The genuine observation is still answered as the first of the episode.
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25), Reply::kCommand);
  EXPECT_EQ(protocol_.command().step, 0);
}

// Found by the controller_protocol fuzz target (corpus/controller_protocol/found_huge_reward_td_inf):
// a finite reward of 1e308 overflowed the critic, and the TD sent back was -inf.
TEST_F(ControllerProtocolTest, ARewardBeyondAnyGamesIsInvalid) {
  ASSERT_TRUE(protocol_.start(1, true));
  EXPECT_EQ(observe(1, 0, StepStatus::kFirst, 0.25), Reply::kCommand);
  EXPECT_EQ(observe(1, 1, StepStatus::kRunning, 0.9, 1e308), Reply::kDrop);
  EXPECT_EQ(observe(1, 1, StepStatus::kRunning, 0.9, -2 * ControllerProtocol::kMaxReward), Reply::kDrop);
  EXPECT_EQ(protocol_.invalid(), 2u);
  EXPECT_EQ(observe(1, 1, StepStatus::kRunning, 0.9, ControllerProtocol::kMaxReward), Reply::kCommand);
  EXPECT_TRUE(std::isfinite(protocol_.command().td));
}

}  // namespace
}  // namespace tdswitch::deploy
