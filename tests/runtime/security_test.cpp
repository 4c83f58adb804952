// The Security fragment of --secure (runtime/security): which files it names, what it refuses, and
// the agent partitions whose permissions keep one controller off another agent's commands.
#include "runtime/security.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "runtime/qos.hpp"

namespace tdswitch::runtime {
namespace {

namespace fs = std::filesystem;

// A folder shaped as tdswitch-certs makes it (empty files: the fragment only names them).
fs::path fake_certs(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tdswitch-security-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "controller-diana");
  for (const char* f : {"ca_cert.pem", "governance.p7s", "controller-diana/cert.pem", "controller-diana/key.pem",
                        "controller-diana/permissions.p7s"})
    std::ofstream(d / f) << "x";
  return d;
}

TEST(Security, IdentityNameOfARole) {
  EXPECT_EQ(identity_name("controller/diana"), "controller-diana");
  EXPECT_EQ(identity_name("plant"), "plant");
  EXPECT_THROW(identity_name(""), std::invalid_argument);
}

TEST(Security, TheFragmentNamesThePluginsAndTheIdentitysFiles) {
  if (!fs::exists(security_library_dir() + "/libdds_security_auth.so")) GTEST_SKIP() << "no DDS Security plugins";
  const fs::path d = fake_certs("names");
  const std::string xml = security_config_xml(d.string(), "controller-diana");
  for (const char* lib : {"libdds_security_auth.so", "libdds_security_ac.so", "libdds_security_crypto.so"})
    EXPECT_NE(xml.find(security_library_dir() + "/" + lib), std::string::npos) << lib;
  EXPECT_NE(xml.find("<IdentityCertificate>file:" + (d / "controller-diana/cert.pem").string()), std::string::npos);
  EXPECT_NE(xml.find("<Permissions>file:" + (d / "controller-diana/permissions.p7s").string()), std::string::npos);
  EXPECT_NE(xml.find("<Governance>file:" + (d / "governance.p7s").string()), std::string::npos);
  EXPECT_EQ(xml.find(','), std::string::npos);  // it follows the base config in Cyclone's comma list

  // with_security also reads the discovery secret and the certificate's subject: real ones.
  std::ofstream(d / "controller-diana/discovery.key") << std::string(64, 'a') << '\n';
  const std::string cert = (d / "controller-diana/cert.pem").string();
  ASSERT_EQ(std::system(("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 1 "
                         "-subj /CN=controller-diana -keyout /dev/null -out '" + cert + "' >/dev/null 2>&1").c_str()),
            0);
  const DomainConfig c = with_security(resolve_domain_config({}, nullptr), d.string(), "controller-diana");
  EXPECT_FALSE(c.discovery.empty());
  EXPECT_EQ(common_name_of_subject(c.discovery.subject_der), "controller-diana");
  EXPECT_EQ(c.text, std::string(embedded_config_xml()) + "," + xml);
  EXPECT_NE(c.describe().find("with DDS Security as controller-diana of "), std::string::npos) << c.describe();
  EXPECT_EQ(c.describe().find("<"), std::string::npos) << c.describe();
  fs::remove_all(d);
}

TEST(Security, AMissingFolderIdentityOrFileIsRefusedByName) {
  const fs::path d = fake_certs("missing");
  try {
    security_config_xml(d.string(), "plant");
    FAIL() << "no identity 'plant'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no identity 'plant'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(security_config_xml((d / "nowhere").string(), "controller-diana"), std::invalid_argument);
  fs::remove(d / "controller-diana/key.pem");
  try {
    security_config_xml(d.string(), "controller-diana");
    FAIL() << "no key.pem";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("key.pem"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(Security, APathCycloneCannotCarryIsRefused) {
  const fs::path d = fake_certs("a,b");
  EXPECT_THROW(security_config_xml(d.string(), "controller-diana"), std::invalid_argument);
  fs::remove_all(d);
}

TEST(AgentPartition, OnePerAgentInsideTheRun) {
  EXPECT_EQ(agent_partition_name("r1", "diana"), "tdswitch.r1.agent.diana");
  EXPECT_THROW(agent_partition_name("r1", "di*"), std::invalid_argument);  // no wildcard
  EXPECT_THROW(agent_partition_name("r1", ""), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::runtime
