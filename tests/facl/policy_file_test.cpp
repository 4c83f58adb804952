// Policy files: bit-exact round trip, refusal of damaged or foreign files with a message that says
// what is wrong, shape checks, and atomic writes (a failed write leaves no temporary and does not
// damage the file already there).
#include "facl/policy_file.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tdswitch::facl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Offsets of the layout documented in policy_file.hpp.
constexpr size_t kVersionOffset = 8;                   // after the 8-byte magic
constexpr size_t kPayloadOffset = 8 + 4 + 8;           // magic, u32 version, u64 payload size

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// FNV-1a 64 (the documented checksum), to craft files whose checksum is right but whose payload is not.
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// Re-wrap `payload` with a correct header and checksum.
std::string wrap(const std::string& original, const std::string& payload) {
  std::string out = original.substr(0, kPayloadOffset);
  const std::uint64_t size = payload.size();
  std::memcpy(out.data() + kVersionOffset + 4, &size, sizeof size);
  out += payload;
  const std::uint64_t sum = fnv1a(payload);
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

PolicyFile sample_file() {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> w(0.0, 3.0);
  PolicyFile f;
  f.kind = "llp/hallway";
  f.meta = {{"episodes", 50000.0}, {"alpha", 0.5}, {"negative_zero", -0.0}, {"tiny", 4.9e-324}};
  PolicyEntry actor{"diana/actor",
                    {{0.0, 15.0, 7}, {-1.0, 3.0, 7}, {-5.0, 5.0, 7}, {-1.0, 3.0, 7}},
                    Eigen::VectorXd(2401)};
  for (Eigen::Index i = 0; i < actor.params.size(); ++i) actor.params[i] = w(rng);
  // Special values must survive bit for bit (NaN and infinities are refused on reading).
  actor.params[0] = -0.0;
  actor.params[1] = std::numeric_limits<double>::max();
  actor.params[2] = std::numeric_limits<double>::lowest();
  actor.params[3] = std::numeric_limits<double>::denorm_min();
  actor.params[4] = 0.1;  // not representable exactly in decimal: a text format would round it
  PolicyEntry small{"switch/critic", {{-0.02, 0.02, 3}, {0.0, 0.3, 2}}, Eigen::VectorXd(6)};
  small.params << 1.0 / 3.0, -2.0 / 7.0, 1e-300, -1e300, 3.0, 0.0;
  f.entries = {actor, small};
  return f;
}

void expect_identical(const PolicyFile& a, const PolicyFile& b) {
  EXPECT_EQ(a.kind, b.kind);
  ASSERT_EQ(a.meta.size(), b.meta.size());
  for (size_t i = 0; i < a.meta.size(); ++i) {
    EXPECT_EQ(a.meta[i].first, b.meta[i].first);
    EXPECT_TRUE(same_bits(a.meta[i].second, b.meta[i].second)) << a.meta[i].first;
  }
  ASSERT_EQ(a.entries.size(), b.entries.size());
  for (size_t e = 0; e < a.entries.size(); ++e) {
    EXPECT_EQ(a.entries[e].name, b.entries[e].name);
    EXPECT_EQ(a.entries[e].inputs, b.entries[e].inputs) << a.entries[e].name;
    ASSERT_EQ(a.entries[e].params.size(), b.entries[e].params.size());
    for (Eigen::Index i = 0; i < a.entries[e].params.size(); ++i)
      ASSERT_TRUE(same_bits(a.entries[e].params[i], b.entries[e].params[i]))
          << a.entries[e].name << "[" << i << "]: " << a.entries[e].params[i] << " vs " << b.entries[e].params[i];
  }
}

class PolicyFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tdswitch-policy-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the PolicyFileError that reading `p` throws ("" and a failure if none).
  static std::string read_error(const fs::path& p) {
    try {
      read_policy_file(p);
    } catch (const PolicyFileError& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected a PolicyFileError, got another exception: " << e.what();
      return e.what();
    }
    ADD_FAILURE() << "reading " << p << " did not throw";
    return "";
  }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }

  fs::path dir_;
};

TEST_F(PolicyFileTest, NonFiniteWeightsWithAValidChecksumAreRefused) {
  // A forged file: the checksum matches its payload, the payload is nonsense.
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    PolicyFile forged = sample_file();
    forged.entries[0].params[1] = bad;
    const fs::path p = dir_ / "forged.bin";
    write_policy_file(p, forged);
    EXPECT_NE(read_error(p).find("parameter 1 is not finite"), std::string::npos);
    forged = sample_file();
    forged.meta.emplace_back("a", bad);
    write_policy_file(p, forged);
    EXPECT_NE(read_error(p).find("metadata 'a' is not finite"), std::string::npos);
  }
}

TEST_F(PolicyFileTest, DirectoriesAndDevicesAreRefusedByName) {
  EXPECT_NE(read_error(dir_).find("is a directory"), std::string::npos);
  EXPECT_NE(read_error("/dev/zero").find("is not a regular file"), std::string::npos);  // it never ends
  EXPECT_NE(read_error(dir_ / "missing.bin").find("cannot open policy file"), std::string::npos);
}

TEST_F(PolicyFileTest, RoundTripIsBitIdentical) {
  const PolicyFile original = sample_file();
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, original);
  expect_identical(original, read_policy_file(p));
  EXPECT_EQ(listing(), std::vector<std::string>{"policy.bin"}) << "a temporary file was left behind";
}

TEST_F(PolicyFileTest, EmptyFileRoundTrips) {
  const fs::path p = dir_ / "empty.bin";
  write_policy_file(p, PolicyFile{});
  const PolicyFile back = read_policy_file(p);
  EXPECT_EQ(back.kind, "");
  EXPECT_TRUE(back.meta.empty());
  EXPECT_TRUE(back.entries.empty());
}

TEST_F(PolicyFileTest, OverwriteReplacesTheFile) {
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, sample_file());
  PolicyFile second = sample_file();
  second.kind = "hlp/hallway";
  second.entries.pop_back();
  second.entries[0].params[10] = 123.0;
  write_policy_file(p, second);
  expect_identical(second, read_policy_file(p));
}

TEST_F(PolicyFileTest, EntryAndMetaLookups) {
  const PolicyFile f = sample_file();
  EXPECT_EQ(f.entry("switch/critic", "x.bin").params.size(), 6);
  EXPECT_EQ(f.meta_value("alpha", "x.bin"), 0.5);
  try {
    f.entry("sharon/actor", "x.bin");
    FAIL() << "no throw for a missing entry";
  } catch (const PolicyFileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sharon/actor"));
    EXPECT_THAT(e.what(), HasSubstr("x.bin"));
  }
  try {
    f.meta_value("beta", "x.bin");
    FAIL() << "no throw for missing metadata";
  } catch (const PolicyFileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("beta"));
  }
}

TEST_F(PolicyFileTest, FlippedPayloadByteIsACheckSumError) {
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, sample_file());
  std::string bytes = read_bytes(p);
  bytes[kPayloadOffset + 1000] ^= 0x10;  // inside the actor's parameters
  write_bytes(p, bytes);
  const std::string msg = read_error(p);
  EXPECT_THAT(msg, HasSubstr("checksum"));
  EXPECT_THAT(msg, HasSubstr(p.string()));
}

TEST_F(PolicyFileTest, FlippedChecksumByteIsACheckSumError) {
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, sample_file());
  std::string bytes = read_bytes(p);
  bytes[bytes.size() - 1] ^= 0x01;
  write_bytes(p, bytes);
  EXPECT_THAT(read_error(p), HasSubstr("checksum"));
}

TEST_F(PolicyFileTest, TruncatedFileIsRefused) {
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, sample_file());
  const std::string bytes = read_bytes(p);
  write_bytes(p, bytes.substr(0, bytes.size() - 5));
  EXPECT_THAT(read_error(p), HasSubstr("truncated"));
  write_bytes(p, bytes.substr(0, bytes.size() / 2));
  EXPECT_THAT(read_error(p), HasSubstr("truncated"));
  write_bytes(p, bytes.substr(0, kPayloadOffset));  // header only
  EXPECT_THAT(read_error(p), HasSubstr("truncated"));
}

TEST_F(PolicyFileTest, WrongVersionIsRefused) {
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, sample_file());
  std::string bytes = read_bytes(p);
  const std::uint32_t version = kPolicyFileVersion + 1;
  std::memcpy(bytes.data() + kVersionOffset, &version, sizeof version);
  write_bytes(p, bytes);
  const std::string msg = read_error(p);
  EXPECT_THAT(msg, HasSubstr("version " + std::to_string(version)));
  EXPECT_THAT(msg, HasSubstr("reads version " + std::to_string(kPolicyFileVersion)));
}

TEST_F(PolicyFileTest, ForeignFilesAreRefused) {
  const fs::path p = dir_ / "random.bin";
  std::mt19937_64 rng(5);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(rng());
  write_bytes(p, noise);
  EXPECT_THAT(read_error(p), HasSubstr("not a tdswitch policy file"));
  write_bytes(p, "");
  EXPECT_THAT(read_error(p), HasSubstr("not a tdswitch policy file"));
  write_bytes(p, "TDSWPOL");  // a prefix of the magic
  EXPECT_THAT(read_error(p), HasSubstr("not a tdswitch policy file"));
  write_bytes(p, "diana/actor 0.5 0.25\n");  // a text file
  EXPECT_THAT(read_error(p), HasSubstr("not a tdswitch policy file"));
}

TEST_F(PolicyFileTest, MissingFileIsRefused) {
  const fs::path p = dir_ / "does-not-exist.bin";
  const std::string msg = read_error(p);
  EXPECT_THAT(msg, HasSubstr("cannot open"));
  EXPECT_THAT(msg, HasSubstr(p.string()));
}

// A payload that is damaged but carries a valid checksum (a writer bug, not a disk error) is still
// refused by the parser.
TEST_F(PolicyFileTest, InconsistentPayloadWithValidChecksumIsRefused) {
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, sample_file());
  const std::string bytes = read_bytes(p);
  const std::string payload = bytes.substr(kPayloadOffset, bytes.size() - kPayloadOffset - 8);

  write_bytes(p, wrap(bytes, payload + "x"));
  EXPECT_THAT(read_error(p), HasSubstr("trailing bytes"));

  write_bytes(p, wrap(bytes, payload.substr(0, payload.size() - 3)));
  EXPECT_THAT(read_error(p), HasSubstr("ends early"));
}

// Found by the policy_file fuzz target (tests/fuzz/corpus/policy_file/found_*): the parser's own
// messages and sizes, on payloads with a valid checksum, without files.
namespace payload {
std::string u32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); }
std::string f64(double v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); }
std::string str(const std::string& s) { return u32(static_cast<std::uint32_t>(s.size())) + s; }
// kind "k", no metadata, one entry `name` with inputs [0, 1] x count each, then `tail`.
std::string one_entry(const std::string& name, const std::vector<std::uint32_t>& counts, const std::string& tail) {
  std::string p = str("k") + u32(0) + u32(1) + str(name) + u32(static_cast<std::uint32_t>(counts.size()));
  for (const auto c : counts) p += f64(0.0) + f64(1.0) + u32(c);
  return p + tail;
}
std::string error_of(const std::string& bytes) {
  try {
    parse_policy_file(bytes, "p.tdp");
  } catch (const PolicyFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no PolicyFileError";
  return "";
}
}  // namespace payload

TEST_F(PolicyFileTest, MoreRulesThanAParameterCountHoldsAreRefusedWithoutOverflow) {
  const std::string header = policy_file_bytes(PolicyFile{}).substr(0, kPayloadOffset);
  // (2^31 - 1)^3 rules overflowed the int64 product (UBSan) before it was compared.
  const std::string p = payload::one_entry("a/actor", {0x7fffffff, 0x7fffffff, 0x7fffffff}, payload::u32(0));
  EXPECT_THAT(payload::error_of(wrap(header, p)), HasSubstr("more than 2^32 rules"));
}

TEST_F(PolicyFileTest, AParameterCountIsCheckedAgainstTheBytesBeforeItIsAllocated) {
  const std::string header = policy_file_bytes(PolicyFile{}).substr(0, kPayloadOffset);
  // 65536 x 65535 rules: 4294901760 parameters (32 GiB) promised by a file of a few bytes.
  const std::string p = payload::one_entry("a/actor", {65536, 65535}, payload::u32(4294901760u));
  EXPECT_THAT(payload::error_of(wrap(header, p)), HasSubstr("ends early"));
}

TEST_F(PolicyFileTest, NamesInMessagesAreCutAndEscaped) {
  const std::string header = policy_file_bytes(PolicyFile{}).substr(0, kPayloadOffset);
  const std::string name = "a\nb" + std::string(1000, 'x');
  const std::string message = payload::error_of(wrap(header, payload::one_entry(name, {1}, "")));
  EXPECT_THAT(message, HasSubstr("entry 'a\\x0ab"));
  EXPECT_THAT(message, HasSubstr("(1003 characters)"));
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_LT(message.size(), 300u);
}

TEST_F(PolicyFileTest, APayloadSizeThatWrapsAroundIsRefused) {
  // header + 2^64 - 1 + checksum == 27 (mod 2^64): a 27-byte file passed the size check, and its
  // checksum was read from 2^64 - 1 bytes further (UBSan: pointer overflow).
  std::string bytes = policy_file_bytes(PolicyFile{}).substr(0, kPayloadOffset) + std::string(7, 'x');
  const std::uint64_t size = ~std::uint64_t{0};
  std::memcpy(bytes.data() + kVersionOffset + 4, &size, sizeof size);
  EXPECT_THAT(payload::error_of(bytes), HasSubstr("truncated"));
}

TEST_F(PolicyFileTest, BytesRoundTripWithoutAFile) {
  const PolicyFile f = sample_file();
  const std::string bytes = policy_file_bytes(f);
  EXPECT_EQ(policy_file_bytes(parse_policy_file(bytes, "memory")), bytes);
  const fs::path p = dir_ / "policy.bin";
  write_policy_file(p, f);
  EXPECT_EQ(read_bytes(p), bytes);
}

TEST_F(PolicyFileTest, CheckEntryShapeNamesBothShapes) {
  const PolicyFile f = sample_file();
  const PolicyEntry& e = f.entries[0];  // 4 inputs x 7
  EXPECT_NO_THROW(check_entry_shape(e, e.inputs, "p.bin"));
  std::vector<FuzzyPartition> expected = e.inputs;
  expected[2] = FuzzyPartition(-5.0, 5.0, 11);
  try {
    check_entry_shape(e, expected, "p.bin");
    FAIL() << "a mismatched partition was accepted";
  } catch (const PolicyFileError& err) {
    const std::string msg = err.what();
    EXPECT_THAT(msg, HasSubstr("diana/actor"));
    EXPECT_THAT(msg, HasSubstr("p.bin"));
    EXPECT_THAT(msg, HasSubstr("4 inputs ([0, 15] x 7, [-1, 3] x 7, [-5, 5] x 7, [-1, 3] x 7)"));
    EXPECT_THAT(msg, HasSubstr("4 inputs ([0, 15] x 7, [-1, 3] x 7, [-5, 5] x 11, [-1, 3] x 7)"));
  }
  // A different number of inputs, and a different range with the same count.
  EXPECT_THROW(check_entry_shape(e, {e.inputs[0], e.inputs[1], e.inputs[2]}, "p.bin"), PolicyFileError);
  expected = e.inputs;
  expected[0] = FuzzyPartition(0.0, 14.0, 7);
  EXPECT_THROW(check_entry_shape(e, expected, "p.bin"), PolicyFileError);
}

// policy_file.hpp: "Throws PolicyFileError unless `entry` has exactly `inputs` and inputs-many
// rules' parameters." An in-memory entry with the right partitions but the wrong number of
// parameters must be refused too (reading would otherwise index past the vector in the hot path).
// LIBRARY BUG (facl/policy_file.cpp, check_entry_shape): only the partitions are compared, the
// parameter count is never checked, so this test fails until that is fixed.
TEST_F(PolicyFileTest, CheckEntryShapeRefusesAWrongParameterCount) {
  PolicyEntry e{"diana/critic", {{0.0, 1.0, 3}, {0.0, 1.0, 4}}, Eigen::VectorXd::Zero(11)};  // 3*4 = 12 rules
  EXPECT_THROW(check_entry_shape(e, e.inputs, "p.bin"), PolicyFileError)
      << "an entry with 11 parameters for 3 * 4 = 12 rules was accepted";
}

TEST_F(PolicyFileTest, WritingIntoAMissingDirectoryThrowsAndLeavesNothing) {
  const fs::path missing = dir_ / "no-such-dir";
  const fs::path p = missing / "policy.bin";
  try {
    write_policy_file(p, sample_file());
    FAIL() << "no throw";
  } catch (const PolicyFileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write policy file"));
    EXPECT_THAT(e.what(), HasSubstr(p.string()));
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(listing().empty());
}

// The rename fails (the target is a directory): the temporary file must be removed.
TEST_F(PolicyFileTest, FailedRenameRemovesTheTemporary) {
  const fs::path p = dir_ / "policy.bin";
  fs::create_directory(p);
  EXPECT_THROW(write_policy_file(p, sample_file()), PolicyFileError);
  EXPECT_EQ(listing(), std::vector<std::string>{"policy.bin"}) << "a temporary file was left behind";
  EXPECT_TRUE(fs::is_directory(p));
}

// A write that fails half-way (the file size limit is hit) leaves the previous good file intact
// and no temporary behind.
TEST_F(PolicyFileTest, FailedWriteDoesNotDamageTheExistingFile) {
  const fs::path p = dir_ / "policy.bin";
  PolicyFile old_file = sample_file();
  old_file.entries.erase(old_file.entries.begin());  // small: about 200 bytes
  write_policy_file(p, old_file);
  const std::string old_bytes = read_bytes(p);
  ASSERT_LT(old_bytes.size(), 4096u);

  // With SIGXFSZ ignored, a write past RLIMIT_FSIZE fails with EFBIG instead of killing us.
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  rlimit small = old_limit;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  std::string message;
  try {
    write_policy_file(p, sample_file());  // about 19 kB: cannot be written under a 4 kB limit
  } catch (const PolicyFileError& e) {
    threw = true;
    message = e.what();
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old_limit), 0);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_TRUE(threw) << "a write that could not complete did not throw";
  EXPECT_THAT(message, HasSubstr("cannot write policy file"));
  EXPECT_EQ(read_bytes(p), old_bytes) << "the existing file was damaged";
  expect_identical(old_file, read_policy_file(p));
  EXPECT_EQ(listing(), std::vector<std::string>{"policy.bin"}) << "a temporary file was left behind";
}

}  // namespace
}  // namespace tdswitch::facl
