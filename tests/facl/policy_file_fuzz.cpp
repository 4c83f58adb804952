// Fuzz target policy_file (docs/fuzzing.md): the policy file loader (facl/policy_file), the bytes
// after read_policy_file's checks of the path and the size.
//
// Input: a whole file when it starts with the magic "TDSWPOL\n"; otherwise a payload, which the
// target wraps in a valid header and checksum so that the fuzzer reaches the payload's parser.
// Invariants: only PolicyFileError escapes, with a bounded one-line message; an accepted file holds
// only finite values, partitions that fuzzify every input to two adjacent memberships in [0, 1]
// summing to 1, and as many parameters as rules; and it writes back to the same bytes.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "facl/policy_file.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

using tdswitch::facl::FuzzyPartition;

constexpr char kMagic[8] = {'T', 'D', 'S', 'W', 'P', 'O', 'L', '\n'};

std::string wrap(const std::string& payload) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a, as facl/policy_file.cpp
  for (unsigned char c : payload) h = (h ^ c) * 0x100000001b3ULL;
  std::string out(kMagic, sizeof kMagic);
  const std::uint32_t version = tdswitch::facl::kPolicyFileVersion;
  const std::uint64_t size = payload.size();
  out.append(reinterpret_cast<const char*>(&version), sizeof version);
  out.append(reinterpret_cast<const char*>(&size), sizeof size);
  out += payload;
  out.append(reinterpret_cast<const char*>(&h), sizeof h);
  return out;
}

void check_partition(const FuzzyPartition& p, const std::string& where, double probe) {
  TDSWITCH_FUZZ_CHECK(std::isfinite(p.lo()) && std::isfinite(p.hi()) && p.lo() < p.hi() && p.count() >= 2, where);
  const double inf = std::numeric_limits<double>::infinity();
  for (const double x : {p.lo(), p.hi(), 0.5 * p.lo() + 0.5 * p.hi(), p.centre(p.count() - 1), -inf, inf,
                         -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), probe}) {
    if (std::isnan(x)) continue;
    const auto f = p.fuzzify(x);
    TDSWITCH_FUZZ_CHECK(f.lower >= 0 && f.lower <= p.count() - 2, where + ": lower " + std::to_string(f.lower));
    TDSWITCH_FUZZ_CHECK(f.upper_degree >= 0.0 && f.upper_degree <= 1.0,
                        where + ": degree " + std::to_string(f.upper_degree) + " at " + std::to_string(x));
    const double sum = p.membership(f.lower, x) + p.membership(f.lower + 1, x);
    TDSWITCH_FUZZ_CHECK(std::fabs(sum - 1.0) < 1e-9, where + ": memberships sum to " + std::to_string(sum));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tdswitch::facl;
  const std::string in(reinterpret_cast<const char*>(data), size);
  const bool whole = in.size() >= sizeof kMagic && std::memcmp(in.data(), kMagic, sizeof kMagic) == 0;
  const std::string bytes = whole ? in : wrap(in);
  PolicyFile file;
  try {
    file = parse_policy_file(bytes, "fuzz.tdp");
  } catch (const PolicyFileError& e) {
    TDSWITCH_FUZZ_CHECK_MESSAGE(e);
    return 0;
  }
  for (const auto& [key, value] : file.meta) TDSWITCH_FUZZ_CHECK(std::isfinite(value), "metadata " + key);
  for (const auto& e : file.entries) {
    std::int64_t rules = 1;
    for (const auto& p : e.inputs) {
      check_partition(p, "entry " + e.name, e.params.size() > 0 ? e.params[0] : 0.0);
      rules *= p.count();
    }
    TDSWITCH_FUZZ_CHECK(e.params.size() == rules, "entry " + e.name + ": parameters for rules");
    for (Eigen::Index i = 0; i < e.params.size(); ++i) TDSWITCH_FUZZ_CHECK(std::isfinite(e.params[i]), "entry " + e.name);
  }
  TDSWITCH_FUZZ_CHECK(policy_file_bytes(file) == bytes, "an accepted file writes back to other bytes");
  return 0;
}
