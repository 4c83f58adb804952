#include "studies/sweep_studies.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <fmt/format.h>

#include "assembly/parameters.hpp"
#include "assembly/source_commit.hpp"
#include "experiments/run_output.hpp"
#include "studies/reproduce_metrics.hpp"
#include "studies/reproduce_plan.hpp"

namespace tdswitch::studies {

using assembly::ConfigError;
using assembly::read_parameters;
using experiments::RunError;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The cost of an episode (a weight unit of the plan: switch training counts its candidates and
// validations) relative to a hallway deployment episode, roughly measured on a 2-vCPU machine:
// pretraining episodes start long (an untrained LLP times out), territory episodes are short.
double episode_cost(const std::string& experiment) {
  if (experiment == "hallway-pretrain") return 1.6;
  if (experiment == "hallway-switch-train") return 0.9;
  if (experiment.rfind("territory", 0) == 0) return 0.7;
  return 1.0;
}
std::string read_text_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double cost(const CrossEvaluationJob& j) { return j.weight * episode_cost(j.run.experiment); }

// A hallway deployment episode takes about 0.15 ms on one core; a stage's limit is four times its
// longest job at 1 ms an episode, at least 10 minutes.
int time_limit_minutes(const SweepStage& s) {
  double longest = 0;
  for (const auto& j : s.jobs) longest = std::max(longest, j.weight);
  return std::max(10, static_cast<int>(std::ceil(longest * 1e-3 * 4 / 60)));
}

SweepStage stage(const std::string& name, int memory_mb) {
  SweepStage s;
  s.name = name;
  s.memory_mb = memory_mb;
  return s;
}

void add_jobs(SweepStage& s, const std::vector<CrossEvaluationJob>& jobs, const std::string& exe) {
  for (const auto& j : jobs) s.jobs.push_back(sweep_job(exe, j.run, cost(j)));
}

SweepPlan empty_plan(const fs::path& dir, const std::string& kind, const std::string& exe) {
  SweepPlan p;
  p.dir = dir;
  p.kind = kind;
  p.executable = exe;
  p.commit = assembly::source_commit();
  p.schema_hash = config_schema_hash();
  p.stages = {stage("pretraining", 512), stage("switch-training", 1024), stage("deployment", 512)};
  return p;
}

void finish_plan(SweepPlan& p) {
  for (auto& s : p.stages) s.time_limit_minutes = time_limit_minutes(s);
}

json request_json(const CrossEvaluationRequest& r) {
  json variants = json::array();
  for (const auto& v : r.variants) variants.push_back({{"name", v.name}, {"overlay", v.overlay}, {"origin", v.origin}});
  return {{"game", r.game},         {"config", r.config.to_yaml()}, {"pretrain_seeds", r.pretrain_seeds},
          {"switch_seeds", r.switch_seeds}, {"seeds", r.seeds},     {"schedules", r.schedules},
          {"modes", r.modes},       {"train_llps", r.train_llps},   {"variants", variants},
          {"jobs", r.jobs}};
}

CrossEvaluationRequest cross_request_of(const json& j, const fs::path& dir) {
  CrossEvaluationRequest r;
  r.out = dir;
  r.game = j.at("game").get<std::string>();
  r.config = assembly::Config(r.game);
  r.config.load_yaml_text(j.at("config").get<std::string>(), "plan.json request.config");
  r.pretrain_seeds = j.at("pretrain_seeds").get<std::vector<std::int64_t>>();
  r.switch_seeds = j.at("switch_seeds").get<std::vector<std::int64_t>>();
  r.seeds = j.at("seeds").get<std::vector<std::int64_t>>();
  r.schedules = j.at("schedules").get<std::vector<std::string>>();
  r.modes = j.at("modes").get<std::vector<std::string>>();
  r.train_llps = j.at("train_llps").get<std::vector<std::int64_t>>();
  for (const auto& v : j.at("variants"))
    r.variants.push_back({v.at("name").get<std::string>(), v.at("overlay").get<std::string>(),
                          v.at("origin").get<std::string>()});
  r.jobs = j.at("jobs").get<int>();
  r.quiet = true;
  return r;
}

json request_json(const EvaluationRequest& r) {
  json hlps = json::array();
  for (const auto& h : r.hlps) hlps.push_back(h.string());
  return {{"config", r.config.to_yaml()}, {"llp", r.llp.string()}, {"hlps", hlps},
          {"seeds", r.seeds},             {"modes", r.modes},      {"jobs", r.jobs}};
}

EvaluationRequest evaluation_request_of(const json& j, const fs::path& dir) {
  EvaluationRequest r;
  r.out = dir;
  r.config = assembly::Config("hallway");
  r.config.load_yaml_text(j.at("config").get<std::string>(), "plan.json request.config");
  r.llp = j.at("llp").get<std::string>();
  for (const auto& h : j.at("hlps")) r.hlps.emplace_back(h.get<std::string>());
  r.seeds = j.at("seeds").get<std::vector<std::int64_t>>();
  r.modes = j.at("modes").get<std::vector<std::string>>();
  r.jobs = j.at("jobs").get<int>();
  r.quiet = true;
  return r;
}

ReproduceRequest reproduce_request_of(const json& j, const fs::path& dir) {
  ReproduceRequest r;
  r.out = dir;
  r.seeds = j.at("seeds").get<int>();
  r.jobs = j.at("jobs").get<int>();
  r.quick = j.at("quick").get<bool>();
  r.multi_llp = j.at("multi_llp").get<bool>();
  r.figures = j.at("figures").get<bool>();
  r.quiet = true;
  return r;
}

SweepPlan reproduce_sweep_of(const ReproducePlan& rp, const ReproduceRequest& r, const std::string& exe) {
  SweepPlan p = empty_plan(rp.out, "reproduce", exe);
  p.request = {{"seeds", r.seeds}, {"jobs", r.jobs}, {"quick", r.quick}, {"multi_llp", r.multi_llp},
               {"figures", r.figures}};
  for (const auto* runs : {&rp.hallway_runs, &rp.territory_runs}) {
    add_jobs(p.stages[0], runs->pretrain, exe);
    add_jobs(p.stages[1], runs->train, exe);
    add_jobs(p.stages[2], runs->deploy, exe);
  }
  add_jobs(p.stages[1], rp.fig7, exe);
  // The budget-matched oracles read their span from the learned run when they start.
  for (const auto& m : rp.fig7_matched) {
    const CrossEvaluationJob& learned = rp.territory_runs.train[m.learned];
    experiments::RunRequest run = learned.run;
    run.out = m.out;
    std::vector<fs::path> needs{learned.run.out / "complete", learned.run.out / "summary.json",
                                learned.run.out / "episodes.csv"};
    if (run.llp) needs.push_back(*run.llp);
    p.stages[2].jobs.push_back(
        sweep_job(exe, run, cost(learned), {"--oracle-budget-of", learned.run.out.string()}, std::move(needs)));
  }
  finish_plan(p);
  return p;
}

// The plan the request of `plan` gives now must be the plan on disk.
void check_jobs_match(const SweepPlan& plan, const SweepPlan& again) {
  for (std::size_t s = 0; s < plan.stages.size(); ++s) {
    const auto& a = plan.stages[s].jobs;
    const auto& b = again.stages.at(s).jobs;
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i)
      if (i >= a.size() || i >= b.size() || a[i].argv != b[i].argv)
        throw RunError(fmt::format("sweep collect: {}/plan/{}.jobs.json job {} is not what plan.json's request "
                                   "gives (was the plan edited by hand?); make the plan again",
                                   plan.dir.string(), plan.stages[s].name, i));
  }
}

void refuse_unfinished(const SweepPlan& plan) {
  const SweepStatus st = sweep_status(plan);
  if (st.not_done.empty()) return;
  std::string names;
  for (std::size_t k = 0; k < st.not_done.size() && k < 20; ++k) names += "\n  " + st.not_done[k];
  if (st.not_done.size() > 20) names += fmt::format("\n  ... and {} more", st.not_done.size() - 20);
  throw RunError(fmt::format("sweep collect: {} of {} jobs are not done:{}", st.not_done.size(),
                             st.not_done.size() + static_cast<std::size_t>(st.done), names));
}

// One collect at a time on a plan folder: the second waits for the first's lock.
class CollectLock final {
 public:
  explicit CollectLock(const fs::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) throw RunError("sweep collect: cannot lock " + file.string());
  }
  ~CollectLock() { ::close(fd_); }
  CollectLock(const CollectLock&) = delete;
  CollectLock& operator=(const CollectLock&) = delete;

 private:
  int fd_;
};

ExecutionRecord execution_of(const SweepPlan& plan, const std::optional<LocalExecution>& local) {
  ExecutionRecord e;
  const fs::path history_file = plan.dir / "timing_history.json";
  e.history = fs::exists(history_file) ? read_json(history_file) : json{{"sessions", json::array()}};
  json session{{"jobs", local ? local->threads : 0}, {"phases", json::array()}};
  const char* names[] = {"pretraining", "switch training", "deployment"};
  for (std::size_t s = 0; s < plan.stages.size(); ++s) {
    PhaseRecord p{names[s], 0, 0, 0};
    if (local) p = {names[s], local->stages[s].ran, local->stages[s].reused, local->stages[s].seconds};
    else
      for (std::size_t i = 0; i < plan.stages[s].jobs.size(); ++i) {
        const auto r = read_job_record(plan, s, i);
        p.runs += 1;
        p.seconds += r ? r->value("seconds", 0.0) : 0.0;
      }
    e.phases.push_back(p);
    session["phases"].push_back({{"phase", p.name}, {"runs", p.runs}, {"seconds", p.seconds}});
  }
  if (local) {
    e.history["sessions"].push_back(session);
    experiments::write_file_atomically(history_file, e.history.dump(2) + "\n");
    e.run_seconds = local->wall_seconds;
  } else {
    e.history = {{"sessions", json::array({session})}};
    e.run_seconds = sweep_timing(plan).wall_seconds;
  }
  return e;
}

std::string timing_note(const SweepPlan& plan) {
  const SweepTiming t = sweep_timing(plan);
  return fmt::format("; the jobs took {:.0f} s of CPU and {:.0f} s of job time in all, on {}", t.cpu_seconds,
                     t.job_seconds, fmt::join(t.hosts, ", "));
}

}  // namespace

SweepPlan evaluation_sweep(const EvaluationRequest& request, const std::string& exe) {
  check_evaluation_request(request);
  EvaluationRequest r = request;
  r.out = fs::absolute(r.out).lexically_normal();
  r.llp = fs::absolute(r.llp).lexically_normal();
  for (auto& h : r.hlps) h = fs::absolute(h).lexically_normal();
  SweepPlan p = empty_plan(r.out, "evaluation", exe);
  p.request = request_json(r);
  for (const auto& run : evaluation_runs(r))
    p.stages[2].jobs.push_back(sweep_job(exe, run, read_parameters(run.config).episodes.deploy));
  finish_plan(p);
  return p;
}

SweepPlan cross_evaluation_sweep(const CrossEvaluationRequest& request, const std::string& exe) {
  CrossEvaluationRequest r = request;
  r.out = fs::absolute(r.out).lexically_normal();
  const CrossEvaluationPlan runs = plan_cross_evaluation(r);
  SweepPlan p = empty_plan(r.out, "cross-evaluation", exe);
  p.request = request_json(r);
  add_jobs(p.stages[0], runs.pretrain, exe);
  add_jobs(p.stages[1], runs.train, exe);
  add_jobs(p.stages[2], runs.deploy, exe);
  finish_plan(p);
  return p;
}

SweepPlan reproduce_sweep(const ReproduceRequest& request, const std::string& exe) {
  ReproduceRequest r = request;
  r.out = fs::absolute(r.out).lexically_normal();
  return reproduce_sweep_of(plan_reproduce(r), r, exe);
}

void collect_sweep(const SweepPlan& plan, const std::optional<LocalExecution>& local, bool quiet) {
  CollectLock lock(plan.dir / "plan" / "collect.lock");
  refuse_unfinished(plan);
  if (plan.kind == "evaluation") {
    EvaluationRequest r = evaluation_request_of(plan.request, plan.dir);
    check_jobs_match(plan, evaluation_sweep(r, plan.executable));
    r.quiet = quiet;
    write_evaluation_report(r);
  } else if (plan.kind == "cross-evaluation") {
    CrossEvaluationRequest r = cross_request_of(plan.request, plan.dir);
    check_jobs_match(plan, cross_evaluation_sweep(r, plan.executable));
    if (local) r.jobs = local->threads;
    const double wall = local ? local->wall_seconds : sweep_timing(plan).wall_seconds;
    score_cross_evaluation(r, plan_cross_evaluation(r), wall, timing_note(plan));
    if (!quiet) {
      const std::string md = read_text_file(plan.dir / "cross_evaluation.md");
      fmt::print(stderr, "{}", md.substr(0, md.find("\n## Per LLP and schedule")) + "\n");
    }
  } else if (plan.kind == "reproduce") {
    ReproduceRequest r = reproduce_request_of(plan.request, plan.dir);
    const ReproducePlan rp = plan_reproduce(r);
    check_jobs_match(plan, reproduce_sweep_of(rp, r, plan.executable));
    r.quiet = quiet;
    write_reproduce_report(rp, execution_of(plan, local), r);
  } else {
    throw ConfigError(fmt::format("sweep plan: {}/plan/plan.json field kind: '{}' is none of evaluation, "
                                  "cross-evaluation, reproduce", plan.dir.string(), plan.kind));
  }
}

void run_and_collect_locally(const SweepPlan& plan, int threads, bool quiet, const std::string& label) {
  write_sweep_plan(plan);
  const auto start = std::chrono::steady_clock::now();
  LocalExecution local{run_sweep_locally(plan, threads, quiet, label), 0, threads};
  local.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  collect_sweep(plan, local, quiet);
}

}  // namespace tdswitch::studies
