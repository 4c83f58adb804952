// The QoS profiles have the settings of docs/design.md 8.2, read back from real entities (dds_get_qos,
// dds_qget_*), and the partition "tdswitch.<run>" isolates runs.
#include "runtime/qos.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"
#include "test_support.hpp"

namespace tdswitch::runtime {
namespace {

using namespace std::chrono_literals;
using testing::unique_run_id;

// The one table (runtime/topic_table.hpp) in Cyclone's terms: what every entity must read back.
dds_reliability_kind_t reliability_of(const TopicSpec& s) {
  return s.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT;
}
dds_durability_kind_t durability_of(const TopicSpec& s) {
  return s.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE;
}

// Every policy runtime/qos sets, read back with dds_qget_* and compared with the table's values.
void expect_profile(const dds_qos_t* qos, const TopicSpec& e, dds_duration_t deadline, const std::string& where) {
  SCOPED_TRACE(where + " " + std::string(e.name));
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  ASSERT_TRUE(dds_qget_reliability(qos, &reliability, &blocking));
  EXPECT_EQ(reliability, reliability_of(e));
  EXPECT_EQ(blocking, to_dds_duration(kReliableMaxBlocking));
  dds_durability_kind_t durability{};
  ASSERT_TRUE(dds_qget_durability(qos, &durability));
  EXPECT_EQ(durability, durability_of(e));
  dds_history_kind_t history{};
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(qos, &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, e.depth);
  if (e.transient_local && where.find("reader") == std::string::npos) {
    // What late joiners get (Cyclone keeps durability_service.history for them).
    dds_duration_t cleanup = -1;
    dds_history_kind_t service_history{};
    int32_t service_depth = 0, samples = 0, instances = 0, per_instance = 0;
    ASSERT_TRUE(dds_qget_durability_service(qos, &cleanup, &service_history, &service_depth, &samples, &instances,
                                            &per_instance));
    EXPECT_EQ(service_history, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(service_depth, e.depth);
  }
  dds_duration_t got_deadline = 0;
  ASSERT_TRUE(dds_qget_deadline(qos, &got_deadline));
  EXPECT_EQ(got_deadline, deadline);
  dds_duration_t budget = -1;
  ASSERT_TRUE(dds_qget_latency_budget(qos, &budget));
  EXPECT_EQ(budget, 0);
  uint32_t representations = 0;
  dds_data_representation_id_t* ids = nullptr;
  ASSERT_TRUE(dds_qget_data_representation(qos, &representations, &ids));
  ASSERT_EQ(representations, 1u);
  EXPECT_EQ(ids[0], DDS_DATA_REPRESENTATION_XCDR1);
  dds_free(ids);
}

dds_duration_t expected_deadline(const TopicSpec& e, Pacing pacing, std::chrono::nanoseconds period) {
  return pacing == Pacing::kRealtime && e.deadline_in_realtime ? period.count() : DDS_INFINITY;
}

std::vector<std::string> partitions_of(dds_entity_t entity) {
  const Qos qos = Qos::of(entity);
  uint32_t n = 0;
  char** names = nullptr;
  std::vector<std::string> out;
  if (!dds_qget_partition(qos.get(), &n, &names)) return out;
  for (uint32_t i = 0; i < n; ++i) {
    out.emplace_back(names[i]);
    dds_free(names[i]);
  }
  dds_free(names);
  return out;
}

// One writer and one reader of every topic, made as the processes make them; their QoS read back.
template <class T>
void check_entities(const Participant& p, const Publisher& pub, const Subscriber& sub, Pacing pacing,
                    std::chrono::nanoseconds period) {
  const TopicSpec& e = topic_spec(TopicTraits<T>::kind);
  const dds_duration_t deadline = expected_deadline(e, pacing, period);
  auto topic = make_topic<T>(p, pacing, period);
  auto writer = make_writer(pub, topic, pacing, period);
  auto reader = make_reader(sub, topic, pacing, period);
  const std::string mode = pacing == Pacing::kRealtime ? "realtime" : "lockstep";
  expect_profile(Qos::of(topic.handle()).get(), e, deadline, mode + " topic");
  expect_profile(Qos::of(writer.handle()).get(), e, deadline, mode + " writer");
  expect_profile(Qos::of(reader.handle()).get(), e, deadline, mode + " reader");
  EXPECT_EQ(topic.name(), e.name);
  EXPECT_EQ(std::string_view(TopicTraits<T>::descriptor().m_typename), e.type_name) << "the IDL's type name";
}

void check_all(Pacing pacing, std::chrono::nanoseconds period) {
  const std::string run = unique_run_id();
  Participant p(participant_options(run, "qos"));
  Publisher pub(p, partition_qos(run));
  Subscriber sub(p, partition_qos(run));
  check_entities<tdswitch_msg_EpisodeStart>(p, pub, sub, pacing, period);
  check_entities<tdswitch_msg_AgentObservation>(p, pub, sub, pacing, period);
  check_entities<tdswitch_msg_AgentCommand>(p, pub, sub, pacing, period);
  check_entities<tdswitch_msg_EpisodeReport>(p, pub, sub, pacing, period);
  check_entities<tdswitch_msg_SwitchDecision>(p, pub, sub, pacing, period);
  check_entities<tdswitch_msg_LoopStats>(p, pub, sub, pacing, period);
  check_entities<tdswitch_msg_EpisodeResult>(p, pub, sub, pacing, period);
  EXPECT_EQ(partitions_of(pub.handle()), std::vector<std::string>{"tdswitch." + run});
  EXPECT_EQ(partitions_of(sub.handle()), std::vector<std::string>{"tdswitch." + run});
}

TEST(QosProfiles, LockstepEntitiesHaveTheDocumentedSettings) { check_all(Pacing::kLockstep, {}); }

TEST(QosProfiles, RealtimeSetsDeadlineToThePeriodOnObservationAndCommand) {
  check_all(Pacing::kRealtime, std::chrono::milliseconds(10));
}

TEST(QosProfiles, RealtimeNeedsAPeriod) {
  EXPECT_THROW(topic_profile(TopicKind::kAgentCommand, Pacing::kRealtime, {}), std::invalid_argument);
  EXPECT_THROW(topic_profile(TopicKind::kAgentObservation, Pacing::kRealtime, -1ms), std::invalid_argument);
  EXPECT_NO_THROW(topic_profile(TopicKind::kEpisodeStart, Pacing::kRealtime, {}));  // no deadline there
}

// make_qos of each topic's profile, read back: the table's values, in both pacings.
TEST(QosProfiles, CycloneQosEqualsTheTable) {
  ASSERT_EQ(kTopicTable.size(), kAllTopicKinds.size());
  for (const TopicSpec& e : kTopicTable) {
    for (const Pacing pacing : {Pacing::kLockstep, Pacing::kRealtime}) {
      const auto period = std::chrono::milliseconds(10);
      const Qos qos = make_qos(topic_profile(e.kind, pacing, period));
      expect_profile(qos.get(), e, expected_deadline(e, pacing, period),
                     pacing == Pacing::kRealtime ? "realtime qos" : "lockstep qos");
    }
  }
  std::set<std::string_view> names, types;
  for (const TopicSpec& e : kTopicTable) {
    names.insert(e.name);
    types.insert(e.type_name);
  }
  EXPECT_EQ(names.size(), kTopicTable.size());
  EXPECT_EQ(types.size(), kTopicTable.size());
}

// The deadline the table gives the step topics comes from step_qos_pacing: off without deploy.deadline_qos.
TEST(QosProfiles, StepDeadlineOnlyWithTheDeadlineQos) {
  EXPECT_EQ(topic_profile(TopicKind::kAgentCommand, step_qos_pacing(Pacing::kRealtime, false), 10ms).deadline,
            kNoDeadline);
  EXPECT_EQ(topic_profile(TopicKind::kAgentCommand, step_qos_pacing(Pacing::kRealtime, true), 10ms).deadline,
            std::chrono::nanoseconds(10ms));
}

TEST(QosRunId, ValidatedBecauseItBecomesAPartitionName) {
  EXPECT_EQ(partition_name("run-1.a_B"), "tdswitch.run-1.a_B");
  for (const char* bad : {"", "a*", "a?", "a[b]", "a\\b", "a:b", "a b", "a/b"}) {
    EXPECT_THROW(partition_name(bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW(validate_run_id(std::string(65, 'x')), std::invalid_argument);
  EXPECT_NO_THROW(validate_run_id(std::string(64, 'x')));
  try {
    validate_run_id("a*");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'a*'"), std::string::npos);
  }
}

// Readers in run A and run B, writers in both: each reader sees only its run's samples, and a
// reader never even matches the other run's writer.
TEST(QosPartition, IsolatesTwoRuns) {
  const std::string run_a = unique_run_id();
  const std::string run_b = unique_run_id();
  Participant pa(participant_options(run_a, "plant"));
  Participant pb(participant_options(run_b, "plant"));
  Publisher pub_a(pa, partition_qos(run_a));
  Publisher pub_b(pb, partition_qos(run_b));
  Subscriber sub_a(pa, partition_qos(run_a));
  Subscriber sub_b(pb, partition_qos(run_b));
  auto topic_a = make_topic<tdswitch_msg_AgentCommand>(pa);
  auto topic_b = make_topic<tdswitch_msg_AgentCommand>(pb);
  auto writer_a = make_writer(pub_a, topic_a);
  auto writer_b = make_writer(pub_b, topic_b);
  auto reader_a = make_reader(sub_a, topic_a);
  auto reader_b = make_reader(sub_b, topic_b);
  ASSERT_TRUE(reader_a.wait_for_writers(1, 10s));
  ASSERT_TRUE(reader_b.wait_for_writers(1, 10s));
  ASSERT_TRUE(writer_a.wait_for_readers(1, 10s));
  ASSERT_TRUE(writer_b.wait_for_readers(1, 10s));

  const std::string agent = "diana";
  for (int step = 0; step < 5; ++step) {
    tdswitch_msg_AgentCommand a{const_cast<char*>(agent.c_str()), const_cast<char*>(run_a.c_str()), 1, step, 1.0, 0.0};
    tdswitch_msg_AgentCommand b{const_cast<char*>(agent.c_str()), const_cast<char*>(run_b.c_str()), 1, step, 2.0, 0.0};
    writer_b.write(b);
    writer_a.write(a);
  }
  ASSERT_TRUE(writer_a.wait_for_acks(10s));
  ASSERT_TRUE(writer_b.wait_for_acks(10s));

  std::set<std::string> runs_seen_by_a;
  std::set<std::string> runs_seen_by_b;
  WaitSet ws(pa);
  ws.attach(reader_a, 1);
  const auto end = std::chrono::steady_clock::now() + 10s;
  while ((runs_seen_by_a.empty() || runs_seen_by_b.empty()) && std::chrono::steady_clock::now() < end) {
    ws.wait(50ms);
    reader_a.take_each([&](const tdswitch_msg_AgentCommand& s, const dds_sample_info_t&) { runs_seen_by_a.insert(s.run); });
    reader_b.take_each([&](const tdswitch_msg_AgentCommand& s, const dds_sample_info_t&) { runs_seen_by_b.insert(s.run); });
  }
  // B's samples were delivered (to B) by now; give stragglers a moment anyway.
  ws.wait(200ms);
  reader_a.take_each([&](const tdswitch_msg_AgentCommand& s, const dds_sample_info_t&) { runs_seen_by_a.insert(s.run); });
  EXPECT_EQ(runs_seen_by_a, std::set<std::string>{run_a});
  EXPECT_EQ(runs_seen_by_b, std::set<std::string>{run_b});
  EXPECT_EQ(reader_a.matched_writers(), 1u);
  EXPECT_EQ(writer_b.matched_readers(), 1u);
}

}  // namespace
}  // namespace tdswitch::runtime
