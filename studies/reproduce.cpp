// `tdswitch reproduce`: the plan (studies/reproduce_plan), its executor (here) and the report
// (studies/reproduce_report).
#include "studies/reproduce.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <utility>

#include "experiments/run_output.hpp"
#include "studies/parallel_runs.hpp"
#include "studies/reproduce_metrics.hpp"
#include "studies/reproduce_plan.hpp"
#include "studies/reproduce_report.hpp"

extern char** environ;

namespace tdswitch::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The cost of an episode (a weight unit of the plan: switch training counts its candidates and
// validations) relative to a hallway deployment episode, roughly measured on this machine, so that
// the progress bar's ETA holds over a mix of phases and games: pretraining episodes start long
// (an untrained LLP times out), territory episodes are short.
double episode_cost(const std::string& experiment) {
  if (experiment == "hallway-pretrain") return 1.6;
  if (experiment == "hallway-switch-train") return 0.9;
  if (experiment.rfind("territory", 0) == 0) return 0.7;
  return 1.0;
}
double cost(const CrossEvaluationJob& j) { return j.weight * episode_cost(j.run.experiment); }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A phase's runs still to do, and how many of its runs were complete before.
struct Phase {
  std::string name;
  std::vector<CrossEvaluationJob> jobs;
  int reused = 0;
};

// Adds the runs of `jobs` that are not complete to the phase's, counts the others as reused, and
// puts the longest first so that both threads stay busy.
void keep_todo(Phase& p, std::vector<CrossEvaluationJob> jobs) {
  for (auto& j : jobs)
    if (run_is_complete(j.run)) ++p.reused;
    else p.jobs.push_back(std::move(j));
  std::stable_sort(p.jobs.begin(), p.jobs.end(), [](const auto& a, const auto& b) { return cost(a) > cost(b); });
}

// Pretraining, switch training (Fig. 7's beside the cross-LLP plans'), deployment; what is left.
std::vector<Phase> phases_of(const ReproducePlan& plan) {
  std::vector<Phase> phases(3);
  phases[0].name = "pretraining";
  phases[1].name = "switch training";
  phases[2].name = "deployment";
  std::vector<CrossEvaluationJob> jobs[3];
  for (const auto* runs : {&plan.hallway_runs, &plan.territory_runs}) {
    jobs[0].insert(jobs[0].end(), runs->pretrain.begin(), runs->pretrain.end());
    jobs[1].insert(jobs[1].end(), runs->train.begin(), runs->train.end());
    jobs[2].insert(jobs[2].end(), runs->deploy.begin(), runs->deploy.end());
  }
  jobs[1].insert(jobs[1].end(), plan.fig7.begin(), plan.fig7.end());
  for (int i = 0; i < 3; ++i) keep_todo(phases[i], std::move(jobs[i]));
  return phases;
}

// The progress bar counts only what is left to do.
struct Remaining {
  double weight = 0;
  int runs = 0;
};

// The budget-matched oracles run with the deployments, once the switch training that sets their
// budget is done: those whose learned run is complete join `deploy` now, the others are returned
// (the bar counts them as to do, with the learned run's cost).
std::vector<MatchedOracle> add_ready_matched_oracles(const ReproducePlan& plan, Phase& deploy, Remaining& left) {
  std::vector<MatchedOracle> later;
  std::vector<CrossEvaluationJob> now;
  for (const auto& m : plan.fig7_matched) {
    const CrossEvaluationJob& learned = plan.territory_runs.train[m.learned];
    if (run_is_complete(learned.run)) {
      now.push_back(matched_oracle_job(learned, m.out));
    } else {
      later.push_back(m);
      left.weight += cost(learned);
      ++left.runs;
    }
  }
  const std::size_t before = deploy.jobs.size();
  keep_todo(deploy, std::move(now));
  left.runs += static_cast<int>(deploy.jobs.size() - before);
  for (const auto& j : deploy.jobs)
    if (j.label == "oracle-matched") left.weight += cost(j);
  return later;
}

// The matched oracles whose learned run this invocation trained, at the start of the deployments.
void add_late_matched_oracles(const ReproducePlan& plan, const std::vector<MatchedOracle>& later, Phase& deploy,
                              RunsProgress& progress) {
  if (later.empty()) return;
  std::vector<CrossEvaluationJob> now;
  for (const auto& m : later) now.push_back(matched_oracle_job(plan.territory_runs.train[m.learned], m.out));
  const int reused = deploy.reused;
  keep_todo(deploy, std::move(now));
  const double learned_cost = cost(plan.territory_runs.train[later.front().learned]);
  for (int i = reused; i < deploy.reused; ++i) progress.finished(learned_cost);  // done before: off the bar
}

// Runs every run of the plan that is not complete, phase by phase on plan.jobs threads. The wall
// time of every invocation on this folder is kept in OUT/timing_history.json as each phase ends,
// so that a reproduction made in several sessions still reports what its runs cost.
ExecutionRecord execute_reproduce_plan(const ReproducePlan& plan, bool quiet) {
  std::vector<Phase> phases = phases_of(plan);
  Remaining left;
  for (const auto& p : phases) {
    for (const auto& j : p.jobs) left.weight += cost(j);
    left.runs += static_cast<int>(p.jobs.size());
  }
  const std::vector<MatchedOracle> later = add_ready_matched_oracles(plan, phases[2], left);
  RunsProgress progress(left.weight, left.runs, quiet, "reproduce");
  const auto start = Clock::now();
  ExecutionRecord record;
  const fs::path history_file = plan.out / "timing_history.json";
  record.history = fs::exists(history_file) ? read_json(history_file) : json{{"sessions", json::array()}};
  record.history["sessions"].push_back({{"jobs", plan.jobs}, {"phases", json::array()}});
  for (auto& p : phases) {
    const auto t0 = Clock::now();
    if (&p == &phases[2]) add_late_matched_oracles(plan, later, p, progress);
    run_in_parallel(
        p.jobs.size(), plan.jobs, [&](std::size_t i) { run_unless_complete(p.jobs[i].run); },
        [&](std::size_t i) { return cost(p.jobs[i]); }, [&](std::size_t i) { return p.jobs[i].run.out.string(); },
        progress);
    record.phases.push_back({p.name, p.jobs.size(), p.reused, seconds_since(t0)});
    record.history["sessions"].back()["phases"].push_back(
        {{"phase", p.name}, {"runs", p.jobs.size()}, {"seconds", record.phases.back().seconds}});
    write_file_atomically(history_file, record.history.dump(2) + "\n");
  }
  record.run_seconds = seconds_since(start);
  return record;
}

void run_figures(const fs::path& out) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string tool = (self.parent_path() / "tdswitch-plot-report").string();
  const std::string dir = out.string();
  std::vector<char*> argv{const_cast<char*>(tool.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw RunError(fmt::format("reproduce: cannot start '{}'", tool));
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("reproduce: '{}' failed (exit status {})", tool, WEXITSTATUS(status)));
}

void write_report(const fs::path& out, const ReproduceReport& report) {
  write_file_atomically(out / "report.json", report.json.dump(2) + "\n");
  write_file_atomically(out / "report.md", report.markdown);
}

}  // namespace

void run_reproduce(const ReproduceRequest& r) {
  const ReproducePlan plan = plan_reproduce(r);
  const ExecutionRecord execution = execute_reproduce_plan(plan, r.quiet);
  ReproduceReport report = make_reproduce_report(plan, execution);
  write_report(plan.out, report);
  if (r.figures) {
    const auto t0 = Clock::now();
    run_figures(plan.out);
    const double s = seconds_since(t0);
    report.json["timing"]["figures_seconds"] = s;
    report.markdown += fmt::format("Figures: {:.1f} s.\n", s);
    write_report(plan.out, report);
  }
  if (!r.quiet)
    fmt::print(stderr, "reproduce: wrote {} and {}\n", (plan.out / "report.md").string(), (plan.out / "report.json").string());
}

}  // namespace tdswitch::app
