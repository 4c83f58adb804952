// The plant's checks of the samples it takes (deploy/plant_checks), by hand: each reason to drop,
// in the order they are counted, and the values at their bounds.
#include "deploy/plant_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace tdswitch::deploy {
namespace {

const double kNan = std::nan("");
const double kInf = std::numeric_limits<double>::infinity();

TEST(PlantChecks, ACommandIsTakenOnlyForThisRunStepAndOnceWithAnActionInRange) {
  const std::string run = "r1";
  const Expected e{run, 3, 10, false};
  EXPECT_EQ(check_command(e, "r1", 3, 10, 0.5, -1.0, 1.0), Verdict::kTake);
  EXPECT_EQ(check_command(e, "r1", 3, 10, -1.0, -1.0, 1.0), Verdict::kTake);  // the bounds are in range
  EXPECT_EQ(check_command(e, "r1", 3, 10, 1.0, -1.0, 1.0), Verdict::kTake);
  EXPECT_EQ(check_command(e, "r2", 3, 10, 0.5, -1.0, 1.0), Verdict::kWrongRun);
  EXPECT_EQ(check_command(e, nullptr, 3, 10, 0.5, -1.0, 1.0), Verdict::kWrongRun);
  EXPECT_EQ(check_command(e, "r1", 3, 9, 0.5, -1.0, 1.0), Verdict::kStale);
  EXPECT_EQ(check_command(e, "r1", 2, 900, 0.5, -1.0, 1.0), Verdict::kStale);
  EXPECT_EQ(check_command(e, "r1", 3, 11, 0.5, -1.0, 1.0), Verdict::kFuture);
  EXPECT_EQ(check_command(e, "r1", 4, 0, 0.5, -1.0, 1.0), Verdict::kFuture);
  EXPECT_EQ(check_command({run, 3, 10, true}, "r1", 3, 10, 0.5, -1.0, 1.0), Verdict::kDuplicate);
  EXPECT_EQ(check_command(e, "r1", 3, 10, 1.0000001, -1.0, 1.0), Verdict::kInvalid);
  EXPECT_EQ(check_command(e, "r1", 3, 10, kNan, -1.0, 1.0), Verdict::kInvalid);
  EXPECT_EQ(check_command(e, "r1", 3, 10, -kInf, -kInf, 1.0), Verdict::kInvalid);  // not finite, even in range
  // The order: the run before the position, the position before the value.
  EXPECT_EQ(check_command(e, "r2", 4, 0, kNan, -1.0, 1.0), Verdict::kWrongRun);
  EXPECT_EQ(check_command(e, "r1", 2, 0, kNan, -1.0, 1.0), Verdict::kStale);
  EXPECT_EQ(check_command({run, 3, 10, true}, "r1", 3, 10, kNan, -1.0, 1.0), Verdict::kDuplicate);
}

TEST(PlantChecks, AReportNeedsFiniteStatisticsWithinTheEpisodesSteps) {
  const std::string run = "r1";
  const Expected e{run, 5, 0, false};
  EXPECT_EQ(check_report(e, "r1", 5, -0.25, 0.5, 200, 200, 200), Verdict::kTake);
  EXPECT_EQ(check_report(e, "r1", 5, 0.0, 0.0, 0, 200, 200), Verdict::kTake);
  EXPECT_EQ(check_report(e, "r1", 4, 0.0, 0.5, 10, 200, 200), Verdict::kStale);
  EXPECT_EQ(check_report(e, "r1", 6, 0.0, 0.5, 10, 200, 200), Verdict::kFuture);
  EXPECT_EQ(check_report(e, "x", 5, 0.0, 0.5, 10, 200, 200), Verdict::kWrongRun);
  EXPECT_EQ(check_report({run, 5, 0, true}, "r1", 5, 0.0, 0.5, 10, 200, 200), Verdict::kDuplicate);
  EXPECT_EQ(check_report(e, "r1", 5, kNan, 0.5, 10, 200, 200), Verdict::kInvalid);
  EXPECT_EQ(check_report(e, "r1", 5, 0.0, kInf, 10, 200, 200), Verdict::kInvalid);
  EXPECT_EQ(check_report(e, "r1", 5, 0.0, -0.1, 10, 200, 200), Verdict::kInvalid);
  EXPECT_EQ(check_report(e, "r1", 5, 0.0, 0.5, -1, 200, 200), Verdict::kInvalid);
  EXPECT_EQ(check_report(e, "r1", 5, 0.0, 0.5, 201, 200, 200), Verdict::kInvalid);  // more TDs than steps
  EXPECT_EQ(check_report(e, "r1", 5, 0.0, 0.5, 10, 199, 200), Verdict::kInvalid);  // another episode's length
}

TEST(PlantChecks, ADecisionNeedsAFiniteOutputAndReward) {
  const std::string run = "r1";
  const Expected e{run, 2, 0, false};
  EXPECT_EQ(check_decision(e, "r1", 2, 0.75, -3.0), Verdict::kTake);
  EXPECT_EQ(check_decision(e, "r1", 1, 0.75, 0.0), Verdict::kStale);
  EXPECT_EQ(check_decision(e, "r1", 3, 0.75, 0.0), Verdict::kFuture);
  EXPECT_EQ(check_decision(e, "r1-other", 2, 0.75, 0.0), Verdict::kWrongRun);
  EXPECT_EQ(check_decision({run, 2, 0, true}, "r1", 2, 0.75, 0.0), Verdict::kDuplicate);
  EXPECT_EQ(check_decision(e, "r1", 2, kNan, 0.0), Verdict::kInvalid);
  EXPECT_EQ(check_decision(e, "r1", 2, 0.0, -kInf), Verdict::kInvalid);
}

TEST(PlantChecks, EachDropIsCountedUnderItsReason) {
  DropCounters d;
  EXPECT_TRUE(count(d, Verdict::kTake));
  EXPECT_EQ(d.total(), 0u);
  for (const Verdict v : {Verdict::kWrongRun, Verdict::kStale, Verdict::kStale, Verdict::kFuture, Verdict::kDuplicate,
                          Verdict::kInvalid, Verdict::kInvalid, Verdict::kInvalid})
    EXPECT_FALSE(count(d, v));
  EXPECT_EQ(d.wrong_run, 1u);
  EXPECT_EQ(d.stale, 2u);
  EXPECT_EQ(d.future, 1u);
  EXPECT_EQ(d.duplicate, 1u);
  EXPECT_EQ(d.invalid, 3u);
  EXPECT_EQ(d.unknown_agent + d.foreign_writer, 0u);
}

}  // namespace
}  // namespace tdswitch::deploy
