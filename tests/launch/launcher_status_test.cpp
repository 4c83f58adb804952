// A node's status file as tdswitch-launch reads it back: the typed NodeStatus, the refusal of a
// malformed file naming it, and the round trip with the writer the nodes use (write_node_summary).
#include "launch/launch_status.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "experiments/run_output.hpp"

namespace tdswitch::launch {

using experiments::node_summary_path;
using experiments::write_node_summary;

namespace {

namespace fs = std::filesystem;

NodeStatus parse(const char* text) { return nlohmann::json::parse(text).get<NodeStatus>(); }

TEST(NodeStatus, ReadsStatusAndError) {
  const NodeStatus s = parse(R"({"role":"switch/team","status":"failed","error":"lost participant plant"})");
  EXPECT_EQ(s.status, "failed");
  EXPECT_EQ(s.error, "lost participant plant");
  const NodeStatus ok = parse(R"({"status":"complete","dropped":{}})");
  EXPECT_EQ(ok.status, "complete");
  EXPECT_EQ(ok.error, "");
}

TEST(NodeStatus, AnErrorWithoutStatusIsAFailure) {  // the plant's summary.failed.json
  const NodeStatus s = parse(R"({"dds":{"steps":12},"error":"lost participant controller/diana"})");
  EXPECT_EQ(s.status, "failed");
  EXPECT_EQ(s.error, "lost participant controller/diana");
}

TEST(NodeStatus, RefusesWhatIsNotAStatus) {
  EXPECT_THROW(parse("[]"), NodeStatusError);
  EXPECT_THROW(parse("{}"), NodeStatusError);
  EXPECT_THROW(parse(R"({"status":3})"), NodeStatusError);
  EXPECT_THROW(parse(R"({"status":"failed","error":["x"]})"), NodeStatusError);
}

class NodeStatusFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "launcher_status_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(NodeStatusFile, NoFileIsNoStatus) { EXPECT_FALSE(read_node_status(dir_ / "none.json").has_value()); }

TEST_F(NodeStatusFile, AMalformedFileIsRefusedByName) {
  const fs::path path = dir_ / "controller-diana.json";
  std::ofstream(path) << R"({"status": "fail)";
  try {
    (void)read_node_status(path);
    FAIL() << "a cut file was accepted";
  } catch (const NodeStatusError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST_F(NodeStatusFile, TheNodesErrorRoundTrips) {
  write_node_summary(dir_, "controller/diana", "r1", "failed", nlohmann::json::object(), "lost participant plant");
  const auto s = read_node_status(node_summary_path(dir_, "controller/diana"));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->status, "failed");
  EXPECT_EQ(s->error, "lost participant plant");
}

TEST_F(NodeStatusFile, NoErrorFieldWithoutAnError) {
  write_node_summary(dir_, "switch/team", "r1", "complete", nlohmann::json::object());
  std::ifstream in(node_summary_path(dir_, "switch/team"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_FALSE(j.contains("error"));
  EXPECT_EQ(j.at("status"), "complete");
  EXPECT_EQ(j.at("role"), "switch/team");
}

}  // namespace
}  // namespace tdswitch::launch
