#include "launch/launch_plan.hpp"

#include <algorithm>

#include "experiments/run_output.hpp"
#include "messages/role.hpp"

namespace tdswitch::launch {

using experiments::node_summary_path;

std::vector<std::string> node_roles(const Deployment& d) {
  std::vector<std::string> roles;
  for (const auto& a : d.names) roles.push_back(msg::Role::controller(a).to_string());
  for (const auto& u : d.units) roles.push_back(msg::Role::switch_unit(u).to_string());
  roles.push_back(msg::Role::plant().to_string());
  return roles;
}

std::vector<std::string> common_node_args(const Deployment& d, const std::string& run, int resume_from) {
  std::vector<std::string> common{d.experiment,         "--config", (d.out_dir / "config.yaml").string(),
                                  "--run",              run,        "--domain",
                                  std::to_string(d.domain), "--pace", d.pace,
                                  "--startup-timeout",  std::to_string(d.startup_timeout_s),
                                  "--checkpoint-every", std::to_string(d.checkpoint_every)};
  if (resume_from >= 0) common.insert(common.end(), {"--resume-from", std::to_string(resume_from)});
  if (!d.dds_config.empty()) common.insert(common.end(), {"--dds-config", d.dds_config});
  if (d.cpus != "none") common.insert(common.end(), {"--cpus", d.cpus});
  common.insert(common.end(), {"--sched", d.sched});
  if (!d.secure.empty()) common.insert(common.end(), {"--secure", d.secure});  // each child: its role's identity
  return common;
}

std::filesystem::path node_log_path(const std::filesystem::path& out, const std::string& role,
                                    const std::string& suffix) {
  return out / "logs" / (msg::Role::parse(role).file_name() + suffix + ".log");
}

std::filesystem::path node_status_path(const std::filesystem::path& out, const std::string& role) {
  return msg::Role::parse(role).kind() == msg::RoleKind::kPlant ? out / "summary.failed.json" : node_summary_path(out, role);
}

namespace {

// The executable and the role's own flags.
std::vector<std::string> node_argv(const Deployment& d, const std::string& role) {
  const std::string out = d.out_dir.string();
  const msg::Role r = msg::Role::parse(role);
  if (r.kind() == msg::RoleKind::kPlant) return {(d.bin / "tdswitch-plant").string(), "--out", out, "--quiet"};
  const std::string& who = r.name();
  if (r.kind() == msg::RoleKind::kController) {
    const auto exe = d.controller_exe.find(who);
    return {exe != d.controller_exe.end() ? exe->second : (d.bin / "tdswitch-controller").string(),
            "--agent", who, "--llp", d.llp, "--out", out};
  }
  std::vector<std::string> argv{(d.bin / "tdswitch-switch").string(), "--agent", who, "--out", out};
  if (learning_switch::switch_mode_info(d.mode).needs_hlp) argv.insert(argv.end(), {"--hlp", d.hlp});
  if (d.switch_calibrates) argv.insert(argv.end(), {"--llp", d.llp});
  return argv;
}

}  // namespace

std::vector<ChildSpec> plan_nodes(const Deployment& d, const std::vector<std::string>& common,
                                  const std::string& log_suffix) {
  std::vector<ChildSpec> plan;
  for (const auto& role : node_roles(d)) {
    std::vector<std::string> argv = node_argv(d, role);
    argv.insert(argv.begin() + 1, common.begin(), common.end());
    plan.push_back({role, std::move(argv), node_log_path(d.out_dir, role, log_suffix), node_status_path(d.out_dir, role)});
  }
  return plan;
}

}  // namespace tdswitch::launch
