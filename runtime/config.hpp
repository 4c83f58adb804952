#pragma once
// The Cyclone DDS configuration a tdswitch process runs with, and the process-wide domains made
// from it.
//
// Default: the embedded loopback-only config (docs/middleware-notes.md 3): interface `lo`, no multicast, unicast
// discovery to the peer 127.0.0.1, up to 33 participant indices per host (a run has 2N+2 participants
// and tests run several at once). So a user, a test or CI never depends on the environment.
// Overrides, strongest first: an explicit file (a `--dds-config FILE` flag), then the environment
// variable CYCLONEDDS_URI (when set and not empty; passed to Cyclone unchanged, so it may list
// files and XML fragments as Cyclone allows).
//
// The config is applied with dds_create_domain before the first participant of a domain exists; the
// domain lives while a Participant (dds.hpp) of it does.
#include <dds/dds.h>

#include <memory>
#include <string>
#include <string_view>

#include "runtime/sealed_identity.hpp"

namespace tdswitch::runtime {

// The loopback-only XML, applicable to any domain id.
std::string_view embedded_config_xml();

enum class ConfigOrigin { kEmbedded, kEnvironment, kFile };

struct DomainConfig {
  ConfigOrigin origin = ConfigOrigin::kEmbedded;
  std::string text;  // what dds_create_domain gets: XML, or "file://<absolute path>", or CYCLONEDDS_URI as is
  // Empty: no DDS Security. Else "<identity> of <folder>" (security.hpp: with_security adds the
  // Security fragment to `text`).
  std::string security = {};
  // Under DDS Security: what seals this process's discovery identity and opens its peers'
  // (sealed_identity.hpp); empty otherwise.
  DiscoverySecret discovery = {};
  std::string describe() const;  // for messages: "embedded loopback config", "file /x.xml", ...
  bool operator==(const DomainConfig&) const = default;
};

// Which config applies. `explicit_file` (empty: none) must be a readable file; else throws
// std::invalid_argument naming it. `environment_uri` is CYCLONEDDS_URI's value (nullptr: unset).
DomainConfig resolve_domain_config(const std::string& explicit_file, const char* environment_uri);
// The same, reading CYCLONEDDS_URI from the environment.
DomainConfig resolve_domain_config(const std::string& explicit_file = {});

// The config participants get when they name none: resolve_domain_config() unless set here (e.g.
// from --dds-config before the first participant). Thread-safe.
void set_default_domain_config(DomainConfig config);
DomainConfig default_domain_config();

// A created domain; dds_delete on the last release. Participants hold one each.
class DomainHandle final {
 public:
  DomainHandle(dds_domainid_t id, dds_entity_t handle, DomainConfig config);
  ~DomainHandle();
  DomainHandle(const DomainHandle&) = delete;
  DomainHandle& operator=(const DomainHandle&) = delete;

  dds_domainid_t id() const { return id_; }
  dds_entity_t handle() const { return handle_; }
  const DomainConfig& config() const { return config_; }

 private:
  dds_domainid_t id_;
  dds_entity_t handle_;
  DomainConfig config_;
};

// The domain `id` of this process, created with `config` if it does not exist yet. Throws
// std::runtime_error when Cyclone refuses the config, when the domain is alive with another config,
// or when it was created outside this function (its config is then unknown). Thread-safe.
std::shared_ptr<const DomainHandle> acquire_domain(dds_domainid_t id, const DomainConfig& config);

}  // namespace tdswitch::runtime
