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
// One input, 2 MFs on [0, 1]. An episode: first observation at 0, a terminal one at 1 with `reward`.
LlpAgent two_rule_agent(int after, bool fallback = false) {
  LlpParams p;
  p.learning = {0.5, 0.5, 0.9};
  p.sigma = 0.3;
  p.action_min = -1.0;
  p.action_max = 1.0;
  p.review = {2, after, 0.5, false, fallback};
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

// `fallback`: a span goes on from the current (drifted) weights; if its first two learning returns
// fall below the level, it goes on from the first weights instead (once per span); otherwise it keeps
// what it learned.
TEST(SpanReview, AFallbackSpanWhoseFirstLearningEpisodesFallBelowTheLevelGoesOnFromTheFirstWeights) {
  for (const double first_returns : {0.0, 1.0}) {
    LlpAgent a = two_rule_agent(2, true);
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

// The first weights are part of the checkpoint: a resumed agent falls back to the same ones.
TEST(SpanReview, TheFallbackWeightsSurviveACheckpoint) {
  LlpAgent a = two_rule_agent(2, true), resumed = two_rule_agent(2, true);
  play(a, false, 1.0);
  const Eigen::VectorXd anchor = a.policy().critic();
  play(a, true, 5.0);  // not reviewed: drifts
  resumed.reset_weights(Eigen::VectorXd::Zero(a.policy().actor().size()), Eigen::VectorXd::Zero(anchor.size()));
  resume_from(a, resumed);
  for (LlpAgent* x : {&a, &resumed}) {
    play(*x, false, 1.0);
    play(*x, false, 1.0);  // level 1
    play(*x, true, 0.0);   // a reviewed span whose first two learning returns fall below it
    play(*x, true, 0.0);
    x->start_episode(true);
    EXPECT_EQ(x->review().undone(), 1);
    EXPECT_EQ(x->policy().critic(), anchor);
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
