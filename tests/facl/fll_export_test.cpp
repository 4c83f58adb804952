// The FLL export: a policy file written by our writer, exported, and loaded by fuzzylite's own FLL
// importer must give our sparse inference's output to 1e-9 on random inputs, at and beyond the
// ends of the ranges, and at every rule's centre (where that rule alone fires, so a consequent on
// the wrong rule is caught). Also: entry selection, and how fuzzylite treats rules that do not fire.
#include "facl/fll_export.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fll_reference.hpp"

namespace tdswitch::facl {
namespace {

namespace fs = std::filesystem;
using facl::FuzzyPartition;
using ::testing::HasSubstr;
using namespace testing;

constexpr double kTolerance = 1e-9;
constexpr double kPi = 3.141592653589793;

std::vector<FuzzyPartition> hallway_inputs() {
  return {FuzzyPartition(0, 15, 7), FuzzyPartition(-1, 3, 7), FuzzyPartition(-5, 5, 7), FuzzyPartition(-1, 3, 7)};
}

std::vector<FuzzyPartition> territory_inputs() {
  return {FuzzyPartition(-kPi, kPi, 11), FuzzyPartition(0, 14.142, 11), FuzzyPartition(-kPi, kPi, 11),
          FuzzyPartition(0, 14.142, 11)};
}

facl::PolicyEntry random_entry(const std::string& name, std::vector<FuzzyPartition> inputs, std::uint64_t seed) {
  facl::Rng rng(seed);
  std::uniform_real_distribution<double> weight(-2.0, 2.0);
  facl::PolicyEntry e{name, std::move(inputs), {}};
  e.params.resize(facl::RuleBase(e.inputs).rule_count());
  for (auto& w : e.params) w = weight(rng);
  return e;
}

class FllExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("tdswitch-fll-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Through the policy file: what `tdswitch export --fll` reads is what our writer wrote.
  facl::PolicyFile round_trip(const facl::PolicyFile& file) {
    const fs::path path = dir_ / "policy.tdp";
    facl::write_policy_file(path, file);
    return facl::read_policy_file(path);
  }

  // Exports `name` of `file` and compares fuzzylite with our inference on `random_count` random
  // inputs plus the edges, and at every rule's centre if `centres`.
  void expect_same_outputs(const facl::PolicyFile& written, const std::string& name, int random_count,
                           bool centres) {
    const auto file = round_trip(written);
    const auto& entry = select_entry(file, name, "test");
    const auto engine = load_fll(to_fll(entry, "test"));
    const facl::RuleBase rules(entry.inputs);
    MachepsScope exact(0.0);
    double worst = 0.0;
    for (const auto& x : sample_inputs(entry, random_count, 11)) {
      const double ours = sparse_output(rules, entry, x);
      const double theirs = fuzzylite_output(*engine, x);
      ASSERT_NEAR(theirs, ours, kTolerance) << "at " << ::testing::PrintToString(x);
      worst = std::max(worst, std::fabs(theirs - ours));
    }
    if (centres) {
      for (int l = 0; l < rules.rule_count(); ++l) {
        const auto x = rule_centre(entry, l);
        ASSERT_NEAR(fuzzylite_output(*engine, x), entry.params[l], kTolerance) << "rule " << l;
        ASSERT_NEAR(sparse_output(rules, entry, x), entry.params[l], kTolerance) << "rule " << l;
      }
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", worst);
    RecordProperty("worst_difference " + (name.empty() ? entry.name : name), text);
  }

  fs::path dir_;
};

TEST_F(FllExportTest, HallwayActorAndCriticMatchFuzzylite) {
  facl::PolicyFile file{"llp/hallway", {}, {random_entry("diana/actor", hallway_inputs(), 1),
                                            random_entry("diana/critic", hallway_inputs(), 2)}};
  expect_same_outputs(file, "diana/actor", 1000, true);
  expect_same_outputs(file, "diana/critic", 1000, false);
}

TEST_F(FllExportTest, TerritoryShapeMatchesFuzzylite) {
  facl::PolicyFile file{"llp/territory", {}, {random_entry("invader/actor", territory_inputs(), 3)}};
  expect_same_outputs(file, "", 150, false);  // 14,641 rules: fuzzylite takes ~30 ms an input
}

// The learning switch's shape (TD mean and std), and mixed counts: K = 2 (two shoulders, no
// triangle) and a different K per input, so that a wrong mixed-radix order cannot hide.
TEST_F(FllExportTest, SwitchAndMixedShapesMatchFuzzylite) {
  facl::PolicyFile file{"hlp/hallway", {}, {random_entry("team/actor", {FuzzyPartition(-0.5, 0.5, 5),
                                                                        FuzzyPartition(0, 2, 5)}, 4),
                                            random_entry("odd", {FuzzyPartition(-1, 1, 2), FuzzyPartition(2, 9, 3),
                                                                 FuzzyPartition(-0.1, 0.3, 5)}, 5)}};
  expect_same_outputs(file, "team/actor", 1000, true);
  expect_same_outputs(file, "odd", 1000, true);
}

// The shoulders alone reproduce our clamp: with lock-range off, inputs beyond the ends still agree.
TEST_F(FllExportTest, ShouldersClampWithoutLockRange) {
  const auto entry = random_entry("a/actor", hallway_inputs(), 6);
  const auto engine = load_fll(to_fll(entry, ""));
  for (auto* v : engine->inputVariables()) v->setLockValueInRange(false);
  const facl::RuleBase rules(entry.inputs);
  MachepsScope exact(0.0);
  for (const auto& x : sample_inputs(entry, 0, 12))
    ASSERT_NEAR(fuzzylite_output(*engine, x), sparse_output(rules, entry, x), kTolerance);
}

// Weights and vertices are written so that fuzzylite reads back the same doubles.
TEST_F(FllExportTest, NumbersReadBackBitForBit) {
  auto entry = random_entry("a/critic", {FuzzyPartition(0.1, 0.7, 4), FuzzyPartition(-1e-3, 3e5, 3)}, 7);
  entry.params[0] = 1e-300;
  entry.params[1] = -0.0;
  entry.params[2] = 0.1 + 0.2;
  const auto engine = load_fll(to_fll(entry, ""));
  const auto* out = engine->getOutputVariable(0);
  ASSERT_EQ(out->numberOfTerms(), static_cast<std::size_t>(entry.params.size()));
  for (int l = 0; l < entry.params.size(); ++l) {
    const auto* c = dynamic_cast<const fl::Constant*>(out->getTerm(l));
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->getName(), "r" + std::to_string(l));
    EXPECT_EQ(c->getValue(), entry.params[l]) << "rule " << l;
  }
  const auto* x1 = engine->getInputVariable(1);
  EXPECT_EQ(x1->getMinimum(), -1e-3);
  EXPECT_EQ(x1->getMaximum(), 3e5);
  const auto* top = dynamic_cast<const fl::Ramp*>(x1->getTerm(2));
  ASSERT_NE(top, nullptr);
  EXPECT_EQ(top->getStart(), entry.inputs[1].centre(1));
  EXPECT_EQ(top->getEnd(), 3e5);
  EXPECT_TRUE(x1->isLockValueInRange());
  EXPECT_EQ(engine->getName(), "a_critic");
  EXPECT_EQ(out->getName(), "critic");
}

// fuzzylite does not trigger a rule whose activation is 0 (nor one within macheps of 0): it adds
// nothing to either sum of WeightedAverage, as a zero strength adds nothing to ours. At a rule's
// centre exactly one rule fires. If none fires at all, fuzzylite returns the default value (nan).
TEST_F(FllExportTest, RulesThatDoNotFireAreLeftOut) {
  const auto entry = random_entry("a/actor", hallway_inputs(), 8);
  const auto engine = load_fll(to_fll(entry, ""));
  MachepsScope exact(0.0);
  const int l = 1 + 7 * (3 + 7 * (5 + 7 * 2));
  EXPECT_EQ(fuzzylite_output(*engine, rule_centre(entry, l)), entry.params[l]);
  const auto& block_rules = engine->getRuleBlock(0)->rules();
  EXPECT_EQ(std::count_if(block_rules.begin(), block_rules.end(), [](const fl::Rule* r) { return r->isTriggered(); }), 1);
  for (auto* r : block_rules) r->setEnabled(false);
  EXPECT_TRUE(std::isnan(fuzzylite_output(*engine, rule_centre(entry, l))));
}

// At fuzzylite's default macheps (1e-6) the agreement is only to about 1e-6: a rule firing below
// 1e-6 is dropped, and an input within 1e-6 of a vertex is taken as on it. This is why the exact
// tests above set macheps to 0, and what docs/fll-export.md tells users of the export.
TEST_F(FllExportTest, DefaultMachepsAgreesOnlyToAboutAMillionth) {
  auto entry = random_entry("a/actor", hallway_inputs(), 9);
  entry.params[1] = entry.params[0] + 1.0;  // so that dropping rule 1 shows
  const auto engine = load_fll(to_fll(entry, ""));
  const facl::RuleBase rules(entry.inputs);
  ASSERT_EQ(fl::fuzzylite::macheps(), 1e-6);
  double worst = 0.0;
  for (const auto& x : sample_inputs(entry, 1000, 13))
    worst = std::max(worst, std::fabs(fuzzylite_output(*engine, x) - sparse_output(rules, entry, x)));
  EXPECT_LT(worst, 4e-6 * 16);  // 16 firing rules, each dropped below 1e-6, weights within +-2
  // An input 1e-7 of a spacing above the first centre: our upper membership is 1e-7, fuzzylite's 0.
  auto x = rule_centre(entry, 0);
  x[0] += 1e-7 * 2.5;
  const double ours = sparse_output(rules, entry, x);
  EXPECT_GT(std::fabs(fuzzylite_output(*engine, x) - ours), 1e-8);
  MachepsScope exact(0.0);
  EXPECT_NEAR(fuzzylite_output(*engine, x), ours, 1e-15);
}

TEST(SelectEntry, TheOnlyEntryNeedsNoName) {
  facl::PolicyFile file{"k", {}, {random_entry("a/actor", {FuzzyPartition(0, 1, 2)}, 1)}};
  EXPECT_EQ(&select_entry(file, "", "f.tdp"), &file.entries[0]);
  EXPECT_EQ(&select_entry(file, "a/actor", "f.tdp"), &file.entries[0]);
}

TEST(SelectEntry, RefusalsNameTheFileAndItsEntries) {
  facl::PolicyFile file{"k", {}, {random_entry("a/actor", {FuzzyPartition(0, 1, 2)}, 1),
                                  random_entry("a/critic", {FuzzyPartition(0, 1, 2)}, 2)}};
  const auto message = [&](const std::string& name) {
    try {
      select_entry(file, name, "f.tdp");
    } catch (const facl::PolicyFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(""), "policy file f.tdp has 2 entries (a/actor, a/critic): choose one with --entry");
  EXPECT_EQ(message("a/actr"), "policy file f.tdp: no entry 'a/actr'; its entries are a/actor, a/critic");
  EXPECT_THAT(message("actor"), HasSubstr("no entry 'actor'"));
  file.entries.clear();
  EXPECT_EQ(message(""), "policy file f.tdp has no entries");
}

TEST(ToFll, RefusesAnEntryWhoseParametersDoNotFitItsRules) {
  auto entry = random_entry("a/actor", {FuzzyPartition(0, 1, 3), FuzzyPartition(0, 1, 2)}, 1);
  entry.params.conservativeResize(5);
  EXPECT_THROW(to_fll(entry, ""), facl::PolicyFileError);
}

}  // namespace
}  // namespace tdswitch::facl
