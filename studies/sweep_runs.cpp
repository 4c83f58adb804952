#include "studies/sweep_runs.hpp"

#include <signal.h>
#include <sys/resource.h>

#include <cerrno>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <numeric>
#include <set>

#include "facl/interrupted.hpp"
#include "experiments/run_output.hpp"
#include "studies/parallel_runs.hpp"
#include "studies/run_job.hpp"

namespace tdswitch::studies {

using assembly::ConfigError;
using experiments::RunRequest;
using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string host_name() {
  char name[256] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("unknown");
}

// The CPU time of the calling thread (a job runs on one thread).
double thread_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The job's own record: where and when it ran, and under which Slurm ids.
json base_record(const std::string& status) {
  json r{{"status", status}, {"host", host_name()}, {"pid", ::getpid()}};
  for (const auto& [env, key] : {std::pair{"SLURM_JOB_ID", "slurm_job_id"},
                                 {"SLURM_ARRAY_JOB_ID", "slurm_array_job_id"},
                                 {"SLURM_ARRAY_TASK_ID", "slurm_array_task_id"}})
    if (const char* v = std::getenv(env)) r[key] = v;
  return r;
}

RunRequest job_request(const SweepPlan& plan, std::size_t s, std::size_t i) {
  const SweepJob& job = plan.stages[s].jobs[i];
  return parse_run_job(job.argv, job_name(plan.stages[s], i)).request();
}

}  // namespace

fs::path job_record_path(const SweepPlan& plan, std::size_t s, std::size_t i) {
  return plan.dir / "plan" / "state" / plan.stages[s].name / fmt::format("{}.json", i);
}

fs::path job_log_path(const SweepPlan& plan, std::size_t s, std::size_t i) {
  // As submit_to_slurm names them: arrays of 1,000 tasks, each index relative to its array's first job.
  const fs::path dir = plan.dir / "plan" / "logs" / plan.stages[s].name;
  return i < 1000 ? dir / fmt::format("{}.log", i) : dir / fmt::format("chunk{}-{}.log", i / 1000 * 1000, i % 1000);
}

std::optional<json> read_job_record(const SweepPlan& plan, std::size_t s, std::size_t i) {
  std::ifstream in(job_record_path(plan, s, i));
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;  // written atomically: only a hand-edited one does not parse
  }
}

void run_sweep_job(const SweepPlan& plan, std::size_t s, std::size_t i, const std::stop_token& stop) {
  const SweepJob& job = plan.stages[s].jobs[i];
  for (const auto& need : job.needs)
    if (!fs::exists(need))
      throw ConfigError(fmt::format("{}: needs '{}' from an earlier stage, which is missing", job_name(plan.stages[s], i),
                                    need.string()));
  const fs::path record_file = job_record_path(plan, s, i);
  fs::create_directories(record_file.parent_path());
  json record = base_record("running");
  record["started"] = unix_now();
  write_file_atomically(record_file, record.dump(2) + "\n");
  const auto t0 = Clock::now();
  const double cpu0 = thread_cpu_seconds();
  try {
    RunRequest request = job_request(plan, s, i);
    request.stop = stop;
    run_unless_complete(request);
    record["status"] = "done";
  } catch (const facl::Interrupted& e) {
    record["status"] = "stopped";
    record["error"] = e.what();
  } catch (const std::exception& e) {
    record["status"] = "failed";
    record["error"] = e.what();
  }
  record["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  record["cpu_seconds"] = thread_cpu_seconds() - cpu0;
  record["finished"] = unix_now();
  write_file_atomically(record_file, record.dump(2) + "\n");
  if (record["status"] == "stopped") throw facl::Interrupted(record["error"].get<std::string>());
  if (record["status"] == "failed") throw experiments::RunError(record["error"].get<std::string>());
}

bool sweep_job_done(const SweepPlan& plan, std::size_t s, std::size_t i) {
  try {
    return run_is_complete(job_request(plan, s, i));
  } catch (const std::exception&) {
    return false;  // e.g. the matched oracle before its learned run is complete
  }
}

std::vector<StageRecord> run_sweep_locally(const SweepPlan& plan, int threads, bool quiet, const std::string& label) {
  std::vector<std::vector<std::size_t>> todo(plan.stages.size());
  std::vector<StageRecord> records;
  double weight = 0;
  int count = 0;
  for (std::size_t s = 0; s < plan.stages.size(); ++s) {
    records.push_back({plan.stages[s].name, 0, 0, 0});
    const auto& jobs = plan.stages[s].jobs;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (sweep_job_done(plan, s, i)) ++records[s].reused;
      else todo[s].push_back(i), weight += jobs[i].weight, ++count;
    }
  }
  RunsProgress progress(weight, count, quiet, label);
  for (std::size_t s = 0; s < plan.stages.size(); ++s) {
    const auto t0 = Clock::now();
    std::vector<std::size_t> left;
    // Judged again as the stage starts: what an earlier stage made decides (e.g. the matched oracle).
    for (const auto i : todo[s])
      if (s > 0 && sweep_job_done(plan, s, i)) ++records[s].reused, progress.finished(plan.stages[s].jobs[i].weight);
      else left.push_back(i);
    const auto& jobs = plan.stages[s].jobs;
    std::stable_sort(left.begin(), left.end(), [&](auto a, auto b) { return jobs[a].weight > jobs[b].weight; });
    run_in_parallel(
        left.size(), threads, [&](std::size_t k) { run_sweep_job(plan, s, left[k]); },
        [&](std::size_t k) { return jobs[left[k]].weight; }, [&](std::size_t k) { return jobs[left[k]].out.string(); },
        progress);
    records[s].ran = left.size();
    records[s].seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return records;
}

namespace {
// A job recorded as running whose process is gone: on this host by its pid; elsewhere when the
// scheduler, asked after the job started, no longer lists its task.
bool ended_while_running(const json& record, const std::optional<SchedulerView>& scheduler) {
  if (record.value("host", "") == host_name()) return ::kill(record.value("pid", 0), 0) != 0 && errno == ESRCH;
  const std::string array = record.value("slurm_array_job_id", ""), task = record.value("slurm_array_task_id", "");
  return scheduler && !array.empty() && !task.empty() && record.value("started", 0.0) < scheduler->asked_at &&
         !scheduler->live_tasks.count(array + "_" + task);
}
}  // namespace

SweepStatus sweep_status(const SweepPlan& plan, const std::optional<SchedulerView>& scheduler) {
  SweepStatus st;
  for (std::size_t s = 0; s < plan.stages.size(); ++s)
    for (std::size_t i = 0; i < plan.stages[s].jobs.size(); ++i) {
      if (sweep_job_done(plan, s, i)) {
        ++st.done;
        continue;
      }
      const auto record = read_job_record(plan, s, i);
      const std::string status = record ? record->value("status", "") : "";
      const std::string name = fmt::format("{} ({})", job_name(plan.stages[s], i), plan.stages[s].jobs[i].out.string());
      st.not_done.push_back(name);
      // A job killed outright (kill -9, a node lost) leaves "running".
      const bool gone = status == "running" && ended_while_running(*record, scheduler);
      if (status == "running" && !gone) ++st.running;
      else if (gone) {
        ++st.failed;
        st.failed_jobs.push_back(fmt::format("{}: ended while running (killed?)", name));
      } else if (status == "failed" || status == "stopped" || status == "done") {
        ++st.failed;
        const fs::path log = job_log_path(plan, s, i);
        st.failed_jobs.push_back(fmt::format("{}: {}: {}{}", name, status, record->value("error", "(no error recorded)"),
                                             fs::exists(log) ? ", log " + log.string() : ""));
      } else ++st.missing;
    }
  return st;
}

SweepTiming sweep_timing(const SweepPlan& plan) {
  SweepTiming t;
  double first = 0, last = 0;
  std::set<std::string> hosts;
  for (std::size_t s = 0; s < plan.stages.size(); ++s)
    for (std::size_t i = 0; i < plan.stages[s].jobs.size(); ++i) {
      const auto r = read_job_record(plan, s, i);
      if (!r || r->value("status", "") != "done") continue;
      t.job_seconds += r->value("seconds", 0.0);
      t.cpu_seconds += r->value("cpu_seconds", 0.0);
      const double a = r->value("started", 0.0), b = r->value("finished", 0.0);
      if (first == 0 || a < first) first = a;
      last = std::max(last, b);
      hosts.insert(r->value("host", "unknown"));
    }
  t.wall_seconds = last - first;
  t.hosts.assign(hosts.begin(), hosts.end());
  return t;
}

}  // namespace tdswitch::studies
