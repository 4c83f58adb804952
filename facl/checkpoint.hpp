#pragma once
// Checkpoints: the state a run needs to continue deterministically from an episode boundary (the
// policies' parameters, every random stream, the switches' and the driver's state), in named
// sections that each component writes and reads itself.
//
// Layout (little-endian), as the policy files': magic "TDSWCKP\n", u32 version, u64 payload size,
// payload, u64 FNV-1a of the payload. Payload: u32 count, then (name, bytes) per section; strings
// are u32 length + bytes. Written atomically: a temporary file, fsync'ed, renamed over the target,
// and the folder fsync'ed, so that a kill -9 leaves either the old file or the new one.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "facl/random.hpp"

namespace tdswitch::facl {

inline constexpr std::uint32_t kCheckpointVersion = 5;  // 2: the LLP span review; 3: its restart; 4: its probes; 5: both removed

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A section's bytes, written field by field.
class StateWriter final {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_string(const std::string& s);
  void put_vector(const Eigen::VectorXd& v);
  void put_doubles(const std::vector<double>& v);
  void put_bytes(const std::vector<std::uint8_t>& v);
  void put_rng(const Rng& rng);  // the whole engine state: a resumed stream draws what this one would
  const std::string& bytes() const { return out_; }

 private:
  std::string out_;
};

// Reads what StateWriter wrote; every read past the end, or a size beyond what is left, throws
// CheckpointError naming `source` (the file and section).
class StateReader final {
 public:
  StateReader(const std::string& bytes, std::string source) : in_(bytes), source_(std::move(source)) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string get_string();
  // `expected_size` < 0: any size; else a vector of another size is refused (a checkpoint of
  // another rule base).
  Eigen::VectorXd get_vector(Eigen::Index expected_size = -1);
  std::vector<double> get_doubles();
  std::vector<std::uint8_t> get_bytes();
  void get_rng(Rng& rng);
  void expect_end() const;
  [[noreturn]] void fail(const std::string& what) const;
  const std::string& source() const { return source_; }

 private:
  std::uint64_t get_count(std::uint64_t element_size);
  void need(std::uint64_t n) const;
  const std::string& in_;
  std::string source_;
  std::size_t pos_ = 0;
};

struct Checkpoint {
  std::vector<std::pair<std::string, std::string>> sections;

  void add(std::string name, std::string bytes) { sections.emplace_back(std::move(name), std::move(bytes)); }
  bool has(const std::string& name) const;
  // Throws CheckpointError naming `source` when the section is missing.
  const std::string& section(const std::string& name, const std::string& source) const;
};

inline constexpr std::uintmax_t kMaxCheckpointBytes = 1u << 30;

std::string checkpoint_bytes(const Checkpoint& c);
// Throws CheckpointError on anything but a well-formed file of this version (bad magic, a
// truncated or corrupt payload: the checksum).
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source);
// `durable` = false skips the fsyncs (still atomic against a killed process, not against a power
// loss): a node saving as it is stopped must end within 100 ms of SIGTERM.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c, bool durable = true);
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace tdswitch::facl
