// SpanReview and the LLP agent's use of it: a learning span that lowers the greedy return is undone
// (the weights of its start come back, exactly), one that holds the level is kept, a span restarted
// before its verdict is one span, and the review's state survives a checkpoint.
#include "controllers/span_review.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "controllers/llp_agent.hpp"

namespace tdswitch::controllers {
namespace {

using Verdict = SpanReview::Verdict;

// Plays `returns` greedy episodes.
void greedy(SpanReview& r, const std::vector<double>& returns) {
  for (double g : returns) {
    EXPECT_EQ(r.start(false), Verdict::kNone);
    r.finish(false, g);
  }
}

TEST(SpanReview, UndoesASpanWhoseAfterMeanFallsBelowTheLevelByMoreThanTheMargin) {
  SpanReview r({3, 2, 1.0});
  greedy(r, {9, 15, 15, 15});  // the level: the last 3, 15
  EXPECT_EQ(r.start(true), Verdict::kSnapshot);
  r.finish(true, 0);  // learning episodes are not judged
  EXPECT_EQ(r.start(false), Verdict::kNone);
  r.finish(false, 15);
  EXPECT_EQ(r.start(false), Verdict::kNone);
  r.finish(false, 12.9);  // after-mean 13.95 < 15 - 1
  EXPECT_EQ(r.start(false), Verdict::kUndo);
  EXPECT_EQ(r.undone(), 1);
  EXPECT_FALSE(r.pending());
  // The level of the weights restored is theirs (15), not the undone span's.
  r.finish(false, 15);
  EXPECT_EQ(r.start(true), Verdict::kSnapshot);
  r.finish(true, 0);
  greedy(r, {14.5});
  EXPECT_EQ(r.start(false), Verdict::kNone);
  r.finish(false, 14.1);  // after-mean 14.3 >= 14: kept
  EXPECT_EQ(r.start(false), Verdict::kKeep);
  EXPECT_EQ(r.kept(), 1);
}

TEST(SpanReview, LearningAgainBeforeTheVerdictIsOneSpanJudgedAfterItsEnd) {
  SpanReview r({2, 2, 0.0});
  greedy(r, {3, 3});
  EXPECT_EQ(r.start(true), Verdict::kSnapshot);
  r.finish(true, 0);
  EXPECT_EQ(r.start(false), Verdict::kNone);
  r.finish(false, 0);                         // one greedy episode, then learning again
  EXPECT_EQ(r.start(true), Verdict::kNone);  // no new snapshot: the first span's weights stay
  r.finish(true, 0);
  greedy(r, {4});
  EXPECT_EQ(r.start(false), Verdict::kNone);
  r.finish(false, 4);  // two greedy episodes after the end: 4 >= 3
  EXPECT_EQ(r.start(false), Verdict::kKeep);
}

TEST(SpanReview, DuringASpanItsLastLearningEpisodesAreHeldToItsFirst) {
  SpanReview r({2, 2, 1.0, true});
  greedy(r, {15, 15});
  EXPECT_EQ(r.start(true), Verdict::kSnapshot);
  // Learning episodes explore: far below the greedy level 15, and that alone undoes nothing.
  for (double g : {8.0, 6.0, 7.5, 7.0}) {
    r.finish(true, g);
    EXPECT_EQ(r.start(true), Verdict::kNone);  // first 7, then last 7.25: not below 7 - 1
  }
  r.finish(true, 5.0);                       // last two 7, 5 -> 6, not below 6
  EXPECT_EQ(r.start(true), Verdict::kNone);
  r.finish(true, 4.9);                       // last two 5, 4.9 -> 4.95 < 6
  EXPECT_EQ(r.start(true), Verdict::kUndo);  // back to the start; the span goes on
  EXPECT_TRUE(r.pending());
  EXPECT_EQ(r.undone(), 1);
  for (double g : {2.0, 2.0, 2.0}) {  // measured afresh: its first two are now 2, 2
    r.finish(true, g);
    EXPECT_EQ(r.start(true), Verdict::kNone);
  }
  // Without `during`, the same episodes undo nothing while the span lasts.
  SpanReview plain({2, 2, 1.0, false});
  greedy(plain, {15, 15});
  EXPECT_EQ(plain.start(true), Verdict::kSnapshot);
  for (double g : {8.0, 6.0, 7.5, 7.0, 5.0, 4.9}) {
    plain.finish(true, g);
    EXPECT_EQ(plain.start(true), Verdict::kNone);
  }
}

TEST(SpanReview, NoReviewWithoutALevelOrWhenOff) {
  SpanReview r({3, 2, 1.0});
  greedy(r, {15, 15});                       // two of the three episodes the level needs
  EXPECT_EQ(r.start(true), Verdict::kNone);  // not reviewed
  r.finish(true, 0);
  EXPECT_FALSE(r.pending());
  SpanReview off({3, 0, 1.0});
  EXPECT_FALSE(off.enabled());
  greedy(off, {15, 15, 15});
  EXPECT_EQ(off.start(true), Verdict::kNone);
  EXPECT_THROW(SpanReview({0, 2, 1.0}), std::invalid_argument);
  EXPECT_THROW(SpanReview({3, -1, 1.0}), std::invalid_argument);
  EXPECT_THROW(SpanReview({3, 2, -1.0}), std::invalid_argument);
}

// Probes: after every two episodes a span learned, one plays the current weights greedily and the next
// one the span's start weights; two pairs judge it. Learning returns that fall far below each other (which
// `during` alone would undo) judge nothing.
TEST(SpanReview, ProbesJudgeASpanThatGoesOnByItsWeightsNotByItsLearningReturns) {
  SpanReview r({2, 2, 1.0, true, false, false, 3, 2});
  greedy(r, {15, 15});
  EXPECT_EQ(r.start(true), Verdict::kSnapshot);
  double learning_return = 10.0;
  auto learn = [&](Verdict expected) {
    EXPECT_EQ(r.start(true), expected);
    r.finish(true, learning_return -= 2.0);  // falling: 8, 6, 4, ...
  };
  auto pair = [&](double current, double start) {
    EXPECT_EQ(r.start(true), Verdict::kProbeCurrent);
    r.finish(false, current);
    EXPECT_EQ(r.start(true), Verdict::kProbeStart);
    r.finish(false, start);
  };
  r.finish(true, 9.0);
  learn(Verdict::kNone);
  pair(14.5, 15.0);  // the span's third episode starts a pair; one pair is not yet a verdict
  learn(Verdict::kNone);
  learn(Verdict::kNone);
  pair(14.0, 15.0);          // current 14.25 against start 15: within the margin
  learn(Verdict::kNone);     // kept going, whatever its learning returns did
  learn(Verdict::kNone);
  pair(12.0, 15.0);          // the last two pairs: 13 against 15
  EXPECT_EQ(r.start(true), Verdict::kUndo);  // back to the span's start, and on from there
  EXPECT_TRUE(r.pending());
  EXPECT_EQ(r.undone(), 1);
  r.finish(true, 0.0);       // that episode learns: counted as the span's first again
  learn(Verdict::kNone);
  pair(0.0, 15.0);  // measured afresh: one pair after the undo is not enough
  EXPECT_EQ(r.start(true), Verdict::kNone);
  r.finish(true, 0.0);
  // The probes never entered the level: a span judged after its end holds 15, the greedy returns before it.
  greedy(r, {14.5});
  EXPECT_EQ(r.start(false), Verdict::kNone);
  r.finish(false, 13.9);  // 14.2 >= 15 - 1
  EXPECT_EQ(r.start(false), Verdict::kKeep);
  EXPECT_THROW(SpanReview({2, 2, 1.0, false, false, false, -1, 2}), std::invalid_argument);
  EXPECT_THROW(SpanReview({2, 2, 1.0, false, false, false, 3, 0}), std::invalid_argument);
}

TEST(SpanReview, APairCutShortByAGreedyEpisodeIsDropped) {
  SpanReview r({2, 3, 1.0, true, false, false, 2, 1});
  greedy(r, {15, 15});
  EXPECT_EQ(r.start(true), Verdict::kSnapshot);
  r.finish(true, 5.0);
  EXPECT_EQ(r.start(true), Verdict::kProbeCurrent);  // every second episode the span would learn
  r.finish(false, 0.0);
  EXPECT_EQ(r.start(false), Verdict::kNone);  // the switch turned learning off: no second half
  r.finish(false, 15.0);
  EXPECT_EQ(r.start(true), Verdict::kNone);  // learning again: counted afresh, not the start probe
  r.finish(true, 5.0);
  EXPECT_EQ(r.start(true), Verdict::kProbeCurrent);
  r.finish(false, 15.0);
  EXPECT_EQ(r.start(true), Verdict::kProbeStart);
  r.finish(false, 15.0);  // the pair: 15 against 15 (the dropped 0 is not in it)
  EXPECT_EQ(r.start(true), Verdict::kNone);
  EXPECT_EQ(r.undone(), 0);
}

// One input, 2 MFs on [0, 1]. An episode: first observation at 0, a terminal one at 1 with `reward`.
LlpAgent two_rule_agent(int after, bool restart_from_anchor = false, bool fallback = false, int probe_every = 0) {
  LlpParams p;
  p.learning = {0.5, 0.5, 0.9};
  p.sigma = 0.3;
  p.action_min = -1.0;
  p.action_max = 1.0;
  p.review = {2, after, 0.5, false, restart_from_anchor, fallback, probe_every, 1};
  return LlpAgent(facl::RuleBase({facl::FuzzyPartition(0.0, 1.0, 2)}), p, facl::Rng(3));
}

// `resumed` takes `a`'s checkpoint, which must be read to its end.
void resume_from(const LlpAgent& a, LlpAgent& resumed) {
  facl::StateWriter w;
  a.save_state(w);
  facl::StateReader in(w.bytes(), "test");
  resumed.load_state(in);
  in.expect_end();
}

void play(LlpAgent& a, bool learning, double reward) {
  a.start_episode(learning);
  const double first[] = {0.0}, last[] = {1.0};
  a.observe(first, 0.0, msg::StepStatus::kFirst);
  a.observe(last, reward, msg::StepStatus::kTerminal);
}

TEST(SpanReview, TheAgentRestoresTheWeightsOfTheSpansStartExactly) {
  LlpAgent a = two_rule_agent(2);
  play(a, false, 1.0);
  play(a, false, 1.0);  // level 1
  const Eigen::VectorXd actor = a.policy().actor(), critic = a.policy().critic();
  play(a, true, 5.0);
  play(a, true, 5.0);
  ASSERT_NE(a.policy().critic(), critic);  // the span learned
  const Eigen::VectorXd learned_critic = a.policy().critic();
  play(a, false, 0.0);
  play(a, false, 0.0);  // after-mean 0 < 1 - 0.5
  a.start_episode(false);
  EXPECT_EQ(a.review().undone(), 1);
  EXPECT_EQ(a.policy().actor(), actor);
  EXPECT_EQ(a.policy().critic(), critic);

  // The same span judged on better returns is kept, weights and all.
  LlpAgent b = two_rule_agent(2);
  play(b, false, 1.0);
  play(b, false, 1.0);
  play(b, true, 5.0);
  play(b, true, 5.0);
  play(b, false, 1.0);
  play(b, false, 0.6);  // 0.8 >= 0.5
  b.start_episode(false);
  EXPECT_EQ(b.review().kept(), 1);
  EXPECT_EQ(b.policy().critic(), learned_critic);
}

TEST(SpanReview, ARestartedSpanLearnsFromTheAnchorAndIsUndoneToTheWeightsBeforeIt) {
  LlpAgent a = two_rule_agent(2, true);
  const Eigen::VectorXd anchor = a.policy().critic();
  play(a, false, 1.0);
  play(a, true, 5.0);  // not reviewed (the level needs two greedy episodes): learns from the current weights
  const Eigen::VectorXd drifted = a.policy().critic();
  ASSERT_NE(drifted, anchor);
  play(a, false, 1.0);
  play(a, false, 1.0);  // level 1, with the drifted weights
  a.start_episode(true);  // a reviewed span: back to the anchor before it learns
  EXPECT_EQ(a.policy().critic(), anchor);
  const double first[] = {0.0}, last[] = {1.0};
  a.observe(first, 0.0, msg::StepStatus::kFirst);
  a.observe(last, 5.0, msg::StepStatus::kTerminal);
  play(a, false, 0.0);
  play(a, false, 0.0);  // after-mean 0 < 1 - 0.5: undone, to the weights the span began with
  a.start_episode(false);
  EXPECT_EQ(a.review().undone(), 1);
  EXPECT_EQ(a.policy().critic(), drifted);

  // The anchor is part of the checkpoint: a resumed agent restarts from the same weights.
  LlpAgent b = two_rule_agent(2, true), resumed = two_rule_agent(2, true);
  play(b, false, 1.0);
  const Eigen::VectorXd b_anchor = b.policy().critic();
  play(b, true, 5.0);
  resumed.reset_weights(Eigen::VectorXd::Zero(b.policy().actor().size()), Eigen::VectorXd::Zero(b_anchor.size()));
  resume_from(b, resumed);
  for (LlpAgent* x : {&b, &resumed}) {
    play(*x, false, 1.0);
    play(*x, false, 1.0);
    x->start_episode(true);
    EXPECT_EQ(x->policy().critic(), b_anchor);
  }
}

TEST(SpanReview, ARestartedSpanWhoseFirstLearningEpisodesFallBelowTheLevelGoesOnFromItsStartWeights) {
  for (const double first_returns : {0.0, 1.0}) {
    LlpAgent a = two_rule_agent(2, true);
    play(a, false, 1.0);
    play(a, true, 5.0);  // not reviewed: drifts from the anchor
    const Eigen::VectorXd drifted = a.policy().critic();
    play(a, false, 1.0);
    play(a, false, 1.0);  // level 1
    play(a, true, first_returns);  // from the anchor
    play(a, true, first_returns);
    a.start_episode(true);
    if (first_returns == 0.0) {  // 0 < 1 - 0.5: back to the drifted weights, learning goes on
      EXPECT_EQ(a.review().undone(), 1);
      EXPECT_EQ(a.policy().critic(), drifted);
    } else {  // 1 >= 0.5: the anchor's span goes on
      EXPECT_EQ(a.review().undone(), 0);
      EXPECT_NE(a.policy().critic(), drifted);
    }
    const double first[] = {0.0}, last[] = {1.0};
    a.observe(first, 0.0, msg::StepStatus::kFirst);
    a.observe(last, 0.0, msg::StepStatus::kTerminal);
    for (int i = 0; i < 3; ++i) play(a, true, 0.0);
    a.start_episode(true);  // judged once per span: the same returns again undo nothing more
    EXPECT_EQ(a.review().undone(), first_returns == 0.0 ? 1 : 0);
  }
}

// `fallback`: a span goes on from the current (drifted) weights; if its first two learning returns
// fall below the level, it goes on from the first weights instead (once per span); otherwise it keeps
// what it learned.
TEST(SpanReview, AFallbackSpanWhoseFirstLearningEpisodesFallBelowTheLevelGoesOnFromTheFirstWeights) {
  for (const double first_returns : {0.0, 1.0}) {
    LlpAgent a = two_rule_agent(2, false, true);
    const Eigen::VectorXd anchor = a.policy().critic();
    play(a, false, 1.0);
    play(a, true, 5.0);  // not reviewed: drifts
    const Eigen::VectorXd drifted = a.policy().critic();
    ASSERT_NE(drifted, anchor);
    play(a, false, 1.0);
    play(a, false, 1.0);  // level 1
    a.start_episode(true);  // a reviewed span: from the drifted weights
    EXPECT_EQ(a.policy().critic(), drifted);
    const double first[] = {0.0}, last[] = {1.0};
    a.observe(first, 0.0, msg::StepStatus::kFirst);
    a.observe(last, first_returns, msg::StepStatus::kTerminal);
    play(a, true, first_returns);
    a.start_episode(true);
    if (first_returns == 0.0) {  // 0 < 1 - 0.5: on from the first weights
      EXPECT_EQ(a.review().undone(), 1);
      EXPECT_EQ(a.policy().critic(), anchor);
    } else {  // 1 >= 0.5: the span goes on from what it learned
      EXPECT_EQ(a.review().undone(), 0);
      EXPECT_NE(a.policy().critic(), anchor);
      EXPECT_NE(a.policy().critic(), drifted);
    }
    a.observe(first, 0.0, msg::StepStatus::kFirst);
    a.observe(last, 0.0, msg::StepStatus::kTerminal);
    for (int i = 0; i < 3; ++i) play(a, true, 0.0);
    a.start_episode(true);  // judged once per span
    EXPECT_EQ(a.review().undone(), first_returns == 0.0 ? 1 : 0);
  }
}

// A probe plays greedily and learns nothing; the start weights' probe plays exactly the weights the
// span began with, and the agent's own come back after it. One pair (current 0 against start 1)
// undoes the span.
TEST(SpanReview, TheAgentPlaysTheSpansStartWeightsInAProbeAndComesBackToItsOwn) {
  LlpAgent a = two_rule_agent(2, false, false, 2);
  play(a, false, 1.0);
  play(a, false, 1.0);  // level 1
  const Eigen::VectorXd start_critic = a.policy().critic();
  play(a, true, 5.0);  // the span begins and learns
  ASSERT_NE(a.policy().critic(), start_critic);
  const Eigen::VectorXd learned = a.policy().critic();
  const double first[] = {0.0}, last[] = {1.0};
  a.start_episode(true);  // the second episode the span would learn: the current weights' probe
  EXPECT_FALSE(a.learning());
  a.observe(first, 0.0, msg::StepStatus::kFirst);
  a.observe(last, 0.0, msg::StepStatus::kTerminal);
  EXPECT_EQ(a.policy().critic(), learned);  // nothing learned
  a.start_episode(true);  // the start weights' probe
  EXPECT_FALSE(a.learning());
  EXPECT_EQ(a.policy().critic(), start_critic);
  a.observe(first, 0.0, msg::StepStatus::kFirst);
  a.observe(last, 1.0, msg::StepStatus::kTerminal);
  EXPECT_EQ(a.policy().critic(), learned);  // ours again
  a.start_episode(true);  // 0 < 1 - 0.5: undone, and the span goes on from its start
  EXPECT_TRUE(a.learning());
  EXPECT_EQ(a.review().undone(), 1);
  EXPECT_EQ(a.policy().critic(), start_critic);

  // The same span whose probes hold the level keeps what it learned.
  LlpAgent b = two_rule_agent(2, false, false, 2);
  play(b, false, 1.0);
  play(b, false, 1.0);
  play(b, true, 5.0);
  play(b, true, 1.0);  // current: 1
  play(b, true, 1.0);  // start: 1
  b.start_episode(true);
  EXPECT_EQ(b.review().undone(), 0);
  EXPECT_EQ(b.policy().critic(), learned);
}

// Between the two probes of a pair, a checkpoint: the resumed agent plays the start weights' probe next.
TEST(SpanReview, APairOfProbesSurvivesACheckpoint) {
  LlpAgent a = two_rule_agent(2, false, false, 2), resumed = two_rule_agent(2, false, false, 2);
  play(a, false, 1.0);
  play(a, false, 1.0);
  const Eigen::VectorXd start_critic = a.policy().critic();
  play(a, true, 5.0);
  play(a, true, 0.0);  // the current weights' probe
  resume_from(a, resumed);
  for (LlpAgent* x : {&a, &resumed}) {
    x->start_episode(true);
    EXPECT_FALSE(x->learning());
    EXPECT_EQ(x->policy().critic(), start_critic);
  }
}

TEST(SpanReview, APendingSpanSurvivesACheckpoint) {
  LlpAgent a = two_rule_agent(2), resumed = two_rule_agent(2);
  play(a, false, 1.0);
  play(a, false, 1.0);
  const Eigen::VectorXd critic = a.policy().critic();
  play(a, true, 5.0);
  play(a, false, 0.0);  // pending: one of the two greedy episodes after the span
  resume_from(a, resumed);
  for (LlpAgent* x : {&a, &resumed}) {
    play(*x, false, 0.0);
    x->start_episode(false);
    EXPECT_EQ(x->review().undone(), 1);
    EXPECT_EQ(x->policy().critic(), critic);
  }
}

}  // namespace
}  // namespace tdswitch::controllers
