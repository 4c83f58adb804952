#include "runtime/config.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

#include "runtime/dds.hpp"

namespace tdswitch::runtime {
namespace {

// Checked on this machine with Cyclone 0.10.2 (docs/middleware-notes.md 3). Receive sockets still bind 0.0.0.0 (no
// 0.10 option changes that), but only 127.0.0.1 is advertised and nothing is sent elsewhere.
constexpr std::string_view kLoopbackXml =
    R"(<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any">)"
    R"(<General>)"
    R"(<Interfaces><NetworkInterface name="lo" priority="default" multicast="false"/></Interfaces>)"
    R"(<AllowMulticast>false</AllowMulticast><DontRoute>true</DontRoute>)"
    R"(</General>)"
    R"(<Discovery><ParticipantIndex>auto</ParticipantIndex>)"
    R"(<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>)"
    R"(<Peers><Peer address="127.0.0.1"/></Peers>)"
    // A killed peer is noticed when its lease expires: 2 s rather than the default 10 s (docs/design.md 8.4).
    // With that lease Cyclone announces a participant every 1.6 s, and an idle one (a switch within
    // an episode) renews its lease by little else: a stall of the host of about 1 s could expire
    // it. Announced every 250 ms, a stall shorter than 1.75 s is ridden through.
    R"(<LeaseDuration>2s</LeaseDuration><SPDPInterval>250ms</SPDPInterval></Discovery>)"
    // A deleted reliable writer waits this long for unacknowledged samples (default 1 s). The nodes
    // wait for their acknowledgements themselves before a clean exit; on SIGTERM the linger is what
    // stood between the summary and the exit (about 180 ms).
    R"(<Internal><WriterLingerDuration>20ms</WriterLingerDuration></Internal>)"
    // Receive buffers of 128 KiB instead of 1 MiB: a buffer's pages become resident as messages
    // fill it, so with the default an idle node's RSS grew ~140 KiB a minute until the first
    // buffer was full (bench/soak.py); with these it is flat after 2-3 minutes. A chunk holds
    // one datagram: 16 KiB is above MaxMessageSize (14720 B), and larger samples are fragmented.
    R"(<Sizing><ReceiveBufferSize>128KiB</ReceiveBufferSize><ReceiveBufferChunkSize>16KiB</ReceiveBufferChunkSize></Sizing>)"
    R"(</Domain></CycloneDDS>)";

// Recursive: a DomainHandle's destructor takes it too, and may run while it is held (the last
// reference dropped inside acquire_domain); deleting under the lock keeps a concurrent acquire from
// finding the domain half gone.
std::recursive_mutex& registry_mutex() {
  static std::recursive_mutex m;
  return m;
}

// The domains this process created and still uses, by id.
std::map<dds_domainid_t, std::weak_ptr<const DomainHandle>>& registry() {
  static std::map<dds_domainid_t, std::weak_ptr<const DomainHandle>> r;
  return r;
}

std::optional<DomainConfig>& default_override() {
  static std::optional<DomainConfig> c;
  return c;
}

}  // namespace

std::string_view embedded_config_xml() { return kLoopbackXml; }

std::string DomainConfig::describe() const {
  if (!security.empty()) {
    DomainConfig plain = *this;
    plain.security.clear();
    plain.text = text.substr(0, text.rfind(",<CycloneDDS"));
    return plain.describe() + " with DDS Security as " + security;
  }
  switch (origin) {
    case ConfigOrigin::kEmbedded:
      return "the embedded loopback config";
    case ConfigOrigin::kEnvironment:
      return "CYCLONEDDS_URI=" + text;
    case ConfigOrigin::kFile:
      return "the config file " + text.substr(std::string_view("file://").size());
  }
  return "?";
}

DomainConfig resolve_domain_config(const std::string& explicit_file, const char* environment_uri) {
  if (!explicit_file.empty()) {
    std::error_code ec;
    const auto path = std::filesystem::absolute(explicit_file, ec);
    std::ifstream in(path);
    if (ec || !in || !std::filesystem::is_regular_file(path, ec))
      throw std::invalid_argument("dds config: cannot read the file '" + explicit_file + "'");
    // Cyclone reads a list of URIs and XML fragments; a path with a comma would be split there.
    if (path.string().find(',') != std::string::npos)
      throw std::invalid_argument("dds config: the path '" + explicit_file + "' contains a comma");
    return {ConfigOrigin::kFile, "file://" + path.string(), {}};
  }
  if (environment_uri != nullptr && *environment_uri != '\0')
    return {ConfigOrigin::kEnvironment, environment_uri, {}};
  return {ConfigOrigin::kEmbedded, std::string(kLoopbackXml), {}};
}

DomainConfig resolve_domain_config(const std::string& explicit_file) {
  return resolve_domain_config(explicit_file, std::getenv("CYCLONEDDS_URI"));
}

void set_default_domain_config(DomainConfig config) {
  const std::lock_guard lock(registry_mutex());
  default_override() = std::move(config);
}

DomainConfig default_domain_config() {
  {
    const std::lock_guard lock(registry_mutex());
    if (default_override()) return *default_override();
  }
  return resolve_domain_config();
}

DomainHandle::DomainHandle(dds_domainid_t id, dds_entity_t handle, DomainConfig config)
    : id_(id), handle_(handle), config_(std::move(config)) {}

DomainHandle::~DomainHandle() {
  // Every participant of the domain is gone already.
  const std::lock_guard lock(registry_mutex());
  report_dds_error(dds_delete(handle_), "dds_delete", "deleting a domain");
}

std::shared_ptr<const DomainHandle> acquire_domain(dds_domainid_t id, const DomainConfig& config) {
  const std::lock_guard lock(registry_mutex());
  auto& slot = registry()[id];
  if (auto existing = slot.lock()) {
    if (existing->config() != config)
      throw std::runtime_error("dds: domain " + std::to_string(id) + " is in use with " +
                               existing->config().describe() + "; cannot apply " + config.describe());
    return existing;
  }
  const dds_entity_t handle = dds_create_domain(id, config.text.c_str());
  if (handle == DDS_RETCODE_PRECONDITION_NOT_MET)
    throw std::runtime_error("dds: domain " + std::to_string(id) +
                             " was created outside tdswitch::runtime (its config is unknown)");
  check(handle, "dds_create_domain", "creating domain " + std::to_string(id) + " with " + config.describe());
  auto created = std::make_shared<const DomainHandle>(id, handle, config);
  slot = created;
  return created;
}

}  // namespace tdswitch::runtime
