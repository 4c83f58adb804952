// The sealed discovery identity of --secure (runtime/sealed_identity): it opens only with the
// deployment's secret, for the GUID it was sealed for, when that GUID is the one DDS Security gives
// the certificate inside it, and when the role is the certificate's CN. Certificates made with the
// openssl command, as tdswitch-certs makes them.
#include "runtime/sealed_identity.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "runtime/discovery.hpp"

namespace tdswitch::runtime {
namespace {

namespace fs = std::filesystem;

class SealedIdentity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tdswitch-sealed-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "a.key") << "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
    std::ofstream(dir_ / "b.key") << "ff112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
    for (const char* cn : {"plant", "controller-diana"}) {
      const std::string cmd = "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 1 "
                              "-subj '/C=NL/O=tdswitch/CN=" + std::string(cn) + "' -keyout /dev/null -out '" +
                              (dir_ / (std::string(cn) + ".pem")).string() + "' >/dev/null 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  DiscoverySecret secret(const char* key, const char* cn) const {
    return load_discovery_secret((dir_ / key).string(), (dir_ / (std::string(cn) + ".pem")).string());
  }
  // A GUID as DDS Security adjusts it for `s`'s certificate (the rest of the prefix arbitrary).
  static dds_guid_t guid_for(const DiscoverySecret& s, unsigned char tail = 7) {
    dds_guid_t g{};
    const auto prefix = guid_prefix_of_subject(s.subject_der);
    std::memcpy(g.v, prefix.data(), prefix.size());
    for (std::size_t i = prefix.size(); i < sizeof g.v; ++i) g.v[i] = static_cast<unsigned char>(tail + i);
    return g;
  }

  fs::path dir_;
};

TEST_F(SealedIdentity, OpensWithTheSecretForItsGuid) {
  const auto plant = secret("a.key", "plant");
  EXPECT_EQ(common_name_of_subject(plant.subject_der), "plant");
  const dds_guid_t g = guid_for(plant);
  const std::string sealed = seal_identity("tdswitch:run42:plant", g, plant);
  EXPECT_TRUE(sealed.starts_with(kSealedPrefix)) << sealed;
  EXPECT_EQ(sealed.find("run42"), std::string::npos) << sealed;
  EXPECT_EQ(sealed.find("plant"), std::string::npos) << sealed;
  // Another process of the deployment (another certificate, the same secret) opens it.
  const auto diana = secret("a.key", "controller-diana");
  EXPECT_EQ(open_identity(sealed, g, diana), "tdswitch:run42:plant");
  // Two seals of one identity differ (a fresh nonce): an eavesdropper cannot link them.
  EXPECT_NE(seal_identity("tdswitch:run42:plant", g, plant), sealed);
}

TEST_F(SealedIdentity, ClosedToAnotherSecretAnotherGuidAndAnyChange) {
  const auto plant = secret("a.key", "plant");
  const dds_guid_t g = guid_for(plant);
  const std::string sealed = seal_identity("tdswitch:run42:plant", g, plant);
  EXPECT_FALSE(open_identity(sealed, g, secret("b.key", "plant")));  // another deployment
  EXPECT_FALSE(open_identity(sealed, guid_for(plant, 9), plant));     // copied under another GUID
  EXPECT_FALSE(open_identity(sealed, g, DiscoverySecret{}));          // no secret at all
  std::string flipped = sealed;
  flipped[flipped.size() / 2] = flipped[flipped.size() / 2] == '0' ? '1' : '0';
  EXPECT_FALSE(open_identity(flipped, g, plant));
  EXPECT_FALSE(open_identity(sealed.substr(0, sealed.size() - 2), g, plant));
  EXPECT_FALSE(open_identity("tdswitch:run42:plant", g, plant));  // a plain identity is not accepted
  EXPECT_FALSE(open_identity(std::string(kSealedPrefix) + "zz", g, plant));
}

TEST_F(SealedIdentity, TheRoleIsTheCertificatesAndTheGuidItsOwn) {
  const auto diana = secret("a.key", "controller-diana");
  const auto plant = secret("a.key", "plant");
  // controller-diana's certificate claiming the plant's role: refused.
  const dds_guid_t gd = guid_for(diana);
  EXPECT_FALSE(open_identity(seal_identity("tdswitch:r:plant", gd, diana), gd, plant));
  EXPECT_EQ(open_identity(seal_identity("tdswitch:r:controller/diana", gd, diana), gd, plant), "tdswitch:r:controller/diana");
  // A GUID that DDS Security would not give this certificate (the plant's prefix): refused.
  const dds_guid_t gp = guid_for(plant);
  EXPECT_FALSE(open_identity(seal_identity("tdswitch:r:controller/diana", gp, diana), gp, plant));
}

TEST_F(SealedIdentity, AMalformedSecretIsRefusedByName) {
  std::ofstream(dir_ / "short.key") << "abcd\n";
  try {
    secret("short.key", "plant");
    FAIL() << "a short key";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("short.key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(secret("none.key", "plant"), std::invalid_argument);
}

TEST(AnnouncedIdentity, PlainWithoutASecretSealedWithOne) {
  dds_builtintopic_participant_t sample{};
  sample.qos = dds_create_qos();
  const std::string plain = "tdswitch:r1:plant";
  dds_qset_userdata(sample.qos, plain.data(), plain.size());
  EXPECT_EQ(announced_identity(sample, DiscoverySecret{}), (PeerIdentity{"r1", "plant"}));
  DiscoverySecret s;
  s.key = std::string(32, 'k');
  EXPECT_FALSE(announced_identity(sample, s));  // under --secure a plain identity is nobody's
  dds_delete_qos(sample.qos);
}

}  // namespace
}  // namespace tdswitch::runtime
