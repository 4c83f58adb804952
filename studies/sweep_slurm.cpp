#include "studies/sweep_slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>

#include "experiments/run_output.hpp"
#include "studies/sweep_runs.hpp"

extern char** environ;

namespace tdswitch::studies {

using assembly::ConfigError;
using experiments::RunError;
using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kArrayChunk = 1000;  // Slurm's default MaxArraySize is 1001

fs::path submissions_file(const SweepPlan& plan) { return plan.dir / "plan" / "slurm.json"; }

json read_submissions(const SweepPlan& plan) {
  std::ifstream in(submissions_file(plan));
  if (!in) return json{{"submissions", json::array()}};
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw ConfigError(fmt::format("sweep: '{}' does not parse: {}", submissions_file(plan).string(), e.what()));
  }
}

// The array job ids of the plan's last submission.
std::set<std::string> last_submission_ids(const json& submissions) {
  std::set<std::string> ids;
  if (submissions["submissions"].empty()) return ids;
  for (const auto& a : submissions["submissions"].back()["arrays"]) ids.insert(a["job_id"].get<std::string>());
  return ids;
}

CommandOutput slurm_call(const std::vector<std::string>& argv, double timeout) {
  CommandOutput out = run_command(argv, timeout);
  while (!out.text.empty() && (out.text.back() == '\n' || out.text.back() == ' ')) out.text.pop_back();
  return out;
}

// "<task id>|<array job id>|<state>|<reason>" of every job squeue lists for this user.
std::optional<std::vector<std::vector<std::string>>> squeue_rows(double timeout, std::string* error = nullptr) {
  const CommandOutput out = slurm_call({"squeue", "--noheader", "--me", "--array", "--format=%i|%F|%T|%r"}, timeout);
  if (out.exit_code != 0) {
    if (error) *error = out.text.empty() ? fmt::format("no answer within {:.0f} s", timeout) : out.text;
    return std::nullopt;
  }
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(out.text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> fields;
    std::istringstream f(line);
    for (std::string x; std::getline(f, x, '|');) fields.push_back(x);
    if (fields.size() == 4) rows.push_back(fields);
  }
  return rows;
}

// Cancels the earlier submission's jobs whose dependency can never be met; refuses while others
// still wait or run (unless force).
void settle_earlier_submission(const SweepPlan& plan, const json& submissions, const SlurmOptions& o) {
  const auto ids = last_submission_ids(submissions);
  if (ids.empty()) return;
  std::string error;
  const auto rows = squeue_rows(o.timeout_seconds, &error);
  if (!rows)
    throw RunError(fmt::format("sweep submit: squeue failed ({}); cannot tell whether the earlier submission still runs",
                               error));
  std::vector<std::string> live;
  for (const auto& r : *rows) {
    if (!ids.count(r[1])) continue;
    if (r[3] == "DependencyNeverSatisfied") {
      const CommandOutput c = slurm_call({"scancel", r[0]}, o.timeout_seconds);
      if (c.exit_code != 0) throw RunError(fmt::format("sweep submit: scancel {} failed: {}", r[0], c.text));
      fmt::print(stderr, "sweep submit: cancelled {} (its dependency can no longer be met)\n", r[0]);
    } else {
      live.push_back(r[0] + " " + r[2]);
    }
  }
  if (!live.empty() && !o.force)
    throw RunError(fmt::format("sweep submit: {} of the plan's earlier submission are still queued or running ({}{}); "
                               "wait for them, or give --force", live.size(), live.front(), live.size() > 1 ? ", ..." : ""));
}

std::string index_list(const std::vector<std::size_t>& indices, std::size_t offset) {
  std::string s;
  for (const auto i : indices) s += (s.empty() ? "" : ",") + std::to_string(i - offset);
  return s;
}

// The batch script of a stage: one task runs the job at offset + its array index.
fs::path write_task_script(const SweepPlan& plan, std::size_t stage) {
  const fs::path script = plan.dir / "plan" / "slurm" / (plan.stages[stage].name + ".sh");
  fs::create_directories(script.parent_path());
  write_file_atomically(script, fmt::format("#!/bin/bash\n# One job of {}'s stage {} per array task ({}).\n"
                                            "exec '{}' sweep task '{}' {} \"$1\" \"$SLURM_ARRAY_TASK_ID\"\n",
                                            plan.dir.string(), plan.stages[stage].name, "tdswitch sweep submit",
                                            plan.executable, plan.dir.string(), stage));
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return script;
}

std::string sbatch(const SweepPlan& plan, std::size_t stage, const std::vector<std::size_t>& chunk,
                   const std::vector<std::string>& after, const SlurmOptions& o) {
  const SweepStage& s = plan.stages[stage];
  const std::size_t offset = chunk.front() / kArrayChunk * kArrayChunk;
  const fs::path logs = plan.dir / "plan" / "logs" / s.name;
  fs::create_directories(logs);
  std::vector<std::string> argv{"sbatch", "--parsable", "--job-name=tdswitch-" + s.name,
                                "--array=" + index_list(chunk, offset) + (o.max_running > 0 ? fmt::format("%{}", o.max_running) : ""),
                                fmt::format("--cpus-per-task={}", s.cpus_per_task), fmt::format("--mem={}M", s.memory_mb),
                                fmt::format("--time={}", s.time_limit_minutes), "--signal=B:TERM@120",
                                offset == 0 ? fmt::format("--output={}/%a.log", logs.string())
                                            : fmt::format("--output={}/chunk{}-%a.log", logs.string(), offset), "--chdir=" + plan.dir.string()};
  if (!o.partition.empty()) argv.push_back("--partition=" + o.partition);
  if (!after.empty()) {
    std::string dep = "--dependency=afterok";
    for (const auto& id : after) dep += ":" + id;
    argv.push_back(dep);
  }
  argv.insert(argv.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  argv.push_back(write_task_script(plan, stage).string());
  argv.push_back(std::to_string(offset));
  const CommandOutput out = slurm_call(argv, o.timeout_seconds);
  if (out.exit_code != 0)
    throw RunError(out.exit_code < 0 && out.text.empty()
                       ? fmt::format("sweep submit: sbatch did not answer within {:.0f} s", o.timeout_seconds)
                       : fmt::format("sweep submit: sbatch failed: {}", out.text));
  return out.text.substr(0, out.text.find(';'));
}

}  // namespace

CommandOutput run_command(const std::vector<std::string>& argv, double timeout_seconds) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return {};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  CommandOutput out;
  if (spawned != 0) {
    ::close(fds[0]);
    out.text = fmt::format("cannot start '{}'", argv[0]);
    return out;
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_seconds);
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n <= 0) break;
    out.text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::optional<std::map<std::string, std::string>> slurm_task_states(const SweepPlan& plan, double timeout) {
  const auto ids = last_submission_ids(read_submissions(plan));
  if (ids.empty()) return std::nullopt;
  const auto rows = squeue_rows(timeout);
  if (!rows) return std::nullopt;
  std::map<std::string, std::string> states;
  for (const auto& r : *rows)
    if (ids.count(r[1])) states[r[0]] = r[2] + (r[3] == "None" ? "" : " (" + r[3] + ")");
  return states;
}

std::vector<std::string> submit_to_slurm(const SweepPlan& plan, const SlurmOptions& o) {
  experiments::prepare_output_folder(plan.dir / "plan" / "logs");  // refuses a folder this node cannot write
  json submissions = read_submissions(plan);
  settle_earlier_submission(plan, submissions, o);
  json arrays = json::array();
  std::vector<std::string> lines, previous;
  for (std::size_t s = 0; s < plan.stages.size(); ++s) {
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < plan.stages[s].jobs.size(); ++i)
      if (!sweep_job_done(plan, s, i)) todo.push_back(i);
    std::vector<std::string> ids;
    for (std::size_t k = 0; k < todo.size();) {
      std::vector<std::size_t> chunk;
      const std::size_t base = todo[k] / kArrayChunk;
      for (; k < todo.size() && todo[k] / kArrayChunk == base; ++k) chunk.push_back(todo[k]);
      std::string id;
      try {
        id = sbatch(plan, s, chunk, previous, o);
      } catch (const RunError&) {
        if (!arrays.empty()) {  // what was submitted before is the plan's, for the next submit to see
          submissions["submissions"].push_back({{"arrays", arrays}});
          write_file_atomically(submissions_file(plan), submissions.dump(2) + "\n");
        }
        throw;
      }
      ids.push_back(id);
      arrays.push_back({{"stage", plan.stages[s].name}, {"job_id", id}, {"offset", base * kArrayChunk},
                        {"jobs", chunk}});
      lines.push_back(fmt::format("{}: {} jobs as Slurm array {}{}", plan.stages[s].name, chunk.size(), id,
                                  previous.empty() ? "" : " (after " + fmt::format("{}", fmt::join(previous, ", ")) + ")"));
    }
    if (!ids.empty()) previous = ids;
  }
  submissions["submissions"].push_back({{"arrays", arrays}});
  write_file_atomically(submissions_file(plan), submissions.dump(2) + "\n");
  if (arrays.empty()) lines.push_back("every job is done: nothing submitted");
  return lines;
}

}  // namespace tdswitch::studies
