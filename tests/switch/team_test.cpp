// switch.scope=team: the TD statistics of a team's agents combined into one switch input.
#include "switch/team.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace tdswitch::learning_switch {
namespace {

const std::vector<facl::TdSummary> kTeam = {{0.01, 0.1, 100}, {-0.03, 0.3, 50}};

TEST(CombineTd, MeanAveragesMeansAndStdsAndAddsCounts) {
  const facl::TdSummary m = combine_td(kTeam, TeamCombine::kMean);
  EXPECT_NEAR(m.mean, -0.01, 1e-15);  // (0.01 - 0.03) / 2
  EXPECT_NEAR(m.std, 0.2, 1e-15);     // (0.1 + 0.3) / 2
  EXPECT_EQ(m.count, 150);            // 100 + 50
}

TEST(CombineTd, WorstIsTheAgentWithTheLargestStd) {
  const facl::TdSummary w = combine_td(kTeam, TeamCombine::kWorst);
  EXPECT_EQ(w.mean, -0.03);
  EXPECT_EQ(w.std, 0.3);
  EXPECT_EQ(w.count, 50);
  // Order does not matter.
  const std::vector<facl::TdSummary> swapped = {kTeam[1], kTeam[0]};
  EXPECT_EQ(combine_td(swapped, TeamCombine::kWorst).std, 0.3);
}

TEST(CombineTd, OneAgentIsItselfAndNoAgentIsZero) {
  const std::vector<facl::TdSummary> one = {{0.02, 0.07, 9}};
  for (const TeamCombine how : {TeamCombine::kMean, TeamCombine::kWorst}) {
    const facl::TdSummary s = combine_td(one, how);
    EXPECT_DOUBLE_EQ(s.mean, 0.02);
    EXPECT_DOUBLE_EQ(s.std, 0.07);
    EXPECT_EQ(s.count, 9);
    const facl::TdSummary none = combine_td({}, how);
    EXPECT_EQ(none.mean, 0.0);
    EXPECT_EQ(none.std, 0.0);
    EXPECT_EQ(none.count, 0);
  }
}

}  // namespace
}  // namespace tdswitch::learning_switch
