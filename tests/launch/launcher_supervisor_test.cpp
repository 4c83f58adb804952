// The supervision of tdswitch-launch's children, with `sh -c` commands as children: which failure
// is reported, that the others are stopped by pid, and the words a child's end is told in.
// Every supervise() has a deadline; every child still running at a test's end is stopped (the
// Supervisor's destructor: SIGTERM, then SIGKILL, by pid, reaped).
#include "launch/launch_supervisor.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <string>

namespace tdswitch::launch {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

constexpr milliseconds kDeadline{10000};  // no test may wait longer for its children

// Short waits, so that a test of stopping takes a fraction of a second.
StopTimes quick() {
  StopTimes t;
  t.after_main_failure = milliseconds(100);
  t.after_other_failure = milliseconds(100);
  t.after_main_success = milliseconds(200);
  t.after_sigterm = milliseconds(300);
  t.after_sigkill = milliseconds(2000);
  return t;
}

class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "launcher_supervisor_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A child running `script` under sh; $0 in the script is its status file.
  ChildSpec child(const std::string& role, const std::string& script) const {
    std::string name = role;
    for (char& c : name)
      if (c == '/') c = '-';
    const fs::path status = dir_ / (name + ".json");
    return {role, {"/bin/sh", "-c", script, status.string()}, dir_ / (name + ".log"), status};
  }

  static bool gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

  fs::path dir_;
};

constexpr const char* kSleep = "exec sleep 30";  // exec: the pid is the sleeping process itself
constexpr const char* kDeaf = "trap '' TERM; exec sleep 30";  // SIGTERM stays ignored across exec

TEST_F(SupervisorTest, TheFirstFailureIsTheOneReported) {
  Supervisor s(quick());
  s.start(child("controller/late", "sleep 0.3; exit 5"));
  s.start(child("controller/first", "exit 3"));
  s.start(child("plant", kSleep));
  const auto failed = s.supervise(2, {}, kDeadline);
  ASSERT_TRUE(failed.has_value());
  EXPECT_EQ(*failed, 1u);
  EXPECT_FALSE(s.timed_out());
  EXPECT_NE(s.describe_end(1).find("controller/first (pid " + std::to_string(s.children()[1].pid) + ") exited with status 3"),
            std::string::npos)
      << s.describe_end(1);
}

TEST_F(SupervisorTest, AFailureStopsTheOthersByPid) {
  Supervisor s(quick());
  s.start(child("controller/a", kSleep));
  s.start(child("switch/team", "exit 1"));
  s.start(child("plant", kSleep));
  const auto start = std::chrono::steady_clock::now();
  const auto failed = s.supervise(2, {}, kDeadline);
  ASSERT_EQ(failed, std::optional<std::size_t>(1));
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(3000));  // not the deadline
  for (const std::size_t i : {0u, 2u}) {
    const Child& c = s.children()[i];
    EXPECT_FALSE(c.running);
    EXPECT_TRUE(gone(c.pid)) << c.spec.role << " (pid " << c.pid << ") still exists";
    EXPECT_TRUE(WIFSIGNALED(c.wait_status) && WTERMSIG(c.wait_status) == SIGTERM) << c.spec.role;
  }
}

TEST_F(SupervisorTest, AChildThatWroteItsStatusIsNamedWithItsWords) {
  Supervisor s(quick());
  s.start(child("controller/diana",
                R"(printf '{"status":"failed","error":"lost participant plant"}' > "$0"; exit 1)"));
  s.start(child("plant", kSleep));
  const auto failed = s.supervise(1, {}, kDeadline);
  ASSERT_EQ(failed, std::optional<std::size_t>(0));
  const std::string said = s.describe_end(0);
  EXPECT_NE(said.find("controller/diana"), std::string::npos) << said;
  EXPECT_NE(said.find("exited with status 1: lost participant plant"), std::string::npos) << said;
  const std::string message = failure_message(s, 0, 1);
  EXPECT_NE(message.find(said), std::string::npos) << message;
  EXPECT_NE(message.find("(its log: " + (dir_ / "controller-diana.log").string() + ")"), std::string::npos) << message;
}

TEST_F(SupervisorTest, AChildKilledByASignalIsNamedWithThatSignal) {
  Supervisor s(quick());
  s.start(child("controller/diana", kSleep));
  s.start(child("plant", kSleep));
  bool killed = false;
  const auto kill_once = [&] {  // as `kill -9 <pid>` would, once the children run
    if (!killed) killed = ::kill(s.children()[0].pid, SIGKILL) == 0;
  };
  const auto failed = s.supervise(1, {kill_once, {}}, kDeadline);
  ASSERT_EQ(failed, std::optional<std::size_t>(0));
  const std::string said = s.describe_end(0);
  EXPECT_NE(said.find("was killed by signal 9"), std::string::npos) << said;
  EXPECT_NE(said.find("before writing its status file " + (dir_ / "controller-diana.json").string()), std::string::npos)
      << said;
}

TEST_F(SupervisorTest, AStatusFileFromBeforeTheStartIsNotTheChildsWord) {
  const ChildSpec spec = child("switch/team", "exit 2");
  std::ofstream(spec.status_file) << R"({"status":"failed","error":"an earlier attempt's words"})";
  Supervisor s(quick());
  s.start(spec);
  ASSERT_EQ(s.supervise(0, {}, kDeadline), std::optional<std::size_t>(0));
  EXPECT_FALSE(s.status_of(0).has_value());
  const std::string said = s.describe_end(0);
  EXPECT_EQ(said.find("earlier attempt"), std::string::npos) << said;
  EXPECT_NE(said.find("exited with status 2 without writing its status file"), std::string::npos) << said;
}

TEST_F(SupervisorTest, AMalformedStatusFileIsNamed) {
  Supervisor s(quick());
  s.start(child("switch/team", R"(printf 'not json' > "$0"; exit 1)"));
  ASSERT_EQ(s.supervise(0, {}, kDeadline), std::optional<std::size_t>(0));
  EXPECT_THROW((void)s.status_of(0), NodeStatusError);
  const std::string said = s.describe_end(0);
  EXPECT_NE(said.find("exited with status 1; status file " + (dir_ / "switch-team.json").string()), std::string::npos)
      << said;
}

TEST_F(SupervisorTest, ThePlantsWordsFollowTheFailedNodesOwn) {
  StopTimes times = quick();
  times.after_other_failure = milliseconds(3000);  // the plant names the lost peer within this
  Supervisor s(times);
  s.start(child("controller/diana", "exit 1"));
  s.start(child("plant", R"(sleep 0.2; printf '{"error":"lost participant controller/diana"}' > "$0"; exit 1)"));
  ASSERT_EQ(s.supervise(1, {}, kDeadline), std::optional<std::size_t>(0));
  ASSERT_TRUE(s.status_of(1).has_value());
  EXPECT_EQ(s.status_of(1)->status, "failed");  // summary.failed.json has no "status"
  const std::string message = failure_message(s, 0, 1);
  EXPECT_NE(message.find("controller/diana (pid"), std::string::npos) << message;
  EXPECT_NE(message.find("; plant: lost participant controller/diana"), std::string::npos) << message;
  EXPECT_EQ(failure_message(s, 1, 1).find("; plant:"), std::string::npos);  // the plant itself failed: once
}

TEST_F(SupervisorTest, TheDeadlineEndsEveryChild) {
  Supervisor s(quick());
  s.start(child("controller/a", kSleep));
  s.start(child("switch/team", kDeaf));
  s.start(child("plant", kSleep));
  const auto start = std::chrono::steady_clock::now();
  const auto failed = s.supervise(2, {}, milliseconds(200));
  EXPECT_TRUE(s.timed_out());
  EXPECT_FALSE(failed.has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(3000));
  for (const Child& c : s.children()) EXPECT_TRUE(gone(c.pid)) << c.spec.role << " (pid " << c.pid << ")";
  const int deaf = s.children()[1].wait_status;
  EXPECT_TRUE(WIFSIGNALED(deaf) && WTERMSIG(deaf) == SIGKILL);  // SIGTERM did not end it: SIGKILL did
}

TEST_F(SupervisorTest, ThePlantsSuccessEndsTheOthersAndAStragglerIsTheFailure) {
  Supervisor s(quick());
  s.start(child("controller/a", "exit 0"));
  s.start(child("switch/team", kDeaf));
  s.start(child("plant", "sleep 0.1; exit 0"));
  const auto failed = s.supervise(2, {}, kDeadline);
  EXPECT_FALSE(s.timed_out());
  ASSERT_EQ(failed, std::optional<std::size_t>(1));
  EXPECT_TRUE(gone(s.children()[1].pid));
  EXPECT_NE(s.describe_end(1).find("switch/team (pid"), std::string::npos);
  EXPECT_NE(s.describe_end(1).find("was killed by signal 9"), std::string::npos) << s.describe_end(1);
}

TEST_F(SupervisorTest, EveryChildEndingWellIsNoFailure) {
  Supervisor s(quick());
  s.start(child("controller/a", "exit 0"));
  s.start(child("plant", "sleep 0.1; exit 0"));
  EXPECT_FALSE(s.supervise(1, {}, kDeadline).has_value());
  for (const Child& c : s.children()) EXPECT_TRUE(c.exited_ok()) << c.spec.role;
}

TEST_F(SupervisorTest, AStopRequestSendsSigtermToEveryChildOnce) {
  Supervisor s(quick());
  s.start(child("controller/a", kSleep));
  s.start(child("plant", kSleep));
  int asked = 0;
  (void)s.supervise(1, {{}, [&] { return ++asked > 0; }}, kDeadline);
  EXPECT_FALSE(s.timed_out());
  for (const Child& c : s.children())
    EXPECT_TRUE(WIFSIGNALED(c.wait_status) && WTERMSIG(c.wait_status) == SIGTERM) << c.spec.role;
  EXPECT_EQ(asked, 1);  // asked until it said yes, then no more
}

TEST_F(SupervisorTest, AChildThatCannotStartExitsWith127AndSaysSoInItsLog) {
  Supervisor s(quick());
  const fs::path log = dir_ / "plant.log";
  s.start({"plant", {(dir_ / "no-such-binary").string()}, log, dir_ / "plant.json"});
  ASSERT_EQ(s.supervise(0, {}, kDeadline), std::optional<std::size_t>(0));
  EXPECT_NE(s.describe_end(0).find("exited with status 127"), std::string::npos) << s.describe_end(0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("cannot start"), std::string::npos) << text;
}

TEST_F(SupervisorTest, TheDestructorStopsWhatStillRuns) {
  pid_t pid = -1;
  {
    Supervisor s(quick());
    s.start(child("plant", kDeaf));
    pid = s.children()[0].pid;
    ASSERT_FALSE(gone(pid));
  }
  EXPECT_TRUE(gone(pid));
}

}  // namespace
}  // namespace tdswitch::launch
