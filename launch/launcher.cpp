// tdswitch-launch NAME [the options of tdswitch run] --pace lockstep|realtime [--run ID]
//   [--domain N] [--dds-config FILE] [--secure DIR]
// Starts one tdswitch-plant, one tdswitch-controller per agent and one tdswitch-switch per unit
// (per agent, or one for switch.scope=team) as child processes (fork/exec, the binaries next to
// this one), every child with the same run id, domain, DDS config, --secure folder (each child then
// authenticates as its own role: plant, controller-<agent>, switch-<unit>) and the effective configuration
// (written to OUT/config.yaml; the seed is in it). Each child's stdout and stderr go to
// OUT/logs/<role>.log ("controller/diana" -> controller-diana.log); OUT/logs/pids.txt lists
// "<role> <pid>". SIGINT and SIGTERM are forwarded. When a child fails, the others get a few
// seconds to notice (the plant names the lost peer itself), then SIGTERM, then SIGKILL; the
// launcher exits non-zero naming the child and what it said in its status file (or, when it wrote
// none, how it died). Without --llp (and --hlp, for switch.mode=learned) it first trains them
// in-process into OUT/pretrain and OUT/switch-train, as `tdswitch run X-deploy`.
//
// The parts: launch/launch_plan (which processes, with which argv), launch/launch_supervisor
// (starting, reaping, stopping them; their status files), launch/launch_watch (the progress line
// and the --cpus auto trial); here the checks of a request, the prerequisites, the attempts
// (--respawn) and the outcome.
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "launch/launcher.hpp"
#include "assembly/parameters.hpp"
#include "facl/policy_file.hpp"

#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "experiments/checkpoints.hpp"
#include "experiments/experiments.hpp"
#include "experiments/experiment_switches.hpp"
#include "experiments/prerequisites.hpp"
#include "experiments/run_output.hpp"
#include "messages/role.hpp"
#include "launch/launch_plan.hpp"
#include "launch/launch_supervisor.hpp"
#include "launch/launch_watch.hpp"
#include "launch/node_options.hpp"
#include "runtime/config.hpp"
#include "runtime/cpu_affinity.hpp"
#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace fs = std::filesystem;

namespace tdswitch::launch {

using assembly::GameSetup;
using assembly::read_parameters;
using experiments::Prerequisite;
using experiments::RunRecord;
using experiments::latest_common_checkpoint;
using experiments::prepare_output_folder;
using experiments::train_prerequisite;
using experiments::write_file_atomically;

namespace {

// How long the launcher listens for a live run with its id before it starts anything.
constexpr std::chrono::milliseconds kLiveRunWindow{1000};

// ---- The checks of a request: everything is refused before anything is trained or started.

void check_folder_options(const LaunchOptions& options) {
  if (options.out.empty() && options.resume.empty()) throw std::invalid_argument("give --out DIR (or --resume DIR)");
  if (!options.out.empty() && !options.resume.empty() && options.out != options.resume)
    throw std::invalid_argument("--out " + options.out + " and --resume " + options.resume + " name different folders");
  if (!options.resume.empty() && options.force)
    throw std::invalid_argument("--resume keeps what the run wrote; --force would remove it");
}

std::string default_run_id() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return "r" + std::to_string(::getpid()) + "-" + std::to_string(t.tv_sec % 100000000);
}

// What the options say as they are, before any check of the game or the host.
Deployment deployment_from(const LaunchOptions& o) {
  Deployment d;
  d.config = o.deploy.assemble("tdswitch-launch");
  d.experiment = o.deploy.experiment;
  d.pace = o.deploy.pace;
  d.domain = o.deploy.domain;
  d.startup_timeout_s = o.deploy.startup_timeout_s;
  d.checkpoint_every = o.checkpoint_every;
  d.sched = o.sched;
  d.resuming = !o.resume.empty();
  d.out_dir = fs::absolute(d.resuming ? o.resume : o.out);
  d.bin = fs::read_symlink("/proc/self/exe").parent_path();
  d.force = o.force;
  d.quiet = o.quiet;
  d.respawn = o.respawn;
  d.max_respawns = o.max_respawns;
  d.run = o.run.empty() ? default_run_id() : o.run;
  d.llp = o.llp;
  d.hlp = o.hlp;
  return d;
}

// --cpus: auto (the last CPU this process may use; in lockstep a trial of both placements), none,
// or a list of CPUs this process may use.
void resolve_cpus(Deployment& d, std::string cpus) {
  if (cpus == "auto") {
    const auto allowed = runtime::allowed_cpus();
    cpus = std::to_string(allowed.back());
    // Real time keeps one CPU (a vCPU stall then shows as the plant's own lateness, not as a
    // controller's miss). Lockstep starts there and tries both placements on the running nodes
    // (PlacementTrial).
    if (d.pace == "lockstep" && allowed.size() > 1) d.trial_cpus = allowed;
  }
  if (cpus != "none") {
    const auto list = runtime::parse_cpu_list(cpus);
    const auto allowed = runtime::allowed_cpus();
    for (const int c : list)
      if (std::find(allowed.begin(), allowed.end(), c) == allowed.end())
        throw std::invalid_argument("--cpus " + cpus + ": CPU " + std::to_string(c) + " is not available (this process may use " +
                                    runtime::format_cpu_list(allowed) + ")");
    cpus = runtime::format_cpu_list(list);
  }
  d.cpus = cpus;
}

// --controller-exe AGENT=PATH: a bare name is looked up next to tdswitch-launch.
std::map<std::string, std::string> controller_executables(const std::vector<std::string>& specs, const Deployment& d) {
  std::map<std::string, std::string> exes;
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    const std::string agent = spec.substr(0, eq);
    if (eq == std::string::npos || eq + 1 == spec.size() || std::find(d.names.begin(), d.names.end(), agent) == d.names.end())
      throw std::invalid_argument("--controller-exe " + spec + ": give AGENT=PATH with AGENT one of the game's agents");
    if (exes.count(agent) != 0) throw std::invalid_argument("--controller-exe: agent " + agent + " given twice");
    const fs::path exe = spec.substr(eq + 1);
    const fs::path found = exe.has_parent_path() ? fs::absolute(exe) : d.bin / exe;
    if (::access(found.c_str(), X_OK) != 0)
      throw std::invalid_argument("--controller-exe " + spec + ": " + found.string() + " is not an executable");
    exes[agent] = found.string();
  }
  return exes;
}

std::vector<std::string> checkpoint_roles(const Deployment& d);

// --secure: every identity this launch needs must be there.
void check_identities(const Deployment& d) {
  std::vector<std::string> roles = checkpoint_roles(d);
  roles.insert(roles.begin() + 1, msg::Role::launcher().to_string());  // plant, launcher, the others
  for (const auto& r : roles) (void)runtime::security_config_xml(d.secure, runtime::identity_name(r));
}

// Two launches with one run id would read each other's samples: refuse an id whose plant or
// launcher some participant of the domain already announces. Discovery on one host answers in milliseconds; `window` bounds the
// wait for a quiet domain. The participant is gone again before any fork.
void refuse_live_run(const std::string& run, int domain, std::chrono::milliseconds window) {
  runtime::ParticipantOptions anonymous;  // no identity: it does not count as a member of the run
  anonymous.domain = domain;
  const runtime::Participant probe(anonymous);
  runtime::DiscoveryBarrier barrier(probe, run);
  const auto until = std::chrono::steady_clock::now() + window;
  while (std::chrono::steady_clock::now() < until) {
    barrier.update();
    // Live means another launch or plant: a stray participant claiming some other role of the run
    // is the nodes' to refuse (duplicate roles) or to ignore (the sender gate).
    const auto roles = barrier.present_roles();
    if (barrier.present(msg::Role::plant().to_string()) || barrier.present(msg::Role::launcher().to_string())) {
      std::string list;
      for (const auto& r : roles) list += (list.empty() ? "" : ", ") + r;
      throw std::invalid_argument("--run " + run + ": this run id is live in domain " + std::to_string(domain) +
                                  " (" + list + "); choose another id or stop that run");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// The launcher's own DDS config (the probe below and its presence in the run), as the nodes'.
void join_domain(const Deployment& d) {
  runtime::DomainConfig dds = runtime::resolve_domain_config(d.dds_config);
  if (!d.secure.empty()) dds = runtime::with_security(std::move(dds), d.secure, msg::Role::launcher().to_string());
  runtime::set_default_domain_config(std::move(dds));
  refuse_live_run(d.run, d.domain, kLiveRunWindow);
}

void check_given_policies(const GameSetup& setup, const Deployment& d) {
  const std::uint64_t seed = read_parameters(d.config).experiment.seed;
  if (!d.llp.empty()) {
    auto agents = assembly::make_agents(setup, d.names, seed);
    assembly::load_llp(agents, d.names, d.llp, setup.llp_kind());
  }
  if (!d.hlp.empty() && learning_switch::switch_mode_info(d.mode).needs_hlp) {
    learning_switch::SwitchParams params = assembly::switch_params_from(d.config);
    assembly::load_hlp(d.hlp, d.units, params, seed, false, setup.hlp_kind());
  }
}

Deployment resolve(const LaunchOptions& options) {
  check_folder_options(options);
  Deployment d = deployment_from(options);
  runtime::validate_run_id(d.run);
  resolve_cpus(d, options.cpus);
  d.dds_config = options.deploy.dds_config;
  if (!d.dds_config.empty()) {
    runtime::resolve_domain_config(d.dds_config, nullptr);  // refuses an unreadable file now
    d.dds_config = fs::absolute(d.dds_config).string();
  }
  const GameSetup setup = assembly::make_game_setup(d.config.game(), d.config);
  d.game = setup.name;
  d.names = setup.game->agent_names();
  d.units = assembly::switch_units(d.config, d.names);
  d.mode = read_parameters(d.config).experiment.switch_.mode;
  d.switch_calibrates = experiments::switch_calibrates_on_llp(d.config);
  d.controller_exe = controller_executables(options.controller_exe, d);
  if (!options.deploy.secure.empty()) {
    d.secure = fs::absolute(options.deploy.secure).string();
    check_identities(d);
  }
  join_domain(d);
  check_given_policies(setup, d);
  return d;
}

// ---- --resume: where the run left off.

// The roles whose checkpoints a resumed launch needs, the plant first (as the messages list them).
std::vector<std::string> checkpoint_roles(const Deployment& d) {
  std::vector<std::string> roles{msg::Role::plant().to_string()};
  for (const auto& a : d.names) roles.push_back(msg::Role::controller(a).to_string());
  for (const auto& u : d.units) roles.push_back(msg::Role::switch_unit(u).to_string());
  return roles;
}

bool run_is_complete(const Deployment& d) {
  RunRecord::check_resume(d.out_dir, d.experiment, d.config.to_yaml());
  if (experiments::read_run_status(d.out_dir)->status != "complete") return false;
  std::fprintf(stderr, "tdswitch-launch: --resume %s: the run is complete already; nothing to do\n", d.out_dir.c_str());
  return true;
}

// The newest episode every node has a checkpoint of; refuses (facl::CheckpointError) when there is none.
int common_checkpoint(const Deployment& d) {
  const auto roles = checkpoint_roles(d);
  if (const auto e = latest_common_checkpoint(d.out_dir, roles)) return *e;
  std::string have;
  for (const auto& r : roles) {
    const auto list = experiments::CheckpointStore(d.out_dir, {d.experiment, "", r}).episodes();
    have += (have.empty() ? "" : ", ") + r + ": " + (list.empty() ? "none" : std::to_string(list.size()) + " up to " + std::to_string(list.back()));
  }
  throw facl::CheckpointError("--resume " + d.out_dir.string() + ": no episode that every node has a checkpoint of (" +
                              have + ")");
}

// ---- The prerequisites, in-process, as `tdswitch run X-deploy` makes them.

void train_prerequisites(Deployment& d, const std::stop_token& stop) {
  if (d.llp.empty())
    d.llp = train_prerequisite({Prerequisite::kPretrain, d.config, d.out_dir, std::nullopt, d.resuming, d.quiet, stop}).string();
  if (learning_switch::switch_mode_info(d.mode).needs_hlp && d.hlp.empty())
    d.hlp = train_prerequisite({Prerequisite::kSwitchTrain, d.config, d.out_dir, fs::path(d.llp), d.resuming, d.quiet, stop})
                .string();
  d.llp = fs::absolute(d.llp).string();
  if (!d.hlp.empty()) d.hlp = fs::absolute(d.hlp).string();
}

// ---- The attempts: the first, then (--respawn) one per node death.

struct AttemptEnd {
  std::string failure;  // the launcher's error; empty when no node failed
  std::string ended;    // how the failed node ended, for the respawn line
};

void write_pids(const fs::path& out_dir, const Supervisor& supervisor) {
  std::ofstream pids(out_dir / "logs" / "pids.txt");
  pids << "launcher " << ::getpid() << '\n';
  for (const auto& c : supervisor.children()) pids << c.spec.role << ' ' << c.pid << '\n';
}

AttemptEnd run_attempt(Deployment& d, WatchState& watched, int attempt, int resume_from, const runtime::StopToken& stop) {
  // A respawned attempt runs under a run id of its own (the dead node's participant may linger in
  // discovery until its lease ends, and would claim its role twice).
  const std::string run = attempt == 0 ? d.run : d.run.substr(0, 58) + "-r" + std::to_string(attempt);  // ids: <= 64
  const std::string log_suffix = attempt == 0 ? "" : ".respawn-" + std::to_string(attempt);
  Supervisor supervisor;
  for (auto& child : plan_nodes(d, common_node_args(d, run, resume_from), log_suffix)) supervisor.start(std::move(child));
  // The launcher joins the run too, after the last fork (a child must not inherit DDS threads), so
  // that tdswitch-monitor shows every process of the launch, the supervisor included.
  const runtime::Participant presence(runtime::participant_options(run, msg::Role::launcher().to_string(), d.domain));
  write_pids(d.out_dir, supervisor);
  if (!d.quiet || resume_from >= 0)
    std::fprintf(stderr, "tdswitch-launch: run %s: %zu processes%s%s, logs in %s\n", run.c_str(), supervisor.children().size(),
                 d.cpus == "none" ? "" : (" on CPU " + d.cpus).c_str(),
                 resume_from >= 0 ? (" from the checkpoint of episode " + std::to_string(resume_from)).c_str() : "",
                 (d.out_dir / "logs").c_str());
  std::vector<pid_t> pids;
  for (const auto& c : supervisor.children()) pids.push_back(c.pid);
  AttemptWatch watch(d, watched, pids, resume_from);
  const std::size_t plant = supervisor.children().size() - 1;  // the plan starts it last
  const auto failed = supervisor.supervise(plant, {[&] { watch.poll(); }, [&] { return stop.stop_requested(); }});
  watch.finish();
  if (!failed) return {};
  return {failure_message(supervisor, *failed, plant), supervisor.describe_end(*failed)};
}

// Each respawn starts from the newest episode every node has a checkpoint of.
AttemptEnd run_attempts(Deployment& d, WatchState& watched, int resume_from, const runtime::StopToken& stop) {
  for (int attempt = 0;; ++attempt) {
    AttemptEnd end = run_attempt(d, watched, attempt, resume_from, stop);
    if (stop.stop_requested() || end.failure.empty() || !d.respawn) return end;
    if (attempt >= d.max_respawns) {
      end.failure = "gave up after " + std::to_string(d.max_respawns) + " respawns; the last failure: " + end.failure;
      return end;
    }
    const auto e = latest_common_checkpoint(d.out_dir, checkpoint_roles(d));
    resume_from = e ? *e : -1;
    std::fprintf(stderr, "tdswitch-launch: %s; respawning every node from %s (respawn %d of at most %d)\n",
                 end.ended.c_str(), e ? ("the checkpoint of episode " + std::to_string(*e)).c_str() : "the start (no common checkpoint)",
                 attempt + 1, d.max_respawns);
  }
}

// ---- The outcome.

// The controllers' and switches' OUT/nodes/<role>.json into the plant's summary ("nodes"), so that
// one file holds every node's drops. Best effort: a node that died wrote none.
// Also the launcher's own: the CPUs its nodes ran on and, for --cpus auto in lockstep, why.
void merge_node_summaries(const fs::path& out_dir, const std::vector<std::string>& roles, const nlohmann::json& launcher) {
  for (const char* name : {"summary.json", "summary.failed.json"}) {
    const fs::path path = out_dir / name;
    nlohmann::json summary;
    try {
      std::ifstream in(path);
      if (!in) continue;
      summary = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      continue;
    }
    nlohmann::json nodes = nlohmann::json::object();
    for (const auto& role : roles) {
      if (msg::Role::parse(role).kind() == msg::RoleKind::kPlant) continue;
      try {
        std::ifstream in(experiments::node_summary_path(out_dir, role));
        if (in) nodes[role] = nlohmann::json::parse(in);
      } catch (const std::exception&) {
      }
    }
    summary["nodes"] = std::move(nodes);
    summary["launcher"] = launcher;
    write_file_atomically(path, summary.dump(2) + "\n");
  }
}

// The nodes' policy files (policies/llp_<agent>.tdp, policies/hlp_<unit>.tdp) as the one file of
// each that `tdswitch run` writes (policies/llp.tdp, policies/hlp.tdp: the entries in the game's
// order), which every command taking --llp or --hlp accepts. The parts are removed once the whole
// is written (atomically); nothing is merged when a part is missing.
void merge_policy_parts(const fs::path& policies, const std::string& prefix, const std::vector<std::string>& names) {
  std::vector<fs::path> parts;
  for (const auto& n : names) parts.push_back(policies / (prefix + "_" + n + ".tdp"));
  for (const auto& p : parts)
    if (!fs::exists(p)) return;
  facl::PolicyFile whole;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    facl::PolicyFile part = facl::read_policy_file(parts[i]);
    if (i == 0) {
      whole.kind = part.kind;
      whole.meta = part.meta;
    }
    for (auto& e : part.entries) whole.entries.push_back(std::move(e));
  }
  facl::write_policy_file(policies / (prefix + ".tdp"), whole);
  for (const auto& p : parts) fs::remove(p);
}

// The deployed phase's wall time and plant exchanges per second, as the plant wrote them.
void report_rate(const fs::path& out_dir, bool quiet) {
  if (quiet) return;
  std::ifstream in(out_dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.contains("wall_time_s") || !s.contains("exchanges_per_s")) return;
  std::fprintf(stderr, "tdswitch-launch: %d episodes in %.1f s, %.0f exchanges/s (summary.json: wall_time_s, exchanges_per_s)\n",
               s.value("episodes", 0), s["wall_time_s"].get<double>(), s["exchanges_per_s"].get<double>());
}

// Merges what the nodes wrote and sets the run's `status` for run.json, or throws: facl::Interrupted
// after a signal, std::runtime_error naming the failed node.
void conclude(const Deployment& d, const WatchState& watched, const AttemptEnd& end, const runtime::StopToken& stop,
              const char*& status) {
  merge_node_summaries(d.out_dir, node_roles(d),
                       {{"cpus", d.cpus == "none" ? "not pinned" : d.cpus}, {"placement", watched.placement_note}});
  if (!stop.stop_requested() && end.failure.empty()) {
    merge_policy_parts(d.out_dir / "policies", "llp", d.names);
    if (learning_switch::switch_mode_info(d.mode).needs_hlp) merge_policy_parts(d.out_dir / "policies", "hlp", d.units);
  }
  if (stop.stop_requested()) {
    status = "interrupted";
    throw facl::Interrupted("stopped by signal " + std::to_string(stop.signal_number()));
  }
  if (!end.failure.empty()) throw std::runtime_error(end.failure);
  status = "complete";
  report_rate(d.out_dir, d.quiet);
}

// OUT/run.json's status at the end, whichever way the launch ends.
struct RecordFinish {
  RunRecord& record;
  const char* status = "failed";
  ~RecordFinish() {
    try {
      record.finish(status);
    } catch (const std::exception&) {  // a destructor must not throw; the run's own error wins
    }
  }
};

}  // namespace

void LaunchOptions::add_to(CLI::App& cli) {
  deploy.add_to(cli);
  cli.add_option("--out", out, "output folder (created if missing)");
  cli.add_option("--resume", resume,
                 "continue the interrupted launch in this folder from the newest episode every node has a checkpoint "
                 "of (give the original launch's options)");
  cli.add_flag("--respawn", respawn,
               "when a node dies, stop the others (each saves its checkpoint) and start the deployment again from "
               "the newest common checkpoint");
  cli.add_option("--max-respawns", max_respawns, "with --respawn: give up after this many restarts (default 3)")
      ->check(CLI::Range(0, 1000));
  cli.add_option("--checkpoint-every", checkpoint_every, "every node saves a checkpoint after every N-th episode")
      ->check(CLI::Range(1, 1000000));
  cli.add_option("--llp", llp, "pretrained LLP policy file (default: pretrain one first)");
  cli.add_option("--hlp", hlp, "trained HLP policy file (default: train one first)");
  cli.add_option("--run", run, "run id (default: made from the pid and the clock)");
  cli.add_option("--cpus", cpus,
                 "CPUs for every node: a list such as 1 or 0,2-3, 'none', or 'auto' (default): all nodes on the "
                 "last CPU this process may use (an exchange is a chain of hand-offs: on one CPU each is a "
                 "context switch, across CPUs a wake-up of an idle one)");
  cli.add_option("--sched", sched, "the nodes' scheduling: batch, normal, or auto (default): SCHED_BATCH in lockstep")
      ->check(CLI::IsMember({"auto", "batch", "normal"}));
  cli.add_option("--controller-exe", controller_exe,
                 "AGENT=PATH: run this executable as AGENT's controller instead of tdswitch-controller, with the same "
                 "flags (e.g. tdswitch-controller-fastdds; a bare name is looked up next to tdswitch-launch); repeatable");
  cli.add_flag("--quiet", quiet, "no progress lines");
  cli.add_flag("--force", force, "run into an --out that holds another run: its results are removed first");
}

void launch(LaunchOptions options, const runtime::StopToken& stop) {
  Deployment d = resolve(options);
  int resume_from = -1;
  if (d.resuming) {
    if (run_is_complete(d)) return;
    resume_from = common_checkpoint(d);
  }
  // OUT/run.json: refused when OUT holds another run (unless --force) or an input.
  std::optional<RunRecord> record;
  if (d.resuming)
    record.emplace(RunRecord::Resume{}, d.out_dir, d.experiment, d.config.to_yaml());
  else
    record.emplace(d.out_dir, d.force, std::vector<fs::path>{fs::path(d.llp), fs::path(d.hlp)}, d.experiment,
                   d.config.to_yaml());
  RecordFinish finish{*record};
  prepare_output_folder(d.out_dir);
  prepare_output_folder(d.out_dir / "logs");
  train_prerequisites(d, stop.stop_token());  // a stop ends them after an episode (facl::Interrupted)
  write_file_atomically(d.out_dir / "config.yaml", d.config.to_yaml());
  WatchState watched;
  const AttemptEnd end = run_attempts(d, watched, resume_from, stop);
  conclude(d, watched, end, stop, finish.status);
}

}  // namespace tdswitch::launch
