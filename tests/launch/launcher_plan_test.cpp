// The plan of a launch's nodes: which processes start, in which order, with which argv, logs and
// status files, for a Deployment (no process is started).
#include "launch/launch_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace tdswitch::launch {
namespace {

Deployment hallway() {
  Deployment d;  // Config(): the hallway's defaults
  d.experiment = "hallway-deploy";
  d.game = "hallway";
  d.domain = 7;
  d.sched = "auto";
  d.out_dir = "/o";
  d.bin = "/opt/bin";
  d.run = "r1";
  d.cpus = "3";
  d.llp = "/p/llp.tdp";
  d.hlp = "/p/hlp.tdp";
  d.mode = learning_switch::SwitchMode::kLearned;
  d.names = {"diana", "sharon"};
  d.units = {"team"};
  d.controller_exe = {{"sharon", "/x/tdswitch-controller-fastdds"}};
  return d;
}

bool has(const std::vector<std::string>& argv, const std::string& flag, const std::string& value) {
  for (std::size_t i = 0; i + 1 < argv.size(); ++i)
    if (argv[i] == flag && argv[i + 1] == value) return true;
  return false;
}
bool has(const std::vector<std::string>& argv, const std::string& flag) {
  return std::find(argv.begin(), argv.end(), flag) != argv.end();
}

TEST(LaunchPlan, ControllersAndSwitchesStartBeforeThePlant) {
  EXPECT_EQ(node_roles(hallway()), (std::vector<std::string>{"controller/diana", "controller/sharon", "switch/team", "plant"}));
}

TEST(LaunchPlan, EachNodeGetsItsExecutableTheCommonFlagsAndItsOwn) {
  const Deployment d = hallway();
  const auto common = common_node_args(d, "r1", -1);
  const auto plan = plan_nodes(d, common, "");
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[0].argv.front(), "/opt/bin/tdswitch-controller");
  EXPECT_EQ(plan[1].argv.front(), "/x/tdswitch-controller-fastdds");  // --controller-exe sharon=...
  EXPECT_EQ(plan[2].argv.front(), "/opt/bin/tdswitch-switch");
  EXPECT_EQ(plan[3].argv.front(), "/opt/bin/tdswitch-plant");
  for (const auto& child : plan) {
    EXPECT_TRUE(std::equal(common.begin(), common.end(), child.argv.begin() + 1)) << child.role;
    EXPECT_TRUE(has(child.argv, "--out", "/o")) << child.role;
  }
  EXPECT_TRUE(has(plan[0].argv, "--agent", "diana"));
  EXPECT_TRUE(has(plan[1].argv, "--llp", "/p/llp.tdp"));
  EXPECT_TRUE(has(plan[2].argv, "--hlp", "/p/hlp.tdp"));
  EXPECT_TRUE(has(plan[3].argv, "--quiet"));
  EXPECT_EQ(plan[1].argv[1], "hallway-deploy");  // the experiment first, as the nodes' CLI wants it
}

TEST(LaunchPlan, ASwitchGetsAnHlpOnlyWhenItLearns) {
  Deployment d = hallway();
  d.mode = learning_switch::SwitchMode::kThreshold;
  EXPECT_FALSE(has(plan_nodes(d, {}, "")[2].argv, "--hlp"));
}

TEST(LaunchPlan, CommonFlagsFollowTheDeployment) {
  Deployment d = hallway();
  const auto first = common_node_args(d, "r1-r2", -1);
  EXPECT_TRUE(has(first, "--run", "r1-r2"));
  EXPECT_TRUE(has(first, "--domain", "7"));
  EXPECT_TRUE(has(first, "--config", "/o/config.yaml"));
  EXPECT_TRUE(has(first, "--cpus", "3"));
  EXPECT_FALSE(has(first, "--resume-from"));
  EXPECT_FALSE(has(first, "--secure"));
  d.cpus = "none";
  d.secure = "/s";
  const auto resumed = common_node_args(d, "r1", 40);
  EXPECT_TRUE(has(resumed, "--resume-from", "40"));
  EXPECT_FALSE(has(resumed, "--cpus"));
  EXPECT_TRUE(has(resumed, "--secure", "/s"));
}

TEST(LaunchPlan, LogsAndStatusFilesPerRole) {
  const auto plan = plan_nodes(hallway(), {}, ".respawn-1");
  EXPECT_EQ(plan[0].log, "/o/logs/controller-diana.respawn-1.log");
  EXPECT_EQ(plan[0].status_file, "/o/nodes/controller-diana.json");
  EXPECT_EQ(plan[3].log, "/o/logs/plant.respawn-1.log");
  EXPECT_EQ(plan[3].status_file, "/o/summary.failed.json");
}

}  // namespace
}  // namespace tdswitch::launch
