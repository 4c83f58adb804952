// docs/protocol.md's QoS tables against what runtime/qos builds: the document is the contract a
// third party writes a node from, so a QoS changed in the code and not in the document (or the
// reverse) fails here. Reads the tables from the source tree (TDSWITCH_SOURCE_DIR), reads the
// policies back from the dds_qos_t that make_qos builds.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/qos.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::runtime {
namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" `");
  const auto e = s.find_last_not_of(" `");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line.substr(1));
  std::string c;
  while (std::getline(in, c, '|')) out.push_back(trim(c));
  return out;
}

struct Doc {
  std::map<std::string, std::vector<std::string>> topics;  // topic -> its row
  std::vector<std::string> header;
  std::map<std::string, std::string> policies;             // policy -> value
};

Doc read_doc() {
  std::ifstream in(std::string(TDSWITCH_SOURCE_DIR) + "/docs/protocol.md");
  EXPECT_TRUE(in) << "docs/protocol.md not found under " << TDSWITCH_SOURCE_DIR;
  Doc d;
  std::string line;
  bool in_policies = false;
  while (std::getline(in, line)) {
    if (line.rfind("| topic | type |", 0) == 0) d.header = cells(line);
    if (line.rfind("| policy | value |", 0) == 0) in_policies = true;
    if (line.empty() || line[0] != '|') {
      in_policies = false;
      continue;
    }
    const auto c = cells(line);
    if (!c.empty() && c[0].rfind("tdswitch_", 0) == 0) d.topics[c[0]] = c;
    if (in_policies && c.size() == 2 && c[0] != "policy" && c[0].find("---") == std::string::npos) d.policies[c[0]] = c[1];
  }
  return d;
}

std::string column(const Doc& d, const std::vector<std::string>& row, const std::string& name) {
  for (std::size_t i = 0; i < d.header.size(); ++i)
    if (d.header[i] == name) return i < row.size() ? row[i] : "";
  ADD_FAILURE() << "docs/protocol.md's topic table has no column '" << name << "'";
  return "";
}

TEST(ProtocolDoc, EveryTopicIsInTheTableWithTheQosTheCodeBuilds) {
  const Doc doc = read_doc();
  ASSERT_EQ(doc.topics.size(), kAllTopicKinds.size()) << "one row per topic";
  for (const TopicKind kind : kAllTopicKinds) {
    const std::string name(topic_name(kind));
    SCOPED_TRACE(name);
    ASSERT_TRUE(doc.topics.count(name)) << name << " is missing from docs/protocol.md";
    const auto& row = doc.topics.at(name);
    EXPECT_EQ(column(doc, row, "type"), "tdswitch::msg::" + name.substr(std::string("tdswitch_").size()));

    const Qos qos = make_qos(topic_profile(kind));
    dds_reliability_kind_t rel{};
    dds_duration_t blocking = 0;
    ASSERT_TRUE(dds_qget_reliability(qos.get(), &rel, &blocking));
    EXPECT_EQ(column(doc, row, "reliability"), rel == DDS_RELIABILITY_RELIABLE ? "reliable" : "best-effort");
    dds_durability_kind_t dur{};
    ASSERT_TRUE(dds_qget_durability(qos.get(), &dur));
    EXPECT_EQ(column(doc, row, "durability"), dur == DDS_DURABILITY_TRANSIENT_LOCAL ? "transient-local" : "volatile");
    dds_history_kind_t hist{};
    int32_t depth = 0;
    ASSERT_TRUE(dds_qget_history(qos.get(), &hist, &depth));
    ASSERT_EQ(hist, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(column(doc, row, "history"), "keep-last " + std::to_string(depth));

    // The deadline: infinite in lockstep; in real time the period exactly where the table says so.
    dds_duration_t deadline = 0;
    ASSERT_TRUE(dds_qget_deadline(qos.get(), &deadline));
    EXPECT_EQ(deadline, DDS_INFINITY);
    const std::string doc_deadline = column(doc, row, "deadline");
    const bool step_path = kind == TopicKind::kAgentObservation || kind == TopicKind::kAgentCommand;
    const Qos rt = make_qos(topic_profile(kind, Pacing::kRealtime, std::chrono::milliseconds(10)));
    ASSERT_TRUE(dds_qget_deadline(rt.get(), &deadline));
    if (step_path) {
      EXPECT_EQ(deadline, DDS_MSECS(10));
      EXPECT_EQ(doc_deadline.rfind("period with deploy.deadline_qos in real time", 0), 0u) << doc_deadline;
      // ... and only with deploy.deadline_qos (runtime::step_qos_pacing).
      EXPECT_EQ(step_qos_pacing(Pacing::kRealtime, false), Pacing::kLockstep);
    } else {
      EXPECT_EQ(deadline, DDS_INFINITY);
      EXPECT_EQ(doc_deadline, "infinite");
    }

    // The partition column: the agent's partition for the per-agent topics, the run's otherwise.
    const bool per_agent = step_path || kind == TopicKind::kEpisodeReport;
    EXPECT_EQ(column(doc, row, "partition"), per_agent ? "tdswitch.<run>.agent.<agent>" : "tdswitch.<run>");
  }
}

TEST(ProtocolDoc, ThePoliciesOfEveryTopicAreTheOnesTheCodeSets) {
  const Doc doc = read_doc();
  EXPECT_EQ(doc.policies.at("reliability max_blocking_time"),
            std::to_string(std::chrono::milliseconds(kReliableMaxBlocking).count()) + " ms");
  EXPECT_EQ(doc.policies.at("latency_budget"), "0");
  EXPECT_EQ(doc.policies.at("data_representation"), "XCDR1");
  EXPECT_EQ(doc.policies.at("durability_service"), "keep-last, the history's depth (transient-local topics)");
  EXPECT_EQ(doc.policies.at("liveliness"), "automatic, infinite");
  EXPECT_EQ(doc.policies.at("ownership"), "shared");
  for (const TopicKind kind : kAllTopicKinds) {
    SCOPED_TRACE(std::string(topic_name(kind)));
    const QosProfile p = topic_profile(kind);
    const Qos qos = make_qos(p);
    dds_reliability_kind_t rel{};
    dds_duration_t blocking = 0;
    ASSERT_TRUE(dds_qget_reliability(qos.get(), &rel, &blocking));
    EXPECT_EQ(blocking, DDS_MSECS(100));
    dds_duration_t budget = -1;
    ASSERT_TRUE(dds_qget_latency_budget(qos.get(), &budget));
    EXPECT_EQ(budget, 0);
    uint32_t n = 0;
    dds_data_representation_id_t* values = nullptr;
    ASSERT_TRUE(dds_qget_data_representation(qos.get(), &n, &values));
    ASSERT_EQ(n, 1u);
    EXPECT_EQ(values[0], DDS_DATA_REPRESENTATION_XCDR1);
    dds_free(values);
    if (p.transient_local) {
      dds_history_kind_t kind_ds{};
      int32_t depth = 0;
      ASSERT_TRUE(dds_qget_durability_service(qos.get(), nullptr, &kind_ds, &depth, nullptr, nullptr, nullptr));
      EXPECT_EQ(kind_ds, DDS_HISTORY_KEEP_LAST);
      EXPECT_EQ(depth, p.depth);
    }
    // Not set by make_qos: Cyclone's defaults, which are what the table says.
    dds_liveliness_kind_t live{};
    dds_duration_t lease = 0;
    if (dds_qget_liveliness(qos.get(), &live, &lease)) {
      EXPECT_EQ(live, DDS_LIVELINESS_AUTOMATIC);
      EXPECT_EQ(lease, DDS_INFINITY);
    }
  }
}

}  // namespace
}  // namespace tdswitch::runtime
