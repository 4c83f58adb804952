#include "facl/policy_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

namespace tdswitch::facl {
namespace {

constexpr char kMagic[8] = {'T', 'D', 'S', 'W', 'P', 'O', 'L', '\n'};

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

class Writer {
 public:
  template <typename T>
  void put(T v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::string source) : in_(bytes), source_(std::move(source)) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == in_.size(); }
  void need(std::uint64_t n) const {
    if (in_.size() - pos_ < n)
      throw PolicyFileError("policy file " + source_ + ": payload ends early (corrupt)");
  }

 private:
  const std::string& in_;
  std::string source_;
  size_t pos_ = 0;
};

// A name read from a file as a message quotes it: cut, control characters escaped, so that a
// corrupt file of megabytes gives a one-line error.
std::string cut_name(const std::string& name) {
  constexpr size_t kMax = 60;
  std::string out;
  for (const char c : name.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += {'\\', 'x', kHex[u >> 4], kHex[u & 15]};
    } else {
      out += c;
    }
  }
  if (name.size() > kMax) out += "... (" + std::to_string(name.size()) + " characters)";
  return out;
}

std::string describe(const std::vector<FuzzyPartition>& inputs) {
  std::ostringstream s;
  s << inputs.size() << " inputs (";
  for (size_t i = 0; i < inputs.size(); ++i)
    s << (i ? ", " : "") << "[" << inputs[i].lo() << ", " << inputs[i].hi() << "] x "
      << inputs[i].count();
  s << ")";
  return s.str();
}

}  // namespace

const PolicyEntry& PolicyFile::entry(const std::string& name, const std::string& source) const {
  for (const auto& e : entries)
    if (e.name == name) return e;
  throw PolicyFileError("policy file " + source + ": no entry '" + cut_name(name) + "'");
}

double PolicyFile::meta_value(const std::string& key, const std::string& source) const {
  for (const auto& [k, v] : meta)
    if (k == key) return v;
  throw PolicyFileError("policy file " + source + ": no metadata '" + cut_name(key) + "'");
}

std::string policy_file_bytes(const PolicyFile& file) {
  Writer payload;
  payload.put_string(file.kind);
  payload.put(static_cast<std::uint32_t>(file.meta.size()));
  for (const auto& [k, v] : file.meta) {
    payload.put_string(k);
    payload.put(v);
  }
  payload.put(static_cast<std::uint32_t>(file.entries.size()));
  for (const auto& e : file.entries) {
    payload.put_string(e.name);
    payload.put(static_cast<std::uint32_t>(e.inputs.size()));
    for (const auto& p : e.inputs) {
      payload.put(p.lo());
      payload.put(p.hi());
      payload.put(static_cast<std::uint32_t>(p.count()));
    }
    payload.put(static_cast<std::uint32_t>(e.params.size()));
    for (Eigen::Index i = 0; i < e.params.size(); ++i) payload.put(e.params[i]);
  }
  Writer whole;
  whole.bytes().append(kMagic, sizeof kMagic);
  whole.put(kPolicyFileVersion);
  whole.put(static_cast<std::uint64_t>(payload.bytes().size()));
  whole.bytes() += payload.bytes();
  whole.put(fnv1a(payload.bytes()));
  return std::move(whole.bytes());
}

void write_policy_file(const std::filesystem::path& path, const PolicyFile& file) {
  const std::string bytes = policy_file_bytes(file);
  const std::string target = path.string();
  const std::string tmp = target + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw PolicyFileError("cannot write policy file " + target + ": " + std::strerror(errno));
  size_t done = 0;
  bool ok = true;
  while (ok && done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<size_t>(n);
  }
  const int saved = errno;
  ok = ok && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = ok ? errno : saved;
    ::unlink(tmp.c_str());
    throw PolicyFileError("cannot write policy file " + target + ": " + std::strerror(err));
  }
}

PolicyFile read_policy_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  // Only a regular file, and only as many bytes as it holds: a directory or a device (/dev/zero
  // reads without end) is refused by name before anything is read.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(status))
    throw PolicyFileError("policy file " + source + ": is a directory, not a policy file");
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw PolicyFileError("policy file " + source + ": is not a regular file (a device or a pipe?)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PolicyFileError("cannot open policy file " + source + ": " + std::strerror(errno));
  const auto file_size = std::filesystem::file_size(path, ec);
  if (ec) throw PolicyFileError("cannot read policy file " + source + ": " + ec.message());
  if (file_size > kMaxPolicyFileBytes)
    throw PolicyFileError("policy file " + source + ": " + std::to_string(file_size) + " bytes, more than any policy (" +
                          std::to_string(kMaxPolicyFileBytes) + ")");
  std::string bytes(static_cast<size_t>(file_size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    throw PolicyFileError("cannot read policy file " + source + ": " + std::strerror(errno));
  return parse_policy_file(bytes, source);
}

PolicyFile parse_policy_file(const std::string& bytes, const std::string& source) {
  constexpr size_t kHeader = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw PolicyFileError("policy file " + source + ": not a tdswitch policy file");
  std::uint32_t version;
  std::uint64_t size;
  std::memcpy(&version, bytes.data() + sizeof kMagic, sizeof version);
  std::memcpy(&size, bytes.data() + sizeof kMagic + sizeof version, sizeof size);
  if (version != kPolicyFileVersion)
    throw PolicyFileError("policy file " + source + ": version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(kPolicyFileVersion));
  // Compared as the payload's size: kHeader + size + the checksum wraps around for a size near 2^64
  // (a file of a few bytes then passed, and the checksum was read from before the buffer).
  constexpr size_t kChecksum = sizeof(std::uint64_t);
  if (bytes.size() < kHeader + kChecksum || size != bytes.size() - kHeader - kChecksum)
    throw PolicyFileError("policy file " + source + ": " + std::to_string(bytes.size()) +
                          " bytes, the header promises a payload of " + std::to_string(size) + " bytes and " +
                          std::to_string(kHeader + kChecksum) + " of header and checksum (truncated?)");
  const std::string payload = bytes.substr(kHeader, size);
  std::uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + kHeader + size, sizeof checksum);
  if (checksum != fnv1a(payload))
    throw PolicyFileError("policy file " + source + ": checksum mismatch (corrupt)");

  Reader r(payload, source);
  PolicyFile file;
  file.kind = r.get_string();
  const auto meta_count = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < meta_count; ++i) {
    std::string key = r.get_string();
    const double value = r.get<double>();
    if (!std::isfinite(value))
      throw PolicyFileError("policy file " + source + ": metadata '" + cut_name(key) + "' is not finite");
    file.meta.emplace_back(std::move(key), value);
  }
  const auto entry_count = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < entry_count; ++i) {
    PolicyEntry e;
    e.name = r.get_string();
    const auto n = r.get<std::uint32_t>();
    std::int64_t rules = 1;
    for (std::uint32_t k = 0; k < n; ++k) {
      const double lo = r.get<double>();
      const double hi = r.get<double>();
      const auto count = r.get<std::uint32_t>();
      try {
        e.inputs.emplace_back(lo, hi, static_cast<int>(count));
      } catch (const std::invalid_argument& ex) {
        throw PolicyFileError("policy file " + source + ": entry '" + cut_name(e.name) + "': " + ex.what());
      }
      // A u32 counts the parameters: more rules than that is corrupt, and the product stays in range.
      if (rules > std::numeric_limits<std::uint32_t>::max() / count)  // count >= 2 here
        throw PolicyFileError("policy file " + source + ": entry '" + cut_name(e.name) + "': more than 2^32 rules (corrupt)");
      rules *= count;
    }
    const auto params = r.get<std::uint32_t>();
    if (params != rules)
      throw PolicyFileError("policy file " + source + ": entry '" + cut_name(e.name) + "' has " +
                            std::to_string(params) + " parameters for " + std::to_string(rules) +
                            " rules");
    r.need(std::uint64_t{params} * sizeof(double));  // before the allocation: a count is not its bytes
    e.params.resize(params);
    for (std::uint32_t k = 0; k < params; ++k) {
      e.params[k] = r.get<double>();
      if (!std::isfinite(e.params[k]))  // a checksum proves integrity, not sense
        throw PolicyFileError("policy file " + source + ": entry '" + cut_name(e.name) + "': parameter " + std::to_string(k) +
                              " is not finite");
    }
    file.entries.push_back(std::move(e));
  }
  if (!r.at_end()) throw PolicyFileError("policy file " + source + ": trailing bytes (corrupt)");
  return file;
}

void check_entry_shape(const PolicyEntry& entry, const std::vector<FuzzyPartition>& inputs,
                       const std::string& source) {
  if (entry.inputs != inputs)
    throw PolicyFileError("policy file " + source + ": entry '" + cut_name(entry.name) + "' has " +
                          describe(entry.inputs) + ", the configuration expects " +
                          describe(inputs));
  std::int64_t rules = 1;
  for (const auto& p : inputs) rules *= p.count();
  if (entry.params.size() != rules)
    throw PolicyFileError("policy file " + source + ": entry '" + cut_name(entry.name) + "' has " +
                          std::to_string(entry.params.size()) + " parameters for " + std::to_string(rules) + " rules");
}

}  // namespace tdswitch::facl
