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
// launcher exits non-zero naming the child. Without --llp (and --hlp, for switch.mode=learned) it
// first trains them in-process into OUT/pretrain and OUT/switch-train, as `tdswitch run X-deploy`.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "launch/launcher.hpp"
#include "facl/policy_file.hpp"

#include "experiments/checkpoints.hpp"
#include "assembly/cli.hpp"
#include "assembly/components.hpp"
#include "assembly/config.hpp"
#include "experiments/experiments.hpp"
#include "assembly/game_setup.hpp"
#include "launch/node_options.hpp"
#include "experiments/progress.hpp"
#include "experiments/run_output.hpp"
#include "runtime/config.hpp"
#include "runtime/cpu_affinity.hpp"
#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace fs = std::filesystem;

namespace tdswitch::app {

namespace {

// The deployed phase's progress, read from the plant's OUT/episodes.csv (flushed after every
// episode; a row per agent): the rows of the first agent are the episodes, their steps column (+1)
// the plant's exchanges. Reads only what was appended since the last call, and only whole lines; a file
// cut shorter (a resumed attempt) is read again from its start.
class EpisodesCsvTail final {
 public:
  // Episodes up to `played_before` (a resumed attempt's checkpoint) count as done, not as exchanges.
  EpisodesCsvTail(fs::path path, std::string first_agent, int played_before)
      : path_(std::move(path)), agent_(std::move(first_agent)), played_before_(played_before) {}
  void poll() {
    std::error_code ec;
    const auto size = fs::file_size(path_, ec);
    if (ec) return;
    if (size < offset_) offset_ = 0, episodes_ = 0, header_ = true;  // exchanges played stay played
    if (size == offset_) return;
    std::ifstream in(path_, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(offset_));
    std::string line;
    while (std::getline(in, line) && !in.eof()) {  // eof: a line not ended yet is read next time
      offset_ += line.size() + 1;
      if (header_) {
        header_ = false;
        continue;
      }
      // episode,agent,learning_on,td_mean,td_std,td_count,return,steps,...
      std::vector<std::string_view> f;
      std::string_view rest(line);
      for (int i = 0; i < 8 && !rest.empty(); ++i) {
        const auto comma = rest.find(',');
        f.push_back(rest.substr(0, comma));
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      }
      if (f.size() < 8 || f[1] != agent_) continue;
      ++episodes_;
      if (const int e = std::atoi(std::string(f[0]).c_str()); e > played_before_) {
        // steps + 1: the driver also exchanges the episode's first observation
        exchanges_ += std::strtoull(std::string(f[7]).c_str(), nullptr, 10) + 1;
        played_before_ = e;  // a row read again after a cut is not counted twice
      }
    }
  }
  int episodes() const { return episodes_; }
  std::uint64_t exchanges() const { return exchanges_; }

 private:
  fs::path path_;
  std::string agent_;
  int played_before_;
  std::uintmax_t offset_ = 0;
  bool header_ = true;
  int episodes_ = 0;
  std::uint64_t exchanges_ = 0;
};

// --cpus auto in lockstep (issue 23): whether a hand-off between the nodes is cheaper as a context
// switch on one CPU or as a wake-up of another depends on the host and on its load (here, 21 Dec:
// 7,200 exchanges/s on one CPU against 2,100 not pinned under other builds, 7,200 against 9,000 on
// a quieter day), and a small probe of its own (a pipe ping-pong) picked the wrong one. So the trial
// measures the nodes themselves: it moves every thread of every node between the one CPU and all
// allowed ones, in kWindows alternated windows of kEpisodes episodes each (the episode under way
// at a move is not counted), and keeps the one CPU unless not pinned was more than 10 % faster.
// About 3 x kWindows episodes, at most half of them in the slower placement.
class PlacementTrial final {
 public:
  static constexpr int kWindows = 4;
  static constexpr int kEpisodes = 2;
  static constexpr double kSpreadMargin = 1.10;

  PlacementTrial(int cpu, std::vector<int> all, std::vector<pid_t> nodes)
      : cpu_(cpu), all_(std::move(all)), nodes_(std::move(nodes)) {}

  bool decided() const { return decided_; }
  bool pinned() const { return pinned_; }
  const std::string& note() const { return note_; }

  // After every read of the episodes: the exchanges and episodes done so far.
  void observe(std::uint64_t exchanges, int episodes) {
    if (decided_ || episodes == last_episodes_) return;
    last_episodes_ = episodes;
    const auto now = std::chrono::steady_clock::now();
    if (window_start_episodes_ < 0) {  // the first episode end in this placement opens its window
      window_start_episodes_ = episodes;
      window_start_exchanges_ = exchanges;
      window_start_ = now;
      return;
    }
    if (episodes - window_start_episodes_ < kEpisodes) return;
    const double seconds = std::chrono::duration<double>(now - window_start_).count();
    const double rate = seconds > 0 ? (exchanges - window_start_exchanges_) / seconds : 0.0;
    (window_ % 2 == 0 ? pinned_rates_ : spread_rates_).push_back(rate);
    if (++window_ == kWindows) return decide(episodes);
    move(window_ % 2 == 0);
  }

  // The run ended before the trial did: the nodes stayed where they were.
  void unfinished() {
    if (!decided_) note_ = "--cpus auto: CPU " + std::to_string(cpu_) + " (the run ended before both placements were measured)";
  }

 private:
  static double mean(const std::vector<double>& v) {
    double sum = 0;
    for (const double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  }
  void move(bool to_one_cpu) {
    for (const pid_t pid : nodes_) (void)runtime::pin_threads_of(pid, to_one_cpu ? std::vector<int>{cpu_} : all_);
    window_start_episodes_ = -1;  // the episode under way is not counted
  }
  void decide(int episodes) {
    const double one = mean(pinned_rates_), spread = mean(spread_rates_);
    // Not pinned only when clearly faster: just after a move the threads still sit on the one CPU
    // (the scheduler spreads them over time), so its windows read close to the pinned ones, and
    // on 21 Dec two windows within 4 % led to a run at half the pinned speed.
    pinned_ = spread < kSpreadMargin * one;
    decided_ = true;
    move(pinned_);
    note_ = fmt::format("--cpus auto: {} (measured on episodes 1-{}: {:.0f} exchanges/s on CPU {}, {:.0f} not pinned)",
                        pinned_ ? "CPU " + std::to_string(cpu_) : "not pinned", episodes, one, cpu_, spread);
  }

  int cpu_;
  std::vector<int> all_;
  std::vector<pid_t> nodes_;
  int window_ = 0;  // even: on one CPU (where the nodes start), odd: not pinned
  int last_episodes_ = 0;
  int window_start_episodes_ = -1;
  std::uint64_t window_start_exchanges_ = 0;
  std::chrono::steady_clock::time_point window_start_;
  std::vector<double> pinned_rates_, spread_rates_;
  bool decided_ = false;
  bool pinned_ = true;
  std::string note_;
};

// How long the launcher listens for a live run with its id before it starts anything.
constexpr std::chrono::milliseconds kLiveRunWindow{1000};

volatile sig_atomic_t g_signal = 0;
void on_signal(int s) { g_signal = s; }

struct Child {
  std::string role;
  pid_t pid = -1;
  bool running = false;
  int status = 0;
};

std::string describe(const Child& c) {
  if (WIFSIGNALED(c.status)) return c.role + " (pid " + std::to_string(c.pid) + ") was killed by signal " +
                                    std::to_string(WTERMSIG(c.status));
  return c.role + " (pid " + std::to_string(c.pid) + ") exited with status " + std::to_string(WEXITSTATUS(c.status));
}

std::string log_name(std::string role) {
  for (char& ch : role)
    if (ch == '/') ch = '-';
  return role + ".log";
}

pid_t spawn(const fs::path& exe, const std::vector<std::string>& args, const fs::path& log) {
  // (A respawned deployment logs into <role>.respawn-<k>.log: the first attempt's logs stay.)
  std::vector<std::string> all{exe.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // A launcher killed with -9 takes its children with it: each gets SIGTERM (and writes its
    // summary.failed.json) instead of running on into OUT. If the launcher died before prctl, leave.
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(1);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "tdswitch-launch: cannot start %s\n", exe.c_str());
    ::_exit(127);
  }
  return pid;
}

// Reaps what exited; returns the index of the first child that exited, or -1.
int reap(std::vector<Child>& children, bool block) {
  int status = 0;
  const pid_t pid = ::waitpid(-1, &status, block ? 0 : WNOHANG);
  if (pid <= 0) return -1;
  for (size_t i = 0; i < children.size(); ++i)
    if (children[i].pid == pid) {
      children[i].running = false;
      children[i].status = status;
      return static_cast<int>(i);
    }
  return -1;
}

// The last line of a child's log that reports an error (what the child itself said), or "".
std::string error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string said;
  for (std::string line; std::getline(in, line);)
    if (line.find("error") != std::string::npos || line.find("failed") != std::string::npos) said = line;
  constexpr std::size_t kLongest = 400;
  if (said.size() > kLongest) said = said.substr(0, kLongest) + "...";
  return said;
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
    if (barrier.present("plant") || barrier.present("launcher")) {
      std::string list;
      for (const auto& r : roles) list += (list.empty() ? "" : ", ") + r;
      throw std::invalid_argument("--run " + run + ": this run id is live in domain " + std::to_string(domain) +
                                  " (" + list + "); choose another id or stop that run");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

bool any_running(const std::vector<Child>& children) {
  for (const auto& c : children)
    if (c.running) return true;
  return false;
}

void signal_all(std::vector<Child>& children, int sig) {
  for (auto& c : children)
    if (c.running) ::kill(c.pid, sig);
}

// Waits up to `grace` for every child to end on its own (reaping), then SIGTERM, then SIGKILL.
void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  auto until = std::chrono::steady_clock::now() + grace;
  for (int phase = 0; phase < 3 && any_running(children); ++phase) {
    if (phase == 1) signal_all(children, SIGTERM);
    if (phase == 2) signal_all(children, SIGKILL);
    if (phase > 0) until = std::chrono::steady_clock::now() + std::chrono::seconds(phase == 1 ? 5 : 5);
    while (any_running(children) && std::chrono::steady_clock::now() < until) {
      if (reap(children, false) < 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

// The children of a launch: whatever is still running when the launcher leaves (an error, a
// signal) gets SIGTERM, then SIGKILL.
struct Children final {
  std::vector<Child> list;
  Children() = default;
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;
  ~Children() {
    signal_all(list, SIGTERM);
    stop_all(list, std::chrono::milliseconds(0));
  }
};

// The controllers' and switches' OUT/nodes/<role>.json into the plant's summary ("nodes"), so that
// one file holds every node's drops. Best effort: a node that died wrote none.
// Also the launcher's own: the CPUs its nodes ran on and, for --cpus auto in lockstep, why.
void merge_node_summaries(const fs::path& out_dir, const std::vector<Child>& children, const nlohmann::json& launcher) {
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
    for (const auto& c : children) {
      if (c.role == "plant") continue;
      try {
        std::ifstream in(node_summary_path(out_dir, c.role));
        if (in) nodes[c.role] = nlohmann::json::parse(in);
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

void launch(LaunchOptions options) {
  // The names the supervision below was written with.
  const DeployOptions& deploy = options.deploy;
  std::string& llp = options.llp;
  std::string& hlp = options.hlp;
  std::string& run = options.run;
  std::string& cpus = options.cpus;
  if (options.out.empty() && options.resume.empty()) throw std::invalid_argument("give --out DIR (or --resume DIR)");
  if (!options.out.empty() && !options.resume.empty() && options.out != options.resume)
    throw std::invalid_argument("--out " + options.out + " and --resume " + options.resume + " name different folders");
  if (!options.resume.empty() && options.force)
    throw std::invalid_argument("--resume keeps what the run wrote; --force would remove it");
  const bool resuming = !options.resume.empty();
  const std::string out = resuming ? options.resume : options.out;
  const bool quiet = options.quiet;
  Children kids;
  std::vector<Child>& children = kids.list;
  const app::Config config = deploy.assemble("tdswitch-launch");
  const std::string& experiment = deploy.experiment;
  const std::string& pace = deploy.pace;
  const int domain = deploy.domain;
  std::string dds_config = deploy.dds_config;
  if (run.empty()) {
    timespec t{};
    clock_gettime(CLOCK_REALTIME, &t);
    run = "r" + std::to_string(::getpid()) + "-" + std::to_string(t.tv_sec % 100000000);
  }
  runtime::validate_run_id(run);
  std::string placement_note;  // how auto chose, for summary.json
  std::vector<int> trial_cpus;  // --cpus auto in lockstep: the CPUs of the "not pinned" side of the trial
  if (cpus == "auto") {
    const auto allowed = runtime::allowed_cpus();
    cpus = std::to_string(allowed.back());
    // Real time keeps one CPU (a vCPU stall then shows as the plant's own lateness, not as a
    // controller's miss). Lockstep starts there and tries both placements on the running nodes
    // (PlacementTrial).
    if (pace == "lockstep" && allowed.size() > 1) trial_cpus = allowed;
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
  if (!dds_config.empty()) {
    runtime::resolve_domain_config(dds_config, nullptr);  // refuses an unreadable file now
    dds_config = fs::absolute(dds_config).string();
  }
  const app::GameSetup setup = app::make_game_setup(config.game(), config);
  const auto names = setup.game->agent_names();
  const auto units = app::switch_units(config, names);
  const std::string& mode = config.choice("switch.mode");
  // --controller-exe AGENT=PATH, checked before anything is trained or started.
  std::map<std::string, std::string> controller_exe;
  for (const auto& spec : options.controller_exe) {
    const auto eq = spec.find('=');
    const std::string agent = spec.substr(0, eq);
    if (eq == std::string::npos || eq + 1 == spec.size() || std::find(names.begin(), names.end(), agent) == names.end())
      throw std::invalid_argument("--controller-exe " + spec + ": give AGENT=PATH with AGENT one of the game's agents");
    if (controller_exe.count(agent) != 0) throw std::invalid_argument("--controller-exe: agent " + agent + " given twice");
    const fs::path exe = spec.substr(eq + 1);
    const fs::path found = exe.has_parent_path() ? fs::absolute(exe) : fs::read_symlink("/proc/self/exe").parent_path() / exe;
    if (::access(found.c_str(), X_OK) != 0)
      throw std::invalid_argument("--controller-exe " + spec + ": " + found.string() + " is not an executable");
    controller_exe[agent] = found.string();
  }

  // --secure: every identity this launch needs must be there before anything is trained or started.
  std::string secure = deploy.secure;
  if (!secure.empty()) {
    secure = fs::absolute(secure).string();
    std::vector<std::string> roles{"plant", "launcher"};
    for (const auto& a : names) roles.push_back("controller/" + a);
    for (const auto& u : units) roles.push_back("switch/" + u);
    for (const auto& r : roles) (void)runtime::security_config_xml(secure, runtime::identity_name(r));
  }
  // The probe below and the launcher's presence use the same (secure) config.
  runtime::DomainConfig dds = runtime::resolve_domain_config(dds_config);
  if (!secure.empty()) dds = runtime::with_security(std::move(dds), secure, "launcher");
  runtime::set_default_domain_config(std::move(dds));
  refuse_live_run(run, domain, kLiveRunWindow);

  const fs::path out_dir = fs::absolute(out);

  // Given policy files are checked before anything is trained or started.
  if (!llp.empty()) {
    auto agents = app::make_agents(setup, names, static_cast<std::uint64_t>(config.integer("seed")));
    app::load_llp(agents, names, llp, setup.llp_kind());
  }
  if (!hlp.empty() && mode == "learned") {
    learning_switch::SwitchParams params = app::switch_params_from(config);
    app::load_hlp(hlp, units, params, static_cast<std::uint64_t>(config.integer("seed")), false, setup.hlp_kind());
  }
  // The roles whose checkpoints a resumed launch needs, and the episode they all have.
  std::vector<std::string> roles{"plant"};
  for (const auto& a : names) roles.push_back("controller/" + a);
  for (const auto& u : units) roles.push_back("switch/" + u);
  const auto common_checkpoint = [&]() { return latest_common_checkpoint(out_dir, roles); };
  int resume_from = -1;
  if (resuming) {
    RunRecord::check_resume(out_dir, experiment, config.to_yaml());
    if (read_run_status(out_dir)->status == "complete") {
      std::fprintf(stderr, "tdswitch-launch: --resume %s: the run is complete already; nothing to do\n", out_dir.c_str());
      return;
    }
    const auto e = common_checkpoint();
    if (!e) {
      std::string have;
      for (const auto& r : roles) {
        const auto list = CheckpointStore(out_dir, {experiment, "", r}).episodes();
        have += (have.empty() ? "" : ", ") + r + ": " + (list.empty() ? "none" : std::to_string(list.size()) + " up to " + std::to_string(list.back()));
      }
      throw facl::CheckpointError("--resume " + out_dir.string() + ": no episode that every node has a checkpoint of (" +
                                  have + ")");
    }
    resume_from = *e;
  }
  // OUT/run.json: refused when OUT holds another run (unless --force) or an input; its status at
  // the end, whichever way the launch ends.
  std::optional<RunRecord> record_holder;
  if (resuming)
    record_holder.emplace(RunRecord::Resume{}, out_dir, experiment, config.to_yaml());
  else
    record_holder.emplace(out_dir, options.force, std::vector<fs::path>{fs::path(llp), fs::path(hlp)}, experiment,
                          config.to_yaml());
  RunRecord& record = *record_holder;
  struct Finish {
    RunRecord& record;
    const char* status = "failed";
    ~Finish() {
      try {
        record.finish(status);
      } catch (const std::exception&) {  // a destructor must not throw; the run's own error wins
      }
    }
  } finish{record};
  app::prepare_output_folder(out_dir);
  app::prepare_output_folder(out_dir / "logs");
  // Prerequisites, in-process, as `tdswitch run X-deploy` makes them (a resumed launch reuses
  // those that finished: their summary.json is written last).
  if (llp.empty()) {
    app::RunRequest sub;
    sub.experiment = setup.name + "-pretrain";
    sub.out = out_dir / "pretrain";
    sub.config = config;
    sub.quiet = quiet;
    sub.checkpoint_role.clear();
    sub.config.set("pretrain.episodes", std::to_string(config.integer("auto.pretrain_episodes")), "auto");
    if (!(resuming && fs::exists(sub.out / "summary.json"))) {
      if (!quiet) std::fprintf(stderr, "no --llp given: pretraining one in %s\n", sub.out.c_str());
      app::run_experiment(sub);
    }
    llp = (sub.out / "policies" / "llp.tdp").string();
  }
  if (mode == "learned" && hlp.empty()) {
    app::RunRequest sub;
    sub.experiment = setup.name + "-switch-train";
    sub.out = out_dir / "switch-train";
    sub.config = config;
    sub.quiet = quiet;
    sub.llp = llp;
    sub.checkpoint_role.clear();
    sub.config.set("switch_train.episodes", std::to_string(config.integer("auto.switch_train_episodes")), "auto");
    sub.config.set("env.schedule", "default", "auto");
    if (!(resuming && fs::exists(sub.out / "summary.json"))) {
      if (!quiet) std::fprintf(stderr, "no --hlp given: training one in %s\n", sub.out.c_str());
      app::run_experiment(sub);
    }
    hlp = (sub.out / "policies" / "hlp.tdp").string();
  }
  llp = fs::absolute(llp).string();
  if (!hlp.empty()) hlp = fs::absolute(hlp).string();

  const fs::path config_path = out_dir / "config.yaml";
  app::write_file_atomically(config_path, config.to_yaml());

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);

  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const int total_episodes = static_cast<int>(config.integer("deploy.episodes"));
  std::optional<Progress> progress;  // from the first start of the nodes
  std::uint64_t played_exchanges = 0;  // by the nodes of this launch, every attempt
  bool placement_decided = false;  // --cpus auto in lockstep: a respawn keeps what the trial found
  std::string failure;
  std::string failed_role;
  std::string log_suffix;
  // One deployment per attempt: the first, then (--respawn) one per node death, each from the
  // newest episode every node has a checkpoint of, under a run id of its own (the dead node's
  // participant may linger in discovery until its lease ends, and would claim its role twice).
  for (int attempt = 0;; ++attempt) {
    const std::string attempt_run = attempt == 0 ? run : run.substr(0, 58) + "-r" + std::to_string(attempt);  // ids: <= 64
    log_suffix = attempt == 0 ? "" : ".respawn-" + std::to_string(attempt);
    std::vector<std::string> common{experiment,          "--config", config_path.string(), "--run", attempt_run,
                                    "--domain",          std::to_string(domain), "--pace", pace,
                                    "--startup-timeout", std::to_string(deploy.startup_timeout_s),
                                    "--checkpoint-every", std::to_string(options.checkpoint_every)};
    if (resume_from >= 0) common.insert(common.end(), {"--resume-from", std::to_string(resume_from)});
    if (!dds_config.empty()) common.insert(common.end(), {"--dds-config", dds_config});
    if (cpus != "none") common.insert(common.end(), {"--cpus", cpus});
    common.insert(common.end(), {"--sched", options.sched});
    if (!secure.empty()) common.insert(common.end(), {"--secure", secure});  // each child: its role's identity

    children.clear();
    auto start = [&](const std::string& role, const std::string& exe, std::vector<std::string> args) {
      args.insert(args.begin(), common.begin(), common.end());
      const fs::path log = out_dir / "logs" / (log_name(role).substr(0, log_name(role).size() - 4) + log_suffix + ".log");
      Child c{role, spawn(bin / exe, args, log), true, 0};
      children.push_back(c);
    };
    // Controllers and switches first: the plant starts the clock once they are there.
    for (const auto& a : names)
      start("controller/" + a, controller_exe.count(a) != 0 ? controller_exe.at(a) : "tdswitch-controller",
            {"--agent", a, "--llp", llp, "--out", out_dir.string()});
    for (const auto& u : units) {
      std::vector<std::string> args{"--agent", u, "--out", out_dir.string()};
      if (mode == "learned") args.insert(args.end(), {"--hlp", hlp});
      start("switch/" + u, "tdswitch-switch", args);
    }
    start("plant", "tdswitch-plant", {"--out", out_dir.string(), "--quiet"});
    // The launcher joins the run too, after the last fork (a child must not inherit DDS threads), so
    // that tdswitch-monitor shows every process of the launch, the supervisor included.
    std::optional<runtime::Participant> presence(std::in_place, runtime::participant_options(attempt_run, "launcher", domain));
    {
      std::ofstream pids(out_dir / "logs" / "pids.txt");
      pids << "launcher " << ::getpid() << '\n';
      for (const auto& c : children) pids << c.role << ' ' << c.pid << '\n';
    }
    if (!quiet || resume_from >= 0)
      std::fprintf(stderr, "tdswitch-launch: run %s: %zu processes%s%s, logs in %s\n", attempt_run.c_str(), children.size(),
                   cpus == "none" ? "" : (" on CPU " + cpus).c_str(),
                   resume_from >= 0 ? (" from the checkpoint of episode " + std::to_string(resume_from)).c_str() : "",
                   (out_dir / "logs").c_str());

    failure.clear();
    failed_role.clear();
    const size_t plant = children.size() - 1;
    bool forwarded = false;
    EpisodesCsvTail tail(out_dir / "episodes.csv", names.front(), std::max(0, resume_from));
    if (!progress) progress.emplace("deploy " + experiment, total_episodes, names, quiet, std::max(0, resume_from));
    std::optional<PlacementTrial> trial;
    if (!trial_cpus.empty() && !placement_decided) {
      std::vector<pid_t> nodes;
      for (const auto& c : children) nodes.push_back(c.pid);
      trial.emplace(std::stoi(cpus), trial_cpus, nodes);
    }
    auto last_poll = std::chrono::steady_clock::now();
    while (any_running(children)) {
      // While the trial runs, every 10 ms: its windows are a few episodes of a fraction of a second.
      const auto every = trial && !trial->decided() ? std::chrono::milliseconds(0) : std::chrono::milliseconds(200);
      if (const auto now = std::chrono::steady_clock::now(); now - last_poll >= every) {
        last_poll = now;
        const std::uint64_t before = tail.exchanges();
        tail.poll();
        if (tail.exchanges() != before) {
          played_exchanges += tail.exchanges() - before;
          if (trial && !trial->decided()) {
            trial->observe(tail.exchanges(), tail.episodes());
            if (trial->decided()) {
              placement_decided = true;
              placement_note = trial->note();
              if (!trial->pinned()) cpus = "none";
              if (!quiet) std::fprintf(stderr, "%stdswitch-launch: %s\n", ::isatty(STDERR_FILENO) ? "\r\033[K" : "", placement_note.c_str());
            }
          }
          progress->set_exchanges(played_exchanges);
          progress->update(tail.episodes(), {});
        }
      }
      if (g_signal != 0 && !forwarded) {
        signal_all(children, SIGTERM);
        forwarded = true;
      }
      const int i = reap(children, false);
      if (i < 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      const Child& c = children[static_cast<size_t>(i)];
      const bool ok = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
      if (!ok && failure.empty()) {
        failure = describe(c);
        failed_role = c.role;
        // The plant names the lost peer itself within its timeouts: give it time, then stop all
        // (SIGTERM: each survivor saves its checkpoint of the last complete episode).
        stop_all(children, std::chrono::milliseconds(static_cast<size_t>(i) == plant ? 1000 : 4000));
      } else if (ok && static_cast<size_t>(i) == plant) {
        stop_all(children, std::chrono::milliseconds(10000));  // the nodes end after the last episode
        for (const auto& other : children)
          if (failure.empty() && !(WIFEXITED(other.status) && WEXITSTATUS(other.status) == 0)) {
            failure = describe(other);
            failed_role = other.role;
          }
      }
    }
    {
      const std::uint64_t before = tail.exchanges();
      tail.poll();
      played_exchanges += tail.exchanges() - before;
      progress->set_exchanges(played_exchanges);
      progress->finish(tail.episodes(), {});  // ends the live line
      if (trial && !trial->decided()) {
        trial->unfinished();
        placement_note = trial->note();
      }
    }
    presence.reset();  // before any fork of the next attempt
    if (g_signal != 0 || failure.empty() || !options.respawn) break;
    const std::string own = error_line(out_dir / "logs" / (log_name(failed_role).substr(0, log_name(failed_role).size() - 4) + log_suffix + ".log"));
    if (attempt >= options.max_respawns) {
      failure = "gave up after " + std::to_string(options.max_respawns) + " respawns; the last failure: " + failure;
      break;
    }
    const auto e = common_checkpoint();
    resume_from = e ? *e : -1;
    std::fprintf(stderr, "tdswitch-launch: %s%s; respawning every node from %s (respawn %d of at most %d)\n",
                 failure.c_str(), own.empty() ? "" : (": " + own).c_str(),
                 e ? ("the checkpoint of episode " + std::to_string(*e)).c_str() : "the start (no common checkpoint)",
                 attempt + 1, options.max_respawns);
  }
  merge_node_summaries(out_dir, children, {{"cpus", cpus == "none" ? "not pinned" : cpus}, {"placement", placement_note}});
  if (g_signal == 0 && failure.empty()) {
    merge_policy_parts(out_dir / "policies", "llp", names);
    if (mode == "learned") merge_policy_parts(out_dir / "policies", "hlp", units);
  }
  if (g_signal != 0) {
    finish.status = "interrupted";
    throw app::Interrupted("stopped by signal " + std::to_string(g_signal));
  }
  if (failure.empty()) {
    finish.status = "complete";
    report_rate(out_dir, quiet);
  }
  if (!failure.empty()) {
    // The failed child's own words first; the plant's, when it is another node and named the loss.
    const auto log_of = [&](const std::string& role) {
      return out_dir / "logs" / (log_name(role).substr(0, log_name(role).size() - 4) + log_suffix + ".log");
    };
    const std::string own = failed_role.empty() ? "" : error_line(log_of(failed_role));
    const std::string plant_says = failed_role == "plant" || failed_role.empty() ? "" : error_line(log_of("plant"));
    std::string text = failure;
    if (!own.empty()) text += ": " + own;
    if (!plant_says.empty() && plant_says != own) text += "; plant: " + plant_says;
    throw std::runtime_error(text + " (logs in " + (out_dir / "logs").string() + ")");
  }
}

}  // namespace tdswitch::app
