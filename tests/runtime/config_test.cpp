// The Cyclone config: which one applies (explicit file > CYCLONEDDS_URI > embedded), what the
// embedded one says, one config per live domain, and that traffic stays on loopback: a traced run
// against a peer process selects only `lo`, and every address used or advertised is 127.0.0.1.
#include "runtime/config.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"
#include "test_support.hpp"

namespace tdswitch::runtime {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::unique_run_id;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/tdswitch-" + std::to_string(::getpid()) + "-" + name;
}

TEST(ConfigResolve, EmbeddedByDefault) {
  const DomainConfig c = resolve_domain_config("", nullptr);
  EXPECT_EQ(c.origin, ConfigOrigin::kEmbedded);
  EXPECT_EQ(c.text, embedded_config_xml());
  EXPECT_EQ(resolve_domain_config("", "").origin, ConfigOrigin::kEmbedded);  // set but empty
}

TEST(ConfigResolve, EnvironmentOverridesEmbedded) {
  const DomainConfig c = resolve_domain_config("", "file:///etc/cyclone.xml");
  EXPECT_EQ(c.origin, ConfigOrigin::kEnvironment);
  EXPECT_EQ(c.text, "file:///etc/cyclone.xml");
  EXPECT_NE(c.describe().find("CYCLONEDDS_URI"), std::string::npos);
}

TEST(ConfigResolve, ExplicitFileOverridesEnvironment) {
  const std::string path = temp_path("explicit.xml");
  std::ofstream(path) << embedded_config_xml();
  const DomainConfig c = resolve_domain_config(path, "file:///etc/cyclone.xml");
  EXPECT_EQ(c.origin, ConfigOrigin::kFile);
  EXPECT_EQ(c.text, "file://" + path);
  EXPECT_NE(c.describe().find(path), std::string::npos);
  std::remove(path.c_str());
}

TEST(ConfigResolve, UnreadableFileIsRefusedByName) {
  try {
    resolve_domain_config("/nonexistent/tdswitch.xml", nullptr);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tdswitch.xml"), std::string::npos);
  }
}

TEST(ConfigEmbedded, IsLoopbackOnly) {
  const std::string xml(embedded_config_xml());
  EXPECT_NE(xml.find(R"(<NetworkInterface name="lo")"), std::string::npos);
  EXPECT_NE(xml.find(R"(multicast="false")"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Peer address="127.0.0.1"/>)"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Domain Id="any">)"), std::string::npos);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, std::regex("<MaxAutoParticipantIndex>(\\d+)</MaxAutoParticipantIndex>")));
  EXPECT_GE(std::stoi(m[1]), 32);
}

TEST(ConfigDomain, OneConfigPerLiveDomain) {
  constexpr dds_domainid_t kDomain = 41;
  ParticipantOptions first;
  first.domain = kDomain;
  first.config = resolve_domain_config("", nullptr);
  Participant a(first);
  Participant b(first);  // same config: shares the domain
  EXPECT_EQ(a.config().origin, ConfigOrigin::kEmbedded);
  ParticipantOptions other = first;
  other.config = DomainConfig{ConfigOrigin::kEnvironment, std::string(embedded_config_xml()) + ","};
  try {
    Participant c(other);
    FAIL() << "a second config was applied to a live domain";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

TEST(ConfigDomain, RecreatedWithANewConfigOnceUnused) {
  constexpr dds_domainid_t kDomain = 43;
  ParticipantOptions o;
  o.domain = kDomain;
  o.config = resolve_domain_config("", nullptr);
  { Participant a(o); }
  o.config = DomainConfig{ConfigOrigin::kEnvironment, std::string(embedded_config_xml()) + ","};
  EXPECT_NO_THROW(Participant b(o));
}

TEST(ConfigDomain, BadXmlIsReportedWithItsOrigin) {
  ParticipantOptions o;
  o.domain = 44;
  o.config = DomainConfig{ConfigOrigin::kEnvironment, "<CycloneDDS><Domain><NoSuchElement>1</NoSuchElement></Domain></CycloneDDS>"};
  try {
    Participant p(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("creating domain 44 with CYCLONEDDS_URI="), std::string::npos) << e.what();
  }
}

// A participant of this process (traced) and a peer process in the same domain, both with the
// embedded config: they discover each other and exchange a sample, and the trace shows only `lo`
// and 127.0.0.1.
TEST(ConfigLoopback, TrafficAndAdvertisedAddressesStayOnLoopback) {
  constexpr dds_domainid_t kDomain = 42;
  const std::string run = unique_run_id();
  const std::string trace = temp_path("trace-" + run + ".log");
  std::remove(trace.c_str());
  {
    ParticipantOptions o = participant_options(run, "plant", kDomain);
    o.config = DomainConfig{ConfigOrigin::kEnvironment,
                            std::string(embedded_config_xml()) +
                                R"(,<CycloneDDS><Domain Id="any"><Tracing><Category>config,discovery</Category>)"
                                R"(<OutputFile>)" + trace + R"(</OutputFile></Tracing></Domain></CycloneDDS>)"};
    Participant p(o);
    ChildProcess peer(TDSWITCH_RUNTIME_PEER, {run, "controller/peer", "30", std::to_string(kDomain)});
    ASSERT_TRUE(peer.started());
    DiscoveryBarrier barrier(p, run);
    ASSERT_TRUE(barrier.wait_for(std::vector<std::string>{"controller/peer"}, 20s));

    // The peer's transient-local EpisodeStart reaches us over the loopback.
    Subscriber sub(p, partition_qos(run));
    auto topic = make_topic<tdswitch_msg_EpisodeStart>(p);
    auto reader = make_reader(sub, topic);
    WaitSet ws(p);
    ws.attach(reader, 1);
    int episode = 0;
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (episode == 0 && std::chrono::steady_clock::now() < end) {
      ws.wait(100ms);
      reader.take_each([&](const tdswitch_msg_EpisodeStart& s, const dds_sample_info_t&) { episode = s.episode; });
    }
    EXPECT_EQ(episode, 7);
    peer.signal(SIGTERM);
    EXPECT_EQ(peer.wait(10s), 0);
  }  // the domain goes, the trace is complete

  std::ifstream in(trace);
  ASSERT_TRUE(in) << trace;
  const std::regex address(R"(udp/(\d+\.\d+\.\d+\.\d+))");
  bool selected_lo_only = false;
  bool peer_advertised = false;
  int addresses = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("selected interfaces: ") != std::string::npos)
      selected_lo_only = line.find("selected interfaces: lo ") != std::string::npos && line.find(',') == std::string::npos;
    // Skip the config echo, the list of the host's interfaces, and the multicast addresses that
    // AllowMulticast=false leaves unused.
    if (line.find("config: ") != std::string::npos || line.find(" interfaces: ") != std::string::npos ||
        line.find("SPDP MC: ") != std::string::npos || line.find("default MC: ") != std::string::npos)
      continue;
    if (line.find("SPDP ST") != std::string::npos && line.find(" NEW ") != std::string::npos &&
        line.find("meta udp/127.0.0.1:") != std::string::npos)
      peer_advertised = true;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), address); it != std::sregex_iterator(); ++it) {
      ++addresses;
      EXPECT_EQ((*it)[1].str(), "127.0.0.1") << line;
    }
  }
  EXPECT_TRUE(selected_lo_only);
  EXPECT_TRUE(peer_advertised) << "no SPDP from the peer advertising 127.0.0.1 in " << trace;
  EXPECT_GT(addresses, 0);
  if (!HasFailure()) std::remove(trace.c_str());
}

}  // namespace
}  // namespace tdswitch::runtime
