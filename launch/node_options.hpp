#pragma once
// The flags of a deployed run (launch/node_flags.hpp) for Cyclone DDS: the pacing as the runtime's,
// the config (make_config) and the DDS config of the node's role (domain_config: --dds-config and
// --secure), which its main sets as the process's default (runtime::set_default_domain_config).
// Header-only, for the executables of a deployed run (it needs the DDS runtime, which assembly/,
// experiments/ and studies/ do not link: `tdswitch` builds without DDS).
#include <chrono>
#include <string>

#include "launch/node_flags.hpp"
#include "messages/role.hpp"
#include "runtime/config.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace tdswitch::launch {

struct DeployOptions : DeployFlags {
  runtime::Pacing pacing() const { return realtime() ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep; }
};

struct NodeOptions final : NodeFlags {
  runtime::Pacing pacing() const { return realtime() ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep; }

  // The experiment's config, with the experiment and the run id checked; nothing else. Throws with
  // a clear message.
  assembly::Config make_config() const {
    assembly::Config c = assemble("a deployed node");
    runtime::validate_run_id(run);
    return c;
  }

  // --dds-config (default: the embedded loopback) and, with --secure, the identity of `role`.
  runtime::DomainConfig domain_config(const msg::Role& role) const {
    runtime::DomainConfig dds = runtime::resolve_domain_config(dds_config);
    if (!secure.empty()) dds = runtime::with_security(std::move(dds), secure, runtime::identity_name(role.to_string()));
    return dds;
  }
};

using NodeCommand = BasicNodeCommand<NodeOptions>;

}  // namespace tdswitch::launch
