// tdswitch-monitor's commands against a fake run of participants in this process (the runtime's DDS
// classes), on a run (partition) of its own: the exact text of their output lines, their exit codes,
// and a bad argument refused with a message that names it.
#include "monitor/commands.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"
#include "runtime/test_support.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::monitor {
namespace {

using namespace std::chrono_literals;
using namespace tdswitch::runtime;

using runtime::testing::unique_run_id;

// A command's exit code and what it wrote.
struct Output {
  int code = -1;
  std::string out;
  std::string err;
};

template <class Command>
Output run_command(Command&& command) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  Output o;
  o.code = command();
  std::fflush(stdout);
  std::fflush(stderr);
  o.out = ::testing::internal::GetCapturedStdout();
  o.err = ::testing::internal::GetCapturedStderr();
  return o;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

bool has_line(const std::string& text, const std::string& line) {
  for (const auto& l : lines_of(text))
    if (l == line) return true;
  return false;
}

CommonOptions common(const std::string& run, double timeout_s = 10.0) {
  CommonOptions c;
  c.run = run;
  c.timeout_s = timeout_s;
  return c;
}

// A started run: the plant with its EpisodeStart writer (episode 3 published, transient-local) and
// its LoopStats writer (what tells a monitor the run has started), and agent a's controller reading
// the EpisodeStart.
class FakeRun final {
 public:
  FakeRun()
      : run_(unique_run_id()),
        plant_(participant_options(run_, "plant")),
        controller_(participant_options(run_, "controller/a")),
        plant_publisher_(plant_, partition_qos(run_)),
        controller_subscriber_(controller_, partition_qos(run_)),
        start_topic_(make_topic<tdswitch_msg_EpisodeStart>(plant_)),
        stats_topic_(make_topic<tdswitch_msg_LoopStats>(plant_)),
        controller_start_topic_(make_topic<tdswitch_msg_EpisodeStart>(controller_)),
        start_writer_(make_writer(plant_publisher_, start_topic_)),
        stats_writer_(make_writer(plant_publisher_, stats_topic_)),
        start_reader_(make_reader(controller_subscriber_, controller_start_topic_)) {
    EXPECT_TRUE(start_writer_.wait_for_readers(1, 10s));
    tdswitch_msg_NamedValue mass{const_cast<char*>("mass"), 1.5};
    tdswitch_msg_AgentLearning learning{const_cast<char*>("a"), true};
    tdswitch_msg_EpisodeStart s{};
    s.run = const_cast<char*>(run_.c_str());
    s.episode = 3;
    s.environment._maximum = s.environment._length = 1;
    s.environment._buffer = &mass;
    s.environment_changed = true;
    s.learning._maximum = s.learning._length = 1;
    s.learning._buffer = &learning;
    start_writer_.write(s);
  }
  const std::string& run() const { return run_; }

 private:
  std::string run_;
  Participant plant_;
  Participant controller_;
  Publisher plant_publisher_;
  Subscriber controller_subscriber_;
  Topic<tdswitch_msg_EpisodeStart> start_topic_;
  Topic<tdswitch_msg_LoopStats> stats_topic_;
  Topic<tdswitch_msg_EpisodeStart> controller_start_topic_;
  Writer<tdswitch_msg_EpisodeStart> start_writer_;
  Writer<tdswitch_msg_LoopStats> stats_writer_;
  Reader<tdswitch_msg_EpisodeStart> start_reader_;
};

// ---- bad arguments: refused before any DDS, exit 2, the argument named ------------------------------

TEST(MonitorCommands, AnUnknownTopicIsRefusedNamingItAndTheKnownOnes) {
  EchoOptions echo;
  echo.topic = "NoSuchTopic";
  const Output o = run_command([&] { return echo_command(common("any"), echo); });
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err,
            "tdswitch-monitor: error: unknown topic 'NoSuchTopic' (known: EpisodeStart, AgentObservation, "
            "AgentCommand, EpisodeReport, SwitchDecision, LoopStats, EpisodeResult)\n");
}

TEST(MonitorCommands, HzRefusesAnEmptyWindowAndAnUnknownTopic) {
  HzOptions hz;
  hz.topic = "AgentCommand";
  hz.window = 0;
  Output o = run_command([&] { return hz_command(common("any"), hz); });
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "tdswitch-monitor: error: --window: must be at least 1\n");
  hz.topic = "Commands";
  hz.window = 10;
  o = run_command([&] { return hz_command(common("any"), hz); });
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("unknown topic 'Commands'"), std::string::npos) << o.err;
}

TEST(MonitorCommands, RecordRefusesAnUnknownTopicAmongOthersAndAnUnwritableFile) {
  RecordOptions record;
  record.topics = {"EpisodeStart", "tdswitch_Nope"};
  record.out = (std::filesystem::temp_directory_path() / (unique_run_id() + ".csv")).string();
  Output o = run_command([&] { return record_command(common("any"), record); });
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("unknown topic 'tdswitch_Nope'"), std::string::npos) << o.err;
  EXPECT_FALSE(std::filesystem::exists(record.out)) << "a file was made for refused arguments";

  record.topics = {"EpisodeStart"};
  record.out = "/nonexistent-folder-of-the-test/out.csv";
  o = run_command([&] { return record_command(common("any"), record); });
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "tdswitch-monitor: error: cannot write '/nonexistent-folder-of-the-test/out.csv'\n");
}

TEST(MonitorCommands, ARunThatIsNotVisibleIsNamedAndExitsOne) {
  const std::string run = unique_run_id();
  Output o = run_command([&] { return list_command(common(run, 0.5)); });
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "tdswitch-monitor: error: run '" + run + "' is not visible in domain 0 after 0.5 s\n");
  // A watch names the runs it sees instead (other tests' runs, if any: not checked).
  EchoOptions echo;
  echo.topic = "EpisodeStart";
  o = run_command([&] { return echo_command(common(run, 0.5), echo); });
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(o.out, "");
  const std::string expected = "tdswitch-monitor: error: run '" + run + "' is not visible in domain 0 after 0.5 s (visible: ";
  EXPECT_EQ(o.err.rfind(expected, 0), 0u) << o.err;
}

// ---- against the fake run ---------------------------------------------------------------------------

TEST(MonitorCommands, ListShowsTheRunsParticipantsTopicsAndMatches) {
  FakeRun fake;
  const std::string& run = fake.run();
  const Output o = run_command([&] { return list_command(common(run)); });
  ASSERT_EQ(o.code, 0) << o.err;
  const auto lines = lines_of(o.out);
  ASSERT_GE(lines.size(), 2u) << o.out;
  EXPECT_EQ(lines[0], "run " + run + " (domain 0, partition tdswitch." + run + ")");
  EXPECT_EQ(lines[1], "  participants (2):");
  // Sorted by role; the process as Cyclone announces it, this process's pid.
  const std::string pid = std::to_string(::getpid());
  ASSERT_GE(lines.size(), 4u) << o.out;
  EXPECT_TRUE(std::regex_match(lines[2], std::regex("    controller/a +[^ ]+ +pid " + pid + " +host [^ ]+"))) << lines[2];
  EXPECT_TRUE(std::regex_match(lines[3], std::regex("    plant {14}[^ ]+ +pid " + pid + " +host [^ ]+"))) << lines[3];
  EXPECT_TRUE(has_line(o.out, "  topics (2):")) << o.out;
  EXPECT_TRUE(has_line(o.out, "    tdswitch_EpisodeStart  type tdswitch::msg::EpisodeStart  reliable transient-local keep-last 1"))
      << o.out;
  EXPECT_TRUE(has_line(o.out, "      reader controller/a       <- plant")) << o.out;
  EXPECT_TRUE(has_line(o.out, "      writer plant              -> controller/a")) << o.out;
  EXPECT_TRUE(has_line(o.out, "      writer plant              -> (not matched)")) << o.out;  // LoopStats
}

TEST(MonitorCommands, EchoPrintsASampleAsOneLineOfFields) {
  FakeRun fake;
  EchoOptions echo;
  echo.topic = "EpisodeStart";
  echo.count = 1;
  const Output o = run_command([&] { return echo_command(common(fake.run()), echo); });
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "EpisodeStart run=" + fake.run() +
                       " episode=3 environment=[mass=1.5] environment_changed=true learning=[a=true]\n");
}

TEST(MonitorCommands, EchoJsonPrintsTheTopicTheSourceTimeAndTheFields) {
  FakeRun fake;
  EchoOptions echo;
  echo.topic = "tdswitch_episodestart";  // the topic's full name, any case
  echo.count = 1;
  echo.json = true;
  const Output o = run_command([&] { return echo_command(common(fake.run()), echo); });
  ASSERT_EQ(o.code, 0) << o.err;
  const auto lines = lines_of(o.out);
  ASSERT_EQ(lines.size(), 1u) << o.out;
  const auto j = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(j.at("topic"), "EpisodeStart");
  EXPECT_GT(j.at("source_time").get<double>(), 0.0);
  EXPECT_EQ(j.at("run"), fake.run());
  EXPECT_EQ(j.at("episode"), 3);
  EXPECT_EQ(j.at("environment").at(0).at("value"), 1.5);
  EXPECT_EQ(j.at("learning").at(0).at("agent"), "a");
}

TEST(MonitorCommands, RecordWritesTheHeaderAndOneRowPerSample) {
  FakeRun fake;
  RecordOptions record;
  record.topics = {"EpisodeStart"};
  record.count = 1;
  record.out = (std::filesystem::temp_directory_path() / (fake.run() + ".csv")).string();
  const Output o = run_command([&] { return record_command(common(fake.run()), record); });
  std::ifstream in(record.out);
  std::stringstream csv;
  csv << in.rdbuf();
  std::filesystem::remove(record.out);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err, "tdswitch-monitor: 1 samples written to " + record.out + "\n");
  const auto rows = lines_of(csv.str());
  ASSERT_EQ(rows.size(), 2u) << csv.str();
  EXPECT_EQ(rows[0], "topic,source_time,run,episode,environment,environment_changed,learning");
  EXPECT_TRUE(std::regex_match(rows[1], std::regex("EpisodeStart,[0-9]+\\.[0-9]{9}," + fake.run() +
                                                   ",3,mass=1.5,true,a=true")))
      << rows[1];
}

}  // namespace
}  // namespace tdswitch::monitor
