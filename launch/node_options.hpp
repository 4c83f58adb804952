#pragma once
// The flags of a deployed run (launch/node_flags.hpp), applied to Cyclone DDS: the pacing as the
// runtime's, and make_config (CPU pinning, scheduling, the DDS config, --secure). Header-only, for
// the executables of a deployed run (it needs the DDS runtime, which assembly/, experiments/ and studies/ do not link: `tdswitch`
// builds without DDS).
#include <chrono>
#include <string>

#include "launch/node_flags.hpp"
#include "runtime/config.hpp"
#include "runtime/cpu_affinity.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace tdswitch::app {

struct DeployOptions : DeployFlags {
  runtime::Pacing pacing() const { return realtime() ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep; }
};

struct NodeOptions final : NodeFlags {
  runtime::Pacing pacing() const { return realtime() ? runtime::Pacing::kRealtime : runtime::Pacing::kLockstep; }

  // Validates the experiment, run id and config; pins the CPUs and applies --dds-config and, with
  // --secure, the identity of `role` ("plant", "controller/diana", "switch/team"). Throws with a
  // clear message.
  Config make_config(const std::string& role) const {
    Config c = assemble("a deployed node");
    runtime::validate_run_id(run);
    // Before the first participant: Cyclone's threads inherit the affinity.
    if (!cpus.empty()) runtime::pin_process_to(runtime::parse_cpu_list(cpus));
    if (sched == "batch" || (sched == "auto" && pacing() == runtime::Pacing::kLockstep)) runtime::use_batch_scheduling();
    runtime::DomainConfig dds = runtime::resolve_domain_config(dds_config);
    if (!secure.empty()) dds = runtime::with_security(std::move(dds), secure, runtime::identity_name(role));
    runtime::set_default_domain_config(std::move(dds));
    return c;
  }
};

using NodeCommand = BasicNodeCommand<NodeOptions>;

}  // namespace tdswitch::app
