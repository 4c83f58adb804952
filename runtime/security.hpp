#pragma once
// DDS Security for a tdswitch process (`--secure DIR`): authentication, encryption and access
// control with the DDS Security plugins of Debian's Cyclone (libddsc0debian), named by absolute path
// in the config's Domain/Security (they are not on the loader path; docs/middleware-notes.md 6).
//
// DIR is what `tdswitch-certs DIR` makes: ca_cert.pem, governance.p7s, and one folder per identity
// with cert.pem, key.pem, permissions.p7s. A role "controller/diana" uses DIR/controller-diana.
// The Security section is a second XML fragment after the base config in the list Cyclone reads
// (its URI list is comma-separated: paths with a comma are refused).
#include <string>
#include <string_view>

#include "runtime/config.hpp"

namespace tdswitch::runtime {

// Where the plugins are (the Debian path unless TDSWITCH_DDS_SECURITY_LIBDIR is set and not empty).
std::string security_library_dir();

// "controller/diana" -> "controller-diana"; throws std::invalid_argument on an empty role.
std::string identity_name(std::string_view role);

// The Domain/Security XML fragment for `identity` in `dir`. Throws std::invalid_argument naming a
// file that is missing, or a path Cyclone's config list cannot carry.
std::string security_config_xml(const std::string& dir, std::string_view identity);

// `base` with DDS Security as `identity` of `dir` (config.security names it; describe() says it),
// and the discovery secret of `dir/<identity>/discovery.key` (config.discovery: sealed_identity.hpp).
DomainConfig with_security(DomainConfig base, const std::string& dir, std::string_view identity);

}  // namespace tdswitch::runtime
