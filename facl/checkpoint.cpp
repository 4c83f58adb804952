#include "facl/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <iterator>
#include <sstream>

namespace tdswitch::facl {
namespace {

constexpr char kMagic[8] = {'T', 'D', 'S', 'W', 'C', 'K', 'P', '\n'};

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ULL;
  return h;
}

}  // namespace

void StateWriter::put_string(const std::string& s) {
  put(static_cast<std::uint64_t>(s.size()));
  out_ += s;
}

void StateWriter::put_vector(const Eigen::VectorXd& v) {
  put(static_cast<std::uint64_t>(v.size()));
  out_.append(reinterpret_cast<const char*>(v.data()), static_cast<std::size_t>(v.size()) * sizeof(double));
}

void StateWriter::put_doubles(const std::vector<double>& v) {
  put(static_cast<std::uint64_t>(v.size()));
  out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

void StateWriter::put_bytes(const std::vector<std::uint8_t>& v) {
  put(static_cast<std::uint64_t>(v.size()));
  out_.append(reinterpret_cast<const char*>(v.data()), v.size());
}

void StateWriter::put_rng(const Rng& rng) {
  std::ostringstream text;  // the standard's textual form is the engine's complete state
  text << rng;
  put_string(text.str());
}

void StateReader::need(std::uint64_t n) const {
  if (in_.size() - pos_ < n) fail("ends early (truncated or corrupt)");
}

void StateReader::fail(const std::string& what) const { throw CheckpointError("checkpoint " + source_ + ": " + what); }

std::uint64_t StateReader::get_count(std::uint64_t element_size) {
  const auto n = get<std::uint64_t>();
  if (n > (in_.size() - pos_) / element_size) fail("a size of " + std::to_string(n) + " beyond its end (corrupt)");
  return n;
}

std::string StateReader::get_string() {
  const auto n = get_count(1);
  std::string s = in_.substr(pos_, n);
  pos_ += n;
  return s;
}

Eigen::VectorXd StateReader::get_vector(Eigen::Index expected_size) {
  const auto n = get_count(sizeof(double));
  if (expected_size >= 0 && n != static_cast<std::uint64_t>(expected_size))
    fail("holds " + std::to_string(n) + " parameters where " + std::to_string(expected_size) +
         " are expected (another rule base)");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  std::memcpy(v.data(), in_.data() + pos_, n * sizeof(double));
  pos_ += n * sizeof(double);
  return v;
}

std::vector<double> StateReader::get_doubles() {
  const auto n = get_count(sizeof(double));
  std::vector<double> v(n);
  std::memcpy(v.data(), in_.data() + pos_, n * sizeof(double));
  pos_ += n * sizeof(double);
  return v;
}

std::vector<std::uint8_t> StateReader::get_bytes() {
  const auto n = get_count(1);
  std::vector<std::uint8_t> v(in_.begin() + static_cast<std::ptrdiff_t>(pos_),
                              in_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  return v;
}

void StateReader::get_rng(Rng& rng) {
  std::istringstream text(get_string());
  Rng r;
  text >> r;
  if (text.fail()) fail("a random stream's state does not parse");
  rng = r;
}

void StateReader::expect_end() const {
  if (pos_ != in_.size()) fail(std::to_string(in_.size() - pos_) + " bytes left over (another version?)");
}

bool Checkpoint::has(const std::string& name) const {
  for (const auto& s : sections)
    if (s.first == name) return true;
  return false;
}

const std::string& Checkpoint::section(const std::string& name, const std::string& source) const {
  for (const auto& s : sections)
    if (s.first == name) return s.second;
  throw CheckpointError("checkpoint " + source + ": no section '" + name + "'");
}

std::string checkpoint_bytes(const Checkpoint& c) {
  StateWriter payload;
  payload.put(static_cast<std::uint32_t>(c.sections.size()));
  for (const auto& [name, bytes] : c.sections) {
    payload.put_string(name);
    payload.put_string(bytes);
  }
  StateWriter whole;
  for (const char ch : kMagic) whole.put(ch);
  whole.put(kCheckpointVersion);
  whole.put(static_cast<std::uint64_t>(payload.bytes().size()));
  std::string out = whole.bytes() + payload.bytes();
  const std::uint64_t sum = fnv1a(payload.bytes().data(), payload.bytes().size());
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return out;
}

Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source) {
  const auto fail = [&](const std::string& what) -> void { throw CheckpointError("checkpoint " + source + ": " + what); };
  constexpr std::size_t kHeader = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail("not a tdswitch checkpoint (bad magic or too short)");
  std::uint32_t version = 0;
  std::uint64_t size = 0;
  std::memcpy(&version, bytes.data() + sizeof kMagic, sizeof version);
  std::memcpy(&size, bytes.data() + sizeof kMagic + sizeof version, sizeof size);
  if (version != kCheckpointVersion)
    fail("version " + std::to_string(version) + ", this build reads " + std::to_string(kCheckpointVersion));
  if (size > bytes.size() - kHeader || bytes.size() - kHeader - size != sizeof(std::uint64_t))
    fail("truncated or padded: the header announces " + std::to_string(size) + " payload bytes, the file holds " +
         std::to_string(bytes.size()) + " bytes in all");
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + kHeader + size, sizeof sum);
  if (sum != fnv1a(bytes.data() + kHeader, size)) fail("checksum mismatch (corrupt)");
  const std::string payload = bytes.substr(kHeader, size);
  StateReader in(payload, source);
  Checkpoint c;
  const auto count = in.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < count; ++i) {
    std::string name = in.get_string();
    std::string data = in.get_string();
    c.add(std::move(name), std::move(data));
  }
  in.expect_end();
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c, bool durable) {
  const std::string bytes = checkpoint_bytes(c);
  const std::string target = path.string();
  const std::string tmp = target + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CheckpointError("cannot write checkpoint " + target + ": " + std::strerror(errno));
  std::size_t done = 0;
  bool ok = true;
  while (ok && done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  const int saved = errno;
  ok = ok && (!durable || ::fsync(fd) == 0);
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = ok ? errno : saved;
    ::unlink(tmp.c_str());
    throw CheckpointError("cannot write checkpoint " + target + ": " + std::strerror(err));
  }
  if (!durable) return;
  // The rename itself must reach the disk before an older checkpoint is removed.
  const std::string dir = path.has_parent_path() ? path.parent_path().string() : std::string(".");
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw CheckpointError("checkpoint " + source + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxCheckpointBytes) throw CheckpointError("checkpoint " + source + ": unreadable or too large");
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw CheckpointError("checkpoint " + source + ": cannot read");
  return parse_checkpoint(bytes, source);
}

}  // namespace tdswitch::facl
