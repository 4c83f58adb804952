// run_tool: the one exit-code rule of every executable (docs/architecture.md, "Exit codes").
#include "assembly/cli.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "facl/policy_file.hpp"

namespace tdswitch::assembly {
namespace {

int run(const std::function<int()>& body, std::vector<const char*> args = {"tool"}) {
  CLI::App cli{"test"};
  int n = 0;
  cli.add_option("--n", n)->check(CLI::Range(0, 9));
  return run_tool("tool", cli, static_cast<int>(args.size()), const_cast<char**>(args.data()), body);
}

TEST(RunTool, MapsWhatWentWrongToOneExitCode) {
  EXPECT_EQ(run([] { return kExitOk; }), 0);
  EXPECT_EQ(run([] { return kExitOk; }, {"tool", "--n", "12"}), kExitBadInput);  // CLI11 refuses
  EXPECT_EQ(run([] { return kExitOk; }, {"tool", "--nope"}), kExitBadInput);
  EXPECT_EQ(run([]() -> int { throw std::invalid_argument("bad flag"); }), kExitBadInput);
  EXPECT_EQ(run([]() -> int { throw ConfigError("bad key"); }), kExitBadInput);
  EXPECT_EQ(run([]() -> int { throw facl::PolicyFileError("bad file"); }), kExitBadInput);
  EXPECT_EQ(run([]() -> int { throw std::runtime_error("lost participant plant"); }), kExitFailure);
  EXPECT_EQ(run([]() -> int { throw facl::Interrupted("stopped by signal 2"); }), kExitSignal);
  EXPECT_EQ(run([] { return kExitSignal; }), 130);
}

TEST(RunTool, PrintsOneErrorLineNamingTheTool) {
  ::testing::internal::CaptureStderr();
  run([]() -> int { throw std::runtime_error("no observation for 30 s"); });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "tool: error: no observation for 30 s\n");
}

TEST(ConfigOptions, AssemblesDefaultsThenFileSetsSeedAndEpisodes) {
  ConfigOptions o;
  o.sets = {"seed=5", "llp.alpha=0.2"};
  o.seed = 9;
  o.episodes = 40;
  const Config c = o.assemble("hallway-pretrain");
  EXPECT_EQ(c.game(), "hallway");
  EXPECT_EQ(c.integer("seed"), 9);  // --seed after --set
  EXPECT_DOUBLE_EQ(c.real("llp.alpha"), 0.2);
  EXPECT_EQ(c.integer("pretrain.episodes"), 40);  // the experiment's episodes key
  EXPECT_THROW(o.assemble("no-such-experiment"), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::assembly
