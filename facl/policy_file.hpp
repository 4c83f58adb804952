#pragma once
// Policy files: the trained parameters of one or more fuzzy systems (for example "diana/actor",
// "diana/critic"), with their input partitions, so that a file carries everything needed to use it.
//
// Layout (little-endian): magic "TDSWPOL\n", u32 version, u64 payload size, payload, u64 FNV-1a of
// the payload. Payload: kind, metadata (name, f64)*, entries (name, inputs (lo, hi, K)*, f64 params).
// Strings are u32 length + bytes. Written atomically: a temporary file in the same folder, flushed,
// fsync'ed, then renamed over the target, so a reader never sees half a file.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "facl/fuzzy_partition.hpp"

namespace tdswitch::facl {

inline constexpr std::uint32_t kPolicyFileVersion = 1;

class PolicyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PolicyEntry {
  std::string name;
  std::vector<FuzzyPartition> inputs;
  Eigen::VectorXd params;
};

struct PolicyFile {
  std::string kind;  // what the file is for, e.g. "llp/hallway"; checked on load
  std::vector<std::pair<std::string, double>> meta;
  std::vector<PolicyEntry> entries;

  // Throw PolicyFileError naming `source` and what is missing.
  const PolicyEntry& entry(const std::string& name, const std::string& source) const;
  double meta_value(const std::string& key, const std::string& source) const;
};

// The largest file read_policy_file reads: far above any rule base (a 4 x 11 territory policy pair
// is about 0.5 MB).
inline constexpr std::uintmax_t kMaxPolicyFileBytes = 256u << 20;

void write_policy_file(const std::filesystem::path& path, const PolicyFile& file);
// Refuses a path that is not a regular file or holds more than kMaxPolicyFileBytes, then
// parse_policy_file on its bytes.
PolicyFile read_policy_file(const std::filesystem::path& path);

// The file's bytes, as write_policy_file writes them.
std::string policy_file_bytes(const PolicyFile& file);
// The bytes of a file as read_policy_file reads them; `source` names it in the errors. Throws
// PolicyFileError on anything but a well-formed file of this version with finite values (the
// checksum proves integrity, not sense). parse_policy_file(policy_file_bytes(f)) == f.
PolicyFile parse_policy_file(const std::string& bytes, const std::string& source);

// Throws PolicyFileError unless `entry` has exactly `inputs` and inputs-many rules' parameters.
void check_entry_shape(const PolicyEntry& entry, const std::vector<FuzzyPartition>& inputs,
                       const std::string& source);

}  // namespace tdswitch::facl
