// The RAII wrappers: a writer -> reader round trip of every topic type between two participants of
// one process over the loopback config, late joiners of the transient-local topics, draining a
// reader, matched-count waits, the shutdown guard and signals, and the error messages.
#include "runtime/dds.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"
#include "test_support.hpp"

namespace tdswitch::runtime {
namespace {

using namespace std::chrono_literals;
using testing::unique_run_id;

char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }

// Two participants of one run, a writer in one and a reader in the other, matched.
template <class T>
struct Link {
  explicit Link(const std::string& run_id)
      : run(run_id),
        sender(participant_options(run, "sender")),
        receiver(participant_options(run, "receiver")),
        publisher(sender, partition_qos(run)),
        subscriber(receiver, partition_qos(run)),
        writer_topic(make_topic<T>(sender)),
        reader_topic(make_topic<T>(receiver)),
        writer(make_writer(publisher, writer_topic)),
        reader(make_reader(subscriber, reader_topic)),
        waitset(receiver) {
    waitset.attach(reader, 1);
  }
  bool matched() { return writer.wait_for_readers(1, 10s) && reader.wait_for_writers(1, 10s); }
  // Takes until `want` samples arrived or 10 s passed; `rewrite` is called after each empty wait
  // (best-effort topics may drop).
  template <class OnSample, class Rewrite>
  int receive(int want, OnSample&& on_sample, Rewrite&& rewrite) {
    int got = 0;
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (got < want && std::chrono::steady_clock::now() < end) {
      if (waitset.wait(100ms).timed_out()) rewrite();
      got += static_cast<int>(reader.take_each([&](const T& s, const dds_sample_info_t&) { on_sample(s); }));
    }
    return got;
  }
  template <class OnSample>
  int receive(int want, OnSample&& on_sample) {
    return receive(want, std::forward<OnSample>(on_sample), [] {});
  }

  std::string run;
  Participant sender;
  Participant receiver;
  Publisher publisher;
  Subscriber subscriber;
  Topic<T> writer_topic;
  Topic<T> reader_topic;
  Writer<T> writer;
  Reader<T> reader;
  WaitSet waitset;
};

TEST(DdsRoundTrip, EpisodeStart) {
  Link<tdswitch_msg_EpisodeStart> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  const std::string mass = "mass", friction = "friction", diana = "diana", sharon = "sharon";
  std::vector<tdswitch_msg_NamedValue> env{{c_str(mass), 1.5}, {c_str(friction), 0.25}};
  std::vector<tdswitch_msg_AgentLearning> learning{{c_str(diana), true}, {c_str(sharon), false}};
  tdswitch_msg_EpisodeStart s{};
  s.run = c_str(link.run);
  s.episode = 42;
  s.environment = {static_cast<uint32_t>(env.size()), static_cast<uint32_t>(env.size()), env.data(), false};
  s.environment_changed = true;
  s.learning = {static_cast<uint32_t>(learning.size()), static_cast<uint32_t>(learning.size()), learning.data(), false};
  link.writer.write(s);
  const int got = link.receive(1, [&](const tdswitch_msg_EpisodeStart& r) {
    EXPECT_STREQ(r.run, link.run.c_str());
    EXPECT_EQ(r.episode, 42);
    ASSERT_EQ(r.environment._length, 2u);
    EXPECT_STREQ(r.environment._buffer[0].name, "mass");
    EXPECT_EQ(r.environment._buffer[0].value, 1.5);
    EXPECT_STREQ(r.environment._buffer[1].name, "friction");
    EXPECT_EQ(r.environment._buffer[1].value, 0.25);
    EXPECT_TRUE(r.environment_changed);
    ASSERT_EQ(r.learning._length, 2u);
    EXPECT_STREQ(r.learning._buffer[0].agent, "diana");
    EXPECT_TRUE(r.learning._buffer[0].learning_on);
    EXPECT_STREQ(r.learning._buffer[1].agent, "sharon");
    EXPECT_FALSE(r.learning._buffer[1].learning_on);
  });
  EXPECT_EQ(got, 1);
}

TEST(DdsRoundTrip, AgentObservation) {
  Link<tdswitch_msg_AgentObservation> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  const std::string agent = "diana";
  std::vector<double> obs{0.5, -1.25, 3.0, 1e-9};
  tdswitch_msg_AgentObservation s{};
  s.agent = c_str(agent);
  s.run = c_str(link.run);
  s.episode = 3;
  s.step = 17;
  s.status = tdswitch_msg_STEP_TIMEOUT;
  s.observation = {static_cast<uint32_t>(obs.size()), static_cast<uint32_t>(obs.size()), obs.data(), false};
  s.reward = -0.75;
  link.writer.write(s);
  const int got = link.receive(1, [&](const tdswitch_msg_AgentObservation& r) {
    EXPECT_STREQ(r.agent, "diana");
    EXPECT_STREQ(r.run, link.run.c_str());
    EXPECT_EQ(r.episode, 3);
    EXPECT_EQ(r.step, 17);
    EXPECT_EQ(r.status, tdswitch_msg_STEP_TIMEOUT);
    ASSERT_EQ(r.observation._length, 4u);
    for (std::size_t i = 0; i < obs.size(); ++i) EXPECT_EQ(r.observation._buffer[i], obs[i]);
    EXPECT_EQ(r.reward, -0.75);
  });
  EXPECT_EQ(got, 1);
}

TEST(DdsRoundTrip, AgentCommand) {
  Link<tdswitch_msg_AgentCommand> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  const std::string agent = "sharon";
  tdswitch_msg_AgentCommand s{c_str(agent), c_str(link.run), 5, 99, 0.125, -2.5};
  link.writer.write(s);
  const int got = link.receive(1, [&](const tdswitch_msg_AgentCommand& r) {
    EXPECT_STREQ(r.agent, "sharon");
    EXPECT_STREQ(r.run, link.run.c_str());
    EXPECT_EQ(r.episode, 5);
    EXPECT_EQ(r.step, 99);
    EXPECT_EQ(r.action, 0.125);
    EXPECT_EQ(r.td, -2.5);
  });
  EXPECT_EQ(got, 1);
}

TEST(DdsRoundTrip, EpisodeReport) {
  Link<tdswitch_msg_EpisodeReport> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  const std::string agent = "diana", outcome = "success";
  tdswitch_msg_EpisodeReport s{};
  s.agent = c_str(agent);
  s.run = c_str(link.run);
  s.episode = 1000;
  s.td_mean = 0.01;
  s.td_std = 0.2;
  s.td_count = 123;
  s.episode_return = 4.5;
  s.steps = 124;
  s.outcome = c_str(outcome);
  s.success = true;
  s.learning_on = true;
  link.writer.write(s);
  const int got = link.receive(1, [&](const tdswitch_msg_EpisodeReport& r) {
    EXPECT_STREQ(r.agent, "diana");
    EXPECT_STREQ(r.run, link.run.c_str());
    EXPECT_EQ(r.episode, 1000);
    EXPECT_EQ(r.td_mean, 0.01);
    EXPECT_EQ(r.td_std, 0.2);
    EXPECT_EQ(r.td_count, 123);
    EXPECT_EQ(r.episode_return, 4.5);
    EXPECT_EQ(r.steps, 124);
    EXPECT_STREQ(r.outcome, "success");
    EXPECT_TRUE(r.success);
    EXPECT_TRUE(r.learning_on);
  });
  EXPECT_EQ(got, 1);
}

TEST(DdsRoundTrip, SwitchDecision) {
  Link<tdswitch_msg_SwitchDecision> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  const std::string agent = "sharon";
  tdswitch_msg_SwitchDecision s{c_str(agent), c_str(link.run), 12, true, 0.875, -1.0};
  link.writer.write(s);
  const int got = link.receive(1, [&](const tdswitch_msg_SwitchDecision& r) {
    EXPECT_STREQ(r.agent, "sharon");
    EXPECT_STREQ(r.run, link.run.c_str());
    EXPECT_EQ(r.episode, 12);
    EXPECT_TRUE(r.learning_on);
    EXPECT_EQ(r.hlp_output, 0.875);
    EXPECT_EQ(r.hlp_reward, -1.0);
  });
  EXPECT_EQ(got, 1);
}

TEST(DdsRoundTrip, LoopStats) {
  Link<tdswitch_msg_LoopStats> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  const std::string participant = "controller/diana", process = "tdswitch-controller";
  tdswitch_msg_LoopStats s{};
  s.participant = c_str(participant);
  s.run = c_str(link.run);
  s.process = c_str(process);
  s.pid = 4242;
  s.nominal_period_ns = 10'000'000;
  s.iterations = 200;
  s.period = {9'900'000, 10'000'000, 10'300'000, 12'000'000};
  s.lateness = {50'000, 80'000, 300'000, 2'000'000};
  s.exec = {1'000, 2'000, 5'000, 9'000};
  s.missed_periods = 2;
  s.deadline_misses = 1;
  link.writer.write(s);
  // Best-effort: written again after every empty 100 ms wait.
  const int got = link.receive(
      1,
      [&](const tdswitch_msg_LoopStats& r) {
        EXPECT_STREQ(r.participant, "controller/diana");
        EXPECT_STREQ(r.run, link.run.c_str());
        EXPECT_STREQ(r.process, "tdswitch-controller");
        EXPECT_EQ(r.pid, 4242);
        EXPECT_EQ(r.nominal_period_ns, 10'000'000);
        EXPECT_EQ(r.iterations, 200u);
        EXPECT_EQ(r.period.median_ns, 10'000'000);
        EXPECT_EQ(r.lateness.p99_ns, 300'000);
        EXPECT_EQ(r.exec.max_ns, 9'000);
        EXPECT_EQ(r.missed_periods, 2u);
        EXPECT_EQ(r.deadline_misses, 1u);
      },
      [&] { link.writer.write(s); });
  EXPECT_GE(got, 1);
}

// EpisodeStart is transient-local, keep-last 1 per run: a late joiner gets the current episode.
TEST(DdsLateJoiner, EpisodeStartGivesTheLatestEpisode) {
  const std::string run = unique_run_id();
  Participant plant(participant_options(run, "plant"));
  Participant monitor(participant_options(run, "monitor"));
  Publisher publisher(plant, partition_qos(run));
  auto topic = make_topic<tdswitch_msg_EpisodeStart>(plant);
  auto writer = make_writer(publisher, topic);
  tdswitch_msg_EpisodeStart s{};
  s.run = c_str(run);
  for (int e = 1; e <= 3; ++e) {
    s.episode = e;
    writer.write(s);
  }
  Subscriber subscriber(monitor, partition_qos(run));
  auto rtopic = make_topic<tdswitch_msg_EpisodeStart>(monitor);
  auto reader = make_reader(subscriber, rtopic);
  WaitSet waitset(monitor);
  waitset.attach(reader, 1);
  std::vector<int> episodes;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (episodes.empty() && std::chrono::steady_clock::now() < end) {
    waitset.wait(100ms);
    reader.take_each([&](const tdswitch_msg_EpisodeStart& r, const dds_sample_info_t&) { episodes.push_back(r.episode); });
  }
  EXPECT_EQ(episodes, std::vector<int>{3});
}

// EpisodeReport is transient-local, keep-last 64 per agent: a late joiner gets the last 64.
TEST(DdsLateJoiner, EpisodeReportGivesTheLast64Episodes) {
  const std::string run = unique_run_id();
  Participant controller(participant_options(run, "controller/diana"));
  Participant monitor(participant_options(run, "monitor"));
  Publisher publisher(controller, partition_qos(run));
  auto topic = make_topic<tdswitch_msg_EpisodeReport>(controller);
  auto writer = make_writer(publisher, topic);
  const std::string agent = "diana", outcome = "timeout";
  tdswitch_msg_EpisodeReport s{};
  s.agent = c_str(agent);
  s.run = c_str(run);
  s.outcome = c_str(outcome);
  for (int e = 1; e <= 70; ++e) {
    s.episode = e;
    writer.write(s);
  }
  Subscriber subscriber(monitor, partition_qos(run));
  auto rtopic = make_topic<tdswitch_msg_EpisodeReport>(monitor);
  auto reader = make_reader(subscriber, rtopic);
  WaitSet waitset(monitor);
  waitset.attach(reader, 1);
  std::vector<int> episodes;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (episodes.size() < 64 && std::chrono::steady_clock::now() < end) {
    waitset.wait(100ms);
    reader.take_each([&](const tdswitch_msg_EpisodeReport& r, const dds_sample_info_t&) { episodes.push_back(r.episode); });
  }
  ASSERT_EQ(episodes.size(), 64u);
  for (std::size_t i = 0; i < episodes.size(); ++i) EXPECT_EQ(episodes[i], static_cast<int>(i) + 7);
}

// More samples than one batch: take_each drains them all, and the read condition is then quiet.
TEST(DdsReader, TakeEachDrainsTheReader) {
  Link<tdswitch_msg_AgentCommand> link(unique_run_id());
  ASSERT_TRUE(link.matched());
  constexpr int kAgents = 40;  // keep-last 1 per agent: 40 instances, 40 samples
  std::vector<std::string> names;
  for (int a = 0; a < kAgents; ++a) names.push_back("agent" + std::to_string(a));
  for (int a = 0; a < kAgents; ++a) {
    tdswitch_msg_AgentCommand s{c_str(names[static_cast<std::size_t>(a)]), c_str(link.run), 1, a, 0.0, 0.0};
    link.writer.write(s);
  }
  ASSERT_TRUE(link.writer.wait_for_acks(10s));
  // Everything acknowledged is in the reader: wait until the read condition says so.
  ASSERT_FALSE(link.waitset.wait(10s).timed_out());
  std::vector<int> steps;
  const std::size_t n = link.reader.take_each(
      [&](const tdswitch_msg_AgentCommand& r, const dds_sample_info_t&) { steps.push_back(r.step); });
  EXPECT_GE(n, Reader<tdswitch_msg_AgentCommand>::kBatch);
  // Late arrivals (none expected once acknowledged) would show up here.
  link.reader.take_each([&](const tdswitch_msg_AgentCommand& r, const dds_sample_info_t&) { steps.push_back(r.step); });
  EXPECT_EQ(steps.size(), static_cast<std::size_t>(kAgents));
  EXPECT_TRUE(link.waitset.wait(50ms).timed_out());
}

TEST(DdsMatched, WaitTimesOutWithoutPeers) {
  const std::string run = unique_run_id();
  Participant p(participant_options(run, "lonely"));
  Publisher publisher(p, partition_qos(run));
  auto topic = make_topic<tdswitch_msg_AgentCommand>(p);
  auto writer = make_writer(publisher, topic);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(writer.wait_for_readers(1, 300ms));
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_GE(waited, 290ms);
  EXPECT_LT(waited, 5s);
  EXPECT_EQ(writer.matched_readers(), 0u);
}

TEST(DdsWaitSet, ShutdownGuardWakesAWait) {
  Participant p;
  WaitSet waitset(p);
  EXPECT_TRUE(waitset.wait(10ms).timed_out());
  std::thread other([&] {
    std::this_thread::sleep_for(50ms);
    waitset.request_shutdown();
  });
  const auto start = std::chrono::steady_clock::now();
  const WaitResult r = waitset.wait(10s);
  other.join();
  EXPECT_TRUE(r.shutdown);
  EXPECT_TRUE(r.triggered.empty());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_TRUE(waitset.shutdown_requested());
  EXPECT_TRUE(waitset.wait(0ms).shutdown);  // it stays set
}

TEST(DdsWaitSet, GuardConditionTokenIsReported) {
  Participant p;
  WaitSet waitset(p);
  GuardCondition guard(p);
  waitset.attach(guard, 77);
  guard.set(true);
  const WaitResult r = waitset.wait(5s);
  ASSERT_EQ(r.triggered.size(), 1u);
  EXPECT_EQ(r.triggered[0], 77);
  EXPECT_FALSE(r.shutdown);
  EXPECT_TRUE(guard.take());
  EXPECT_FALSE(guard.triggered());
}

TEST(DdsSignals, SigtermSetsTheShutdownGuard) {
  Participant p;
  WaitSet waitset(p);
  StopSignal stop;
  ShutdownOnSignal signals(stop.token());
  signals.notify(waitset);
  ASSERT_EQ(::raise(SIGTERM), 0);
  const WaitResult r = waitset.wait(10s);
  EXPECT_TRUE(r.shutdown);
  EXPECT_EQ(signals.signal_number(), SIGTERM);
}

TEST(DdsSignals, AWaitsetNotifiedAfterTheStopIsShutAtOnce) {
  Participant p;
  WaitSet waitset(p);
  StopSignal stop;
  ASSERT_EQ(::raise(SIGINT), 0);
  ShutdownOnSignal signals(stop.token());
  signals.notify(waitset);
  EXPECT_TRUE(waitset.wait(10s).shutdown);
}

TEST(DdsErrors, FailuresNameWhatWasBeingDoneTheCallAndTheReturnCode) {
  Participant p;
  try {
    Topic<tdswitch_msg_AgentCommand> bad(p, tdswitch_msg_AgentCommand_desc, "bad*name");
    FAIL() << "an invalid topic name was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dds: creating topic bad*name: dds_create_topic: "), std::string::npos) << what;
    EXPECT_NE(what.find(retcode_name(DDS_RETCODE_BAD_PARAMETER)), std::string::npos) << what;
  }
  try {
    check(DDS_RETCODE_TIMEOUT, "dds_wait_for_acks", "x");
    FAIL() << "a negative return code passed";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "dds: x: dds_wait_for_acks: " + retcode_name(DDS_RETCODE_TIMEOUT));
  }
  EXPECT_EQ(check(5, "dds_take", "x"), 5);
}

TEST(DdsParticipant, IdentityIsUserDataAndEntityName) {
  const std::string run = unique_run_id();
  Participant p(participant_options(run, "plant"));
  const Qos qos = Qos::of(p.handle());
  void* data = nullptr;
  size_t size = 0;
  ASSERT_TRUE(dds_qget_userdata(qos.get(), &data, &size));
  EXPECT_EQ(std::string(static_cast<const char*>(data), size), "tdswitch:" + run + ":plant");
  dds_free(data);
  char* name = nullptr;
  ASSERT_TRUE(dds_qget_entity_name(qos.get(), &name));
  EXPECT_STREQ(name, ("tdswitch:" + run + ":plant").c_str());
  dds_free(name);
  EXPECT_EQ(p.config().origin, default_domain_config().origin);
}

}  // namespace
}  // namespace tdswitch::runtime
